#pragma once
// How a channel endpoint waits when its FIFO is empty (reader) or full
// (writer). Chosen per channel; both endpoints of one channel use the same.

#include <optional>
#include <string_view>

namespace kpn {

enum class WaitStrategy {
    // Sleep in the kernel (futex) until the other side moves; no CPU while
    // blocked. The default.
    Blocking,
    // The paper's spin-then-yield: busy-poll for a short while, then poll
    // with sched_yield() between tries. Lowest hand-off latency on dedicated
    // cores, but a blocked endpoint keeps its core busy.
    SpinYield,
};

const char* toString(WaitStrategy strategy);

// Accepts "blocking" and "spin" (alias "spin_yield"); nullopt otherwise.
std::optional<WaitStrategy> parseWaitStrategy(std::string_view text);

}  // namespace kpn
