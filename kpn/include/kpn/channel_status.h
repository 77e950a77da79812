#pragma once
// Outcome of one channel read or write.

namespace kpn {

enum class ChannelStatus {
    Ok,
    EndOfStream,  // read: the writer closed the channel and the FIFO is drained
    Cancelled,    // read or write: the channel (its graph) was cancelled
    ReaderGone,   // write: the reader finished and will read no more
};

const char* toString(ChannelStatus status);

}  // namespace kpn
