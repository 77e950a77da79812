# One folder per slam concern, mirroring slam/src/.
foreach(concern IN LISTS SLAM_CONCERNS)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${concern}/CMakeLists.txt)
        add_subdirectory(${concern})
    endif()
endforeach()
# Command-line tools (slam/tools/).
add_subdirectory(tools)
