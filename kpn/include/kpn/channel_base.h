#pragma once
// The type-independent half of a bounded single-producer/single-consumer
// FIFO: the ring indices, end-of-stream/cancel flags, the wait strategy and
// the monitoring counters. Channel<T> adds the token slots.
//
// Thread-safety: exactly one writer thread calls the writer-side functions
// and exactly one reader thread the reader-side ones (Writer<T>/Reader<T>
// enforce this by being the only, move-only, endpoints). close() belongs to
// the writer, abandon() to the reader; cancel() and stats() may be called
// from any thread at any time.
//
// The FIFO is a lock-free ring with monotonic 64-bit head/tail counters. Each
// side caches the other's counter and reloads it only when the ring looks
// full/empty, so a token costs one cache-line transfer in steady state. A side
// only waits (and only reads the clock) when it really finds the ring
// full/empty.

#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <string>

#include "kpn/channel_stats.h"
#include "kpn/channel_status.h"
#include "kpn/wait_strategy.h"

namespace kpn {

class ChannelBase {
public:
    ChannelBase(std::string name, std::size_t capacity, WaitStrategy strategy);
    virtual ~ChannelBase();
    ChannelBase(const ChannelBase&) = delete;
    ChannelBase& operator=(const ChannelBase&) = delete;

    const std::string& name() const { return name_; }
    std::size_t capacity() const { return capacity_; }
    WaitStrategy strategy() const { return strategy_; }

    // Writer: end of stream. The reader drains what is queued, then reads
    // EndOfStream. Idempotent.
    void close();
    // Reader: it will read no more; a blocked or later write returns
    // ReaderGone instead of blocking forever. Idempotent.
    void abandon();
    // Any thread: every blocked and later read/write returns Cancelled.
    void cancel();
    bool cancelled() const { return (flags_.load(std::memory_order_acquire) & kCancelled) != 0; }

    // Names of the processes at each end, for reports. Set before the
    // endpoints are used (Graph::connect does it).
    void setEndpointNames(std::string writerProcess, std::string readerProcess);

    // Any thread, while the channel is in use.
    ChannelStats stats() const;

protected:
    // Writer side. Waits while the ring is full; on Ok, *slot is the ring
    // position to fill. blockedNs (may be null) accumulates the time waited.
    ChannelStatus beginWrite(std::uint64_t* slot, std::atomic<std::uint64_t>* blockedNs) {
        const std::uint64_t t = tail_.load(std::memory_order_relaxed);
        const std::uint32_t f = flags_.load(std::memory_order_relaxed);
        assert(!(f & kClosed) && "kpn channel: write after close()");
        if (f & (kCancelled | kAbandoned)) return writeFailure();
        if (t - cachedHead_ >= capacity_) {
            cachedHead_ = head_.load(std::memory_order_acquire);
            if (t - cachedHead_ >= capacity_) {
                const ChannelStatus s = waitWritable(t, blockedNs);
                if (s != ChannelStatus::Ok) return s;
            }
        }
        *slot = t;
        return ChannelStatus::Ok;
    }
    void endWrite(std::uint64_t slot) {
        const std::uint64_t t = slot + 1;
        if (strategy_ == WaitStrategy::Blocking) {
            // seq_cst store + seq_cst load pairs with the reader's
            // "announce waiting, then re-check" (Dekker): either we see the
            // reader waiting, or the reader sees this token.
            tail_.store(t, std::memory_order_seq_cst);
            // Clearing the flag here means one wake-up per sleep, not one per
            // token until the woken reader gets scheduled.
            if (readerWaiting_.load(std::memory_order_seq_cst) != 0 &&
                readerWaiting_.exchange(0, std::memory_order_seq_cst) != 0) {
                wakeReader();
            }
        } else {
            tail_.store(t, std::memory_order_release);
        }
        if (t - cachedHead_ > highWaterLocal_) updateHighWater(t);
    }

    // Reader side. Waits while the ring is empty; on Ok, *slot is the ring
    // position to take.
    ChannelStatus beginRead(std::uint64_t* slot, std::atomic<std::uint64_t>* blockedNs) {
        const std::uint64_t h = head_.load(std::memory_order_relaxed);
        if (flags_.load(std::memory_order_relaxed) & kCancelled) return ChannelStatus::Cancelled;
        if (h == cachedTail_) {
            cachedTail_ = tail_.load(std::memory_order_acquire);
            if (h == cachedTail_) {
                const ChannelStatus s = waitReadable(h, blockedNs);
                if (s != ChannelStatus::Ok) return s;
            }
        }
        *slot = h;
        return ChannelStatus::Ok;
    }
    void endRead(std::uint64_t slot) {
        const std::uint64_t h = slot + 1;
        if (strategy_ == WaitStrategy::Blocking) {
            head_.store(h, std::memory_order_seq_cst);
            if (writerWaiting_.load(std::memory_order_seq_cst) != 0 &&
                writerWaiting_.exchange(0, std::memory_order_seq_cst) != 0) {
                wakeWriter();
            }
        } else {
            head_.store(h, std::memory_order_release);
        }
    }

    std::size_t slotIndex(std::uint64_t slot) const {
        return static_cast<std::size_t>(slot & mask_);
    }
    // Positions of the tokens still queued; only meaningful once neither
    // endpoint is in use (the channel's destructor).
    std::uint64_t queuedBegin() const { return head_.load(std::memory_order_acquire); }
    std::uint64_t queuedEnd() const { return tail_.load(std::memory_order_acquire); }
    std::size_t slotCount() const { return mask_ + 1; }

private:
    static constexpr std::uint32_t kClosed = 1;
    static constexpr std::uint32_t kCancelled = 2;
    static constexpr std::uint32_t kAbandoned = 4;

    ChannelStatus writeFailure() const;
    ChannelStatus waitWritable(std::uint64_t tail, std::atomic<std::uint64_t>* blockedNs);
    ChannelStatus waitReadable(std::uint64_t head, std::atomic<std::uint64_t>* blockedNs);
    void wakeReader();
    void wakeWriter();
    void wakeAll();
    void updateHighWater(std::uint64_t tail);

    // Read-mostly configuration and flags.
    const std::string name_;
    const std::size_t capacity_;
    const std::uint64_t mask_;
    const WaitStrategy strategy_;
    std::string writerProcess_;
    std::string readerProcess_;
    std::atomic<std::uint32_t> flags_{0};
    std::atomic<std::uint32_t> readerWaiting_{0};
    std::atomic<std::uint32_t> writerWaiting_{0};

    // Writer-owned line.
    alignas(64) std::atomic<std::uint64_t> tail_{0};
    std::uint64_t cachedHead_ = 0;
    std::uint64_t highWaterLocal_ = 0;
    std::atomic<std::uint32_t> writerEpoch_{0};  // futex word the writer sleeps on
    std::atomic<std::uint64_t> writerBlockedNs_{0};
    std::atomic<std::uint64_t> highWater_{0};

    // Reader-owned line.
    alignas(64) std::atomic<std::uint64_t> head_{0};
    std::uint64_t cachedTail_ = 0;
    std::atomic<std::uint32_t> readerEpoch_{0};  // futex word the reader sleeps on
    std::atomic<std::uint64_t> readerBlockedNs_{0};
};

}  // namespace kpn
