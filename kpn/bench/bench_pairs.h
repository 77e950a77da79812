#pragma once
// The measured loops, one per (implementation, token kind), so that kpn and
// boost::lockfree::spsc_queue run the same code shape on the same cores.

#include <cstdint>
#include <vector>

#include "kpn/wait_strategy.h"

namespace kpn::bench {

enum class Impl { KpnBlocking, KpnSpin, Boost };
enum class Token { Int, Pointer };

const char* implName(Impl impl);
const char* tokenName(Token token);

// Moves `tokens` tokens from a producer to a consumer thread through a FIFO
// of `capacity`; returns the wall time in seconds.
double throughputSeconds(Impl impl, Token token, std::size_t capacity, std::uint64_t tokens);

// `rounds` ping-pong round trips over two capacity-1 FIFOs; returns the
// one-way hand-off time (half a round trip) of each round, in nanoseconds.
std::vector<double> pingPongHandoffNs(Impl impl, int rounds);

// Pins the calling thread to the i-th allowed CPU (mod their number), so
// producer and consumer sit on distinct cores when the machine has two.
void pinToAllowed(int i);

}  // namespace kpn::bench
