// slamd: the SLAM daemon. Everything but argument parsing lives in
// daemon_runner.cpp and the modules it assembles.
#include <cstdio>

#include "daemon_runner.h"
#include "kpn/allocator.h"
#include "kpn/log.h"
#include "slamd_options.h"

int main(int argc, char** argv) {
    auto options = slamd::parseSlamdOptions(argc, argv);
    if (!options) {
        KPN_LOG_ERROR("slamd") << options.error().message;
        return 2;
    }
    if (options->help) {
        std::fputs(slamd::slamdUsage(), stdout);
        return 0;
    }
    // Keep the large buffers of one keyframe for the next (kpn/allocator.h).
    kpn::applyAllocatorPolicyOrWarn("slamd");
    return slamd::runDaemon(*options);
}
