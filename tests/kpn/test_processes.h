#pragma once
// Small processes the kpn tests build graphs from.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "kpn/port.h"
#include "kpn/process.h"

namespace kpn::test {

// Writes first, first+1, ..., first+count-1 (count < 0: forever).
class Source : public Process {
public:
    explicit Source(std::int64_t count, std::int64_t first = 0) : count_(count), first_(first) {}
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        for (std::int64_t i = 0; count_ < 0 || i < count_; ++i) {
            if (!out.write(first_ + i)) return;
        }
    }

private:
    std::int64_t count_;
    std::int64_t first_;
};

// Applies f to each token.
class Map : public Process {
public:
    explicit Map(std::function<std::int64_t(std::int64_t)> f) : f_(std::move(f)) {}
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        while (auto x = in.read()) {
            if (!out.write(f_(*x))) return;
        }
    }

private:
    std::function<std::int64_t(std::int64_t)> f_;
};

// Collects every token; the vector is read after Graph::wait().
class Sink : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    void run() override {
        while (auto x = in.read()) {
            got.push_back(*x);
            seen.fetch_add(1);
        }
        endedWith = in.status();
    }
    std::vector<std::int64_t> got;
    std::atomic<int> seen{0};
    ChannelStatus endedWith = ChannelStatus::Ok;
};

inline void busyFor(std::chrono::microseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
    }
}

// Deterministic pseudo-random value of (seed, k): splitmix64.
inline std::uint64_t mix(std::uint64_t seed, std::uint64_t k) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (k + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

}  // namespace kpn::test
