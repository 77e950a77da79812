# Tests of the daemon (governor, policy, socket, capture) and of slam-dse (dse/).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dse/CMakeLists.txt)
    add_subdirectory(dse)
endif()
