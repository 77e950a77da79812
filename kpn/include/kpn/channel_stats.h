#pragma once
// Plain snapshot of one channel's counters, as Graph::snapshot() returns it.
// A value type: thread-compatible.

#include <cstddef>
#include <cstdint>
#include <string>

#include "kpn/wait_strategy.h"

namespace kpn {

struct ChannelStats {
    std::string name;           // "LI.out->T.in"
    std::string writerProcess;  // process owning the writing port ("" if unknown)
    std::string readerProcess;
    std::size_t capacity = 0;  // in tokens
    WaitStrategy strategy = WaitStrategy::Blocking;
    std::uint64_t written = 0;          // tokens the writer has put in
    std::uint64_t tokens = 0;           // tokens the reader has taken out (passed through)
    std::size_t fill = 0;               // tokens in the FIFO now
    std::size_t highWater = 0;          // most tokens ever in the FIFO
    std::uint64_t writerBlockedNs = 0;  // writer waiting on full
    std::uint64_t readerBlockedNs = 0;  // reader waiting on empty
    bool closed = false;                // end of stream written
    bool cancelled = false;
};

}  // namespace kpn
