#pragma once
// Keeps systemd from killing a stop that is slow but still going. The unit
// gives slamd TimeoutStopSec (30 s) to drain the pipeline and write the
// trajectory and the map; a map near its bound (hundreds of MB) written to a
// slow SD card, or the global adjustment of such a map that the drain waits
// for, can need longer, and a kill then loses the flight since the last
// autosave. While a StopKeepalive lives, its thread looks at a progress
// count every checkS seconds and, when the count moved since the last look,
// asks for extendS seconds more (sd_notify EXTEND_TIMEOUT_USEC). A stop that
// stops moving gets no more: systemd kills it at the later of TimeoutStopSec
// and the last extension's end, as it would a hung one.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

namespace slamd {

class StopKeepalive {
public:
    using Progress = std::function<uint64_t()>;       // monotonic, any thread
    using Extend = std::function<void(double seconds)>;  // called on the keepalive's thread

    StopKeepalive(Progress progress, Extend extend, double checkS, double extendS);
    ~StopKeepalive();  // returns at once: it does not wait out a period
    StopKeepalive(const StopKeepalive&) = delete;
    StopKeepalive& operator=(const StopKeepalive&) = delete;

    int extensions() const;

private:
    void run(double checkS, double extendS);

    const Progress progress_;
    const Extend extend_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    bool done_ = false;
    int extensions_ = 0;
    std::thread thread_;
};

}  // namespace slamd
