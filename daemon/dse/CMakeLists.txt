# slam-dse: design-space exploration (issue #8). predict (an analytic
# platform model), measure (a real board through sysfs and a power meter),
# the Pareto analysis, the plot and the profiles slamd uses. docs/dse.md.
find_package(nlohmann_json 3 REQUIRED)

add_library(slam_dse_core STATIC
    analysis.cpp
    board_monitor.cpp
    burn_workload.cpp
    calibration.cpp
    cli_options.cpp
    design_point.cpp
    dse_config.cpp
    flight_time.cpp
    fps_power_plot.cpp
    mapping_set.cpp
    measure_command.cpp
    measure_runner.cpp
    model_loader.cpp
    nelder_mead.cpp
    pareto.cpp
    performance_model.cpp
    platform_model.cpp
    png_canvas.cpp
    policy_hook.cpp
    power_source.cpp
    predict_command.cpp
    profile_choice.cpp
    profile_file.cpp
    report.cpp
    results_log.cpp
    service_times.cpp
    svg_writer.cpp
    yaml_fields.cpp
)
add_library(slam::dse_core ALIAS slam_dse_core)
# Headers are included as "dse/<file>.h".
target_include_directories(slam_dse_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# daemon_core: measure applies configurations with slamd's policy code, and
# the tests load the written profiles with slamd's parser.
target_link_libraries(slam_dse_core
    PUBLIC kpn::kpn yaml-cpp Threads::Threads daemon_core opencv_core opencv_imgproc opencv_imgcodecs
    PRIVATE nlohmann_json::nlohmann_json kpnslam::warnings)

add_executable(slam-dse main.cpp)
target_link_libraries(slam-dse PRIVATE slam_dse_core kpnslam::warnings)
install(TARGETS slam-dse RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
