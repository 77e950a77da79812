#pragma once
// The two endpoints of a Channel<T>. makeChannel<T>() creates a channel and
// its only Writer and only Reader; both are move-only, so one producer and one
// consumer per channel hold by construction.
//
// Ownership: each endpoint shares the channel (shared_ptr: the writer, the
// reader and a monitoring Graph all keep it alive). Destroying a Writer
// closes the stream; destroying a Reader abandons it (the writer's next write
// returns ReaderGone instead of blocking forever).
//
// Thread-safety: an endpoint is bound to one thread at a time (the process
// that owns it); it may be moved to another thread before use.

#include <cassert>
#include <memory>
#include <optional>
#include <string>

#include "kpn/channel.h"

namespace kpn {

template <typename T>
class Writer {
public:
    Writer() = default;
    explicit Writer(std::shared_ptr<Channel<T>> channel) : channel_(std::move(channel)) {}
    ~Writer() { close(); }
    Writer(Writer&&) noexcept = default;
    Writer& operator=(Writer&& other) noexcept {
        if (this != &other) {
            close();
            channel_ = std::move(other.channel_);
            blockedNs_ = other.blockedNs_;
        }
        return *this;
    }
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    bool valid() const { return channel_ != nullptr; }
    ChannelBase* channel() const { return channel_.get(); }

    // Blocks while the FIFO is full. Ok, or Cancelled / ReaderGone (the
    // token is then dropped).
    ChannelStatus write(T token) {
        assert(channel_ && "write on an empty kpn::Writer");
        return channel_->push(std::move(token), blockedNs_);
    }

    // End of stream; further writes are a caller bug. Idempotent.
    void close() {
        if (channel_) channel_->close();
    }

    // Time spent waiting on a full FIFO is also added here (the owning
    // process's blocked-time counter). May be null.
    void setBlockedCounter(std::atomic<std::uint64_t>* counter) { blockedNs_ = counter; }

private:
    std::shared_ptr<Channel<T>> channel_;
    std::atomic<std::uint64_t>* blockedNs_ = nullptr;
};

template <typename T>
class Reader {
public:
    Reader() = default;
    explicit Reader(std::shared_ptr<Channel<T>> channel) : channel_(std::move(channel)) {}
    ~Reader() { abandon(); }
    Reader(Reader&&) noexcept = default;
    Reader& operator=(Reader&& other) noexcept {
        if (this != &other) {
            abandon();
            channel_ = std::move(other.channel_);
            blockedNs_ = other.blockedNs_;
            last_ = other.last_;
        }
        return *this;
    }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    bool valid() const { return channel_ != nullptr; }
    ChannelBase* channel() const { return channel_.get(); }

    // Blocks while the FIFO is empty. An empty optional means end of stream
    // or cancellation; status() tells which.
    std::optional<T> read() {
        assert(channel_ && "read on an empty kpn::Reader");
        std::optional<T> out;
        last_ = channel_->pop(&out, blockedNs_);
        return out;
    }

    // The same, as status + out parameter: Ok (out holds the token),
    // EndOfStream or Cancelled.
    ChannelStatus read(T& out) {
        assert(channel_ && "read on an empty kpn::Reader");
        std::optional<T> token;
        last_ = channel_->pop(&token, blockedNs_);
        if (last_ == ChannelStatus::Ok) out = std::move(*token);
        return last_;
    }

    // Outcome of the last read.
    ChannelStatus status() const { return last_; }
    bool endOfStream() const { return last_ == ChannelStatus::EndOfStream; }
    bool cancelled() const { return last_ == ChannelStatus::Cancelled; }

    // The reader will read no more. Idempotent.
    void abandon() {
        if (channel_) channel_->abandon();
    }

    void setBlockedCounter(std::atomic<std::uint64_t>* counter) { blockedNs_ = counter; }

private:
    std::shared_ptr<Channel<T>> channel_;
    std::atomic<std::uint64_t>* blockedNs_ = nullptr;
    ChannelStatus last_ = ChannelStatus::Ok;
};

template <typename T>
struct ChannelEnds {
    Writer<T> writer;
    Reader<T> reader;
    std::shared_ptr<ChannelBase> channel;  // for monitoring and cancel()
};

// Capacity in tokens (>= 1; throws std::invalid_argument otherwise).
template <typename T>
ChannelEnds<T> makeChannel(std::string name, std::size_t capacity,
                           WaitStrategy strategy = WaitStrategy::Blocking) {
    auto channel = std::make_shared<Channel<T>>(std::move(name), capacity, strategy);
    ChannelEnds<T> ends;
    ends.writer = Writer<T>(channel);
    ends.reader = Reader<T>(channel);
    ends.channel = std::move(channel);
    return ends;
}

}  // namespace kpn
