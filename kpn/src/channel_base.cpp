#include "kpn/channel_base.h"

#include <sched.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <stdexcept>

#include "futex.h"

namespace kpn {
namespace {

// Short busy-poll before sleeping or yielding: a hand-off that completes
// within a couple of microseconds never pays for a syscall.
constexpr unsigned kSpinIterations = 128;
// Blocking strategy: then a few sched_yield()s before the futex sleep. On a
// loaded machine the other side is often just descheduled; a thread that
// yields stays runnable and resumes in its next slot, whereas a sleeper pays
// a full wake-up latency on top. Bounded, so a blocked endpoint still costs
// next to no CPU.
constexpr unsigned kYieldIterations = 16;

std::uint64_t nowNs() {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count());
}

std::uint64_t ringMask(std::size_t capacity) {
    if (capacity == 0) throw std::invalid_argument("kpn channel: capacity must be >= 1 token");
    return std::bit_ceil(static_cast<std::uint64_t>(capacity)) - 1;
}

void account(std::atomic<std::uint64_t>& channelCounter, std::atomic<std::uint64_t>* owner,
             std::uint64_t startNs) {
    const std::uint64_t waited = nowNs() - startNs;
    channelCounter.fetch_add(waited, std::memory_order_relaxed);
    if (owner) owner->fetch_add(waited, std::memory_order_relaxed);
}

}  // namespace

ChannelBase::ChannelBase(std::string name, std::size_t capacity, WaitStrategy strategy)
    : name_(std::move(name)), capacity_(capacity), mask_(ringMask(capacity)), strategy_(strategy) {}

ChannelBase::~ChannelBase() = default;

void ChannelBase::setEndpointNames(std::string writerProcess, std::string readerProcess) {
    writerProcess_ = std::move(writerProcess);
    readerProcess_ = std::move(readerProcess);
}

void ChannelBase::close() {
    flags_.fetch_or(kClosed, std::memory_order_seq_cst);
    wakeAll();
}

void ChannelBase::abandon() {
    flags_.fetch_or(kAbandoned, std::memory_order_seq_cst);
    wakeAll();
}

void ChannelBase::cancel() {
    flags_.fetch_or(kCancelled, std::memory_order_seq_cst);
    wakeAll();
}

ChannelStatus ChannelBase::writeFailure() const {
    const std::uint32_t f = flags_.load(std::memory_order_acquire);
    return (f & kCancelled) ? ChannelStatus::Cancelled : ChannelStatus::ReaderGone;
}

ChannelStatus ChannelBase::waitWritable(std::uint64_t tail, std::atomic<std::uint64_t>* blockedNs) {
    const std::uint64_t start = nowNs();
    ChannelStatus result = ChannelStatus::Ok;
    for (unsigned spins = 0;; ++spins) {
        const std::uint32_t f = flags_.load(std::memory_order_acquire);
        if (f & (kCancelled | kAbandoned)) {
            result = writeFailure();
            break;
        }
        cachedHead_ = head_.load(std::memory_order_acquire);
        if (tail - cachedHead_ < capacity_) break;
        if (spins < kSpinIterations) {
            detail::cpuRelax();
            continue;
        }
        if (strategy_ == WaitStrategy::SpinYield || spins < kSpinIterations + kYieldIterations) {
            sched_yield();
            continue;
        }
        const std::uint32_t epoch = writerEpoch_.load(std::memory_order_acquire);
        writerWaiting_.store(1, std::memory_order_seq_cst);
        if (tail - head_.load(std::memory_order_seq_cst) >= capacity_ &&
            flags_.load(std::memory_order_seq_cst) == f) {
            detail::futexWait(&writerEpoch_, epoch);
        }
        writerWaiting_.store(0, std::memory_order_relaxed);
    }
    account(writerBlockedNs_, blockedNs, start);
    return result;
}

ChannelStatus ChannelBase::waitReadable(std::uint64_t head, std::atomic<std::uint64_t>* blockedNs) {
    const std::uint64_t start = nowNs();
    ChannelStatus result = ChannelStatus::Ok;
    for (unsigned spins = 0;; ++spins) {
        // Flags before tail: close() is ordered after the last token, so a
        // reader that sees "closed" and then an unchanged tail has drained.
        const std::uint32_t f = flags_.load(std::memory_order_acquire);
        if (f & kCancelled) {
            result = ChannelStatus::Cancelled;
            break;
        }
        cachedTail_ = tail_.load(std::memory_order_acquire);
        if (cachedTail_ != head) break;
        if (f & kClosed) {
            result = ChannelStatus::EndOfStream;
            break;
        }
        if (spins < kSpinIterations) {
            detail::cpuRelax();
            continue;
        }
        if (strategy_ == WaitStrategy::SpinYield || spins < kSpinIterations + kYieldIterations) {
            sched_yield();
            continue;
        }
        const std::uint32_t epoch = readerEpoch_.load(std::memory_order_acquire);
        readerWaiting_.store(1, std::memory_order_seq_cst);
        if (tail_.load(std::memory_order_seq_cst) == head &&
            flags_.load(std::memory_order_seq_cst) == f) {
            detail::futexWait(&readerEpoch_, epoch);
        }
        readerWaiting_.store(0, std::memory_order_relaxed);
    }
    account(readerBlockedNs_, blockedNs, start);
    return result;
}

void ChannelBase::wakeReader() {
    readerEpoch_.fetch_add(1, std::memory_order_release);
    detail::futexWakeOne(&readerEpoch_);
}

void ChannelBase::wakeWriter() {
    writerEpoch_.fetch_add(1, std::memory_order_release);
    detail::futexWakeOne(&writerEpoch_);
}

void ChannelBase::wakeAll() {
    readerEpoch_.fetch_add(1, std::memory_order_seq_cst);
    writerEpoch_.fetch_add(1, std::memory_order_seq_cst);
    detail::futexWakeAll(&readerEpoch_);
    detail::futexWakeAll(&writerEpoch_);
}

void ChannelBase::updateHighWater(std::uint64_t tail) {
    cachedHead_ = head_.load(std::memory_order_acquire);
    const std::uint64_t fill = tail - cachedHead_;
    if (fill > highWaterLocal_) {
        highWaterLocal_ = fill;
        highWater_.store(fill, std::memory_order_relaxed);
    }
}

ChannelStats ChannelBase::stats() const {
    ChannelStats s;
    s.name = name_;
    s.writerProcess = writerProcess_;
    s.readerProcess = readerProcess_;
    s.capacity = capacity_;
    s.strategy = strategy_;
    // head before tail: both only grow, so tail >= head holds for the pair.
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    const std::uint64_t t = tail_.load(std::memory_order_acquire);
    s.tokens = h;
    s.written = t;
    // The two loads are not one atomic step; clamp what a racing pair of
    // updates can make look like an overfull ring.
    s.fill = static_cast<std::size_t>(std::min<std::uint64_t>(t - h, capacity_));
    s.highWater = static_cast<std::size_t>(highWater_.load(std::memory_order_relaxed));
    s.writerBlockedNs = writerBlockedNs_.load(std::memory_order_relaxed);
    s.readerBlockedNs = readerBlockedNs_.load(std::memory_order_relaxed);
    const std::uint32_t f = flags_.load(std::memory_order_acquire);
    s.closed = (f & kClosed) != 0;
    s.cancelled = (f & kCancelled) != 0;
    return s;
}

}  // namespace kpn
