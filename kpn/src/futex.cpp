#include "futex.h"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <climits>

namespace kpn::detail {
namespace {

// std::atomic<uint32_t> is a plain 32-bit word on every Linux ABI we build
// for; the static_assert guards the futex's view of it.
static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t));

std::uint32_t* address(std::atomic<std::uint32_t>* word) {
    return reinterpret_cast<std::uint32_t*>(word);
}

}  // namespace

void futexWait(std::atomic<std::uint32_t>* word, std::uint32_t expected) {
    // EAGAIN (value changed) and EINTR are both "go and look again".
    syscall(SYS_futex, address(word), FUTEX_WAIT_PRIVATE, expected, nullptr, nullptr, 0);
}

void futexWakeOne(std::atomic<std::uint32_t>* word) {
    syscall(SYS_futex, address(word), FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
}

void futexWakeAll(std::atomic<std::uint32_t>* word) {
    syscall(SYS_futex, address(word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

}  // namespace kpn::detail
