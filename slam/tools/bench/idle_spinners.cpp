#include "idle_spinners.h"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cstdio>
#include <cstring>

namespace slambench {

IdleSpinners::IdleSpinners(const std::vector<int>& cores) {
    for (int core : cores) {
        threads_.emplace_back([this] {
            while (!stop_.load(std::memory_order_relaxed)) {
#if defined(__x86_64__) || defined(__i386__)
                __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
                asm volatile("yield" ::: "memory");
#endif
            }
        });
        const pthread_t t = threads_.back().native_handle();
        sched_param param{};
        param.sched_priority = 0;
        if (int e = pthread_setschedparam(t, SCHED_IDLE, &param); e != 0)
            std::fprintf(stderr, "slam-bench: spinner for cpu%d: SCHED_IDLE refused: %s\n", core, std::strerror(e));
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(core, &one);
        if (int e = pthread_setaffinity_np(t, sizeof(one), &one); e != 0)
            std::fprintf(stderr, "slam-bench: spinner for cpu%d: cannot pin: %s\n", core, std::strerror(e));
    }
}

IdleSpinners::~IdleSpinners() {
    stop_.store(true, std::memory_order_relaxed);
    for (auto& t : threads_) t.join();
}

double IdleSpinners::cpuSeconds() const {
    double s = 0;
    for (const auto& t : threads_) {
        clockid_t clock;
        timespec ts{};
        if (pthread_getcpuclockid(const_cast<std::thread&>(t).native_handle(), &clock) == 0 &&
            clock_gettime(clock, &ts) == 0)
            s += static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    }
    return s;
}

}  // namespace slambench
