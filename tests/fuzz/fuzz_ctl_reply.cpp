// Fuzz target: slamctl's renderings of what comes back on the socket
// (daemon/src/ctl_format.h): the input, when it parses as JSON, as a status
// object, a profile object and a pose event. slamctl prints whatever a peer
// on that socket sends, so a reply of the wrong shape, with strings where
// numbers belong or numbers beyond every integer type, must still print.
// Oracle: no renderer throws (besides no crash or undefined behaviour under
// ASan/UBSan).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "ctl_format.h"
#include "fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto reply = nlohmann::json::parse(data, data + size, nullptr, false);
    if (reply.is_discarded()) return 0;
    try {
        (void)slamd::formatStatus(reply);
        (void)slamd::formatWatchLine(reply);
        (void)slamd::formatProfile(reply);
        long long lastReset = -1;
        (void)slamd::formatPoseEvent(reply, &lastReset);
        (void)slamd::formatPoseEvent(reply, &lastReset);
        (void)slamd::formatPoseEvent(reply, nullptr);
    } catch (const std::exception& e) {
        FUZZ_CHECK(false, e.what());
    }
    return 0;
}
