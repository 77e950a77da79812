# kpn-demo: a replicated pipeline from a YAML topology, with its report.
add_executable(kpn-demo main.cpp demo_processes.cpp)
target_link_libraries(kpn-demo PRIVATE kpn::kpn nlohmann_json::nlohmann_json kpnslam::warnings)
target_compile_definitions(kpn-demo PRIVATE
    KPN_DEMO_DEFAULT_TOPOLOGY="${CMAKE_CURRENT_SOURCE_DIR}/../examples/demo_pipeline.yaml")
# Lands at <build>/kpn/kpn-demo, beside the library's other outputs.
set_target_properties(kpn-demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
install(TARGETS kpn-demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
