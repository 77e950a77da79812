# Strict warnings for the project's own targets (PX4-style), applied per target
# so that third-party headers included as SYSTEM stay quiet.
add_library(kpnslam_warnings INTERFACE)
target_compile_options(kpnslam_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Wnon-virtual-dtor
    -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wformat=2 -Wimplicit-fallthrough
    $<$<BOOL:${KPNSLAM_WERROR}>:-Werror>)
add_library(kpnslam::warnings ALIAS kpnslam_warnings)
