#pragma once
// Thin wrappers over the Linux futex syscall, used by the blocking wait
// strategy. Private to kpn. The futex only puts a thread to sleep; all data
// ordering goes through the atomics themselves, so ThreadSanitizer sees
// every synchronisation it needs.

#include <atomic>
#include <cstdint>

namespace kpn::detail {

// Sleeps while *word == expected (returns at once otherwise, or spuriously).
void futexWait(std::atomic<std::uint32_t>* word, std::uint32_t expected);
void futexWakeOne(std::atomic<std::uint32_t>* word);
void futexWakeAll(std::atomic<std::uint32_t>* word);

// One pause of a spin loop.
inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
    asm volatile("yield" ::: "memory");
#endif
}

}  // namespace kpn::detail
