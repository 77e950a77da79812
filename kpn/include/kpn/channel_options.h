#pragma once
// How a connection between two ports is built.

#include <cstddef>

#include "kpn/wait_strategy.h"

namespace kpn {

struct ChannelOptions {
    std::size_t capacity = 4;  // tokens, >= 1
    WaitStrategy strategy = WaitStrategy::Blocking;
};

}  // namespace kpn
