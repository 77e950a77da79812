#pragma once
// slam-bench --keep-cores-awake: one SCHED_IDLE thread pinned to each
// allowed core, polling while it lives. SCHED_IDLE runs only when nothing
// else on that core is runnable, so it takes no time from the measured
// threads; what it removes is the core going idle between blocking
// hand-offs. A diagnostic: on a virtual machine an idle vCPU halts, and its
// next wake-up (and the cold caches after the host ran something else)
// costs the network CPU that the one-thread baseline never pays. The
// spinners' own CPU time is reported so that it can be left out.

#include <atomic>
#include <thread>
#include <vector>

namespace slambench {

class IdleSpinners {
public:
    explicit IdleSpinners(const std::vector<int>& cores);
    ~IdleSpinners();
    IdleSpinners(const IdleSpinners&) = delete;
    IdleSpinners& operator=(const IdleSpinners&) = delete;

    // CPU seconds the spinners have used since they started.
    double cpuSeconds() const;
    size_t size() const { return threads_.size(); }

private:
    std::atomic<bool> stop_{false};
    std::vector<std::thread> threads_;
};

}  // namespace slambench
