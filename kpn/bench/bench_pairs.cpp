#include "bench_pairs.h"

#include <sched.h>

#include <benchmark/benchmark.h>

#include <boost/lockfree/spsc_queue.hpp>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "kpn/endpoints.h"

namespace kpn::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Payload {
    std::uint64_t value = 0;
};
// Pointer tokens own nothing here, so the loop measures the hand-off and not
// the allocator.
struct NoDelete {
    void operator()(Payload*) const {}
};
using PayloadPtr = std::unique_ptr<Payload, NoDelete>;

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// boost's queue has no waiting of its own; users spin, then yield.
template <typename Q, typename T>
void boostPush(Q& q, const T& v) {
    for (unsigned i = 0; !q.push(v); ++i) {
        if (i < 128) {
            relax();
        } else {
            std::this_thread::yield();
        }
    }
}

template <typename Q, typename T>
T boostPop(Q& q) {
    T v{};
    for (unsigned i = 0; !q.pop(v); ++i) {
        if (i < 128) {
            relax();
        } else {
            std::this_thread::yield();
        }
    }
    return v;
}

template <typename T, typename Make, typename Check>
double kpnThroughput(WaitStrategy ws, std::size_t capacity, std::uint64_t tokens, Make make,
                     Check check) {
    auto ends = makeChannel<T>("bench", capacity, ws);
    const auto t0 = Clock::now();
    std::thread producer([&] {
        pinToAllowed(0);
        for (std::uint64_t i = 0; i < tokens; ++i) ends.writer.write(make(i));
    });
    pinToAllowed(1);
    std::uint64_t sum = 0;
    for (std::uint64_t i = 0; i < tokens; ++i) sum += check(*ends.reader.read());
    producer.join();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    benchmark::DoNotOptimize(sum);
    return s;
}

template <typename T, typename Make, typename Check>
double boostThroughput(std::size_t capacity, std::uint64_t tokens, Make make, Check check) {
    boost::lockfree::spsc_queue<T> q(capacity);
    const auto t0 = Clock::now();
    std::thread producer([&] {
        pinToAllowed(0);
        for (std::uint64_t i = 0; i < tokens; ++i) boostPush(q, make(i));
    });
    pinToAllowed(1);
    std::uint64_t sum = 0;
    for (std::uint64_t i = 0; i < tokens; ++i) sum += check(boostPop<decltype(q), T>(q));
    producer.join();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    benchmark::DoNotOptimize(sum);
    return s;
}

}  // namespace

const char* implName(Impl impl) {
    switch (impl) {
        case Impl::KpnBlocking:
            return "kpn-blocking";
        case Impl::KpnSpin:
            return "kpn-spin";
        case Impl::Boost:
            return "boost-spsc";
    }
    return "?";
}

const char* tokenName(Token token) {
    return token == Token::Int ? "int" : "pointer";
}

void pinToAllowed(int i) {
    if (const char* pin = std::getenv("KPN_BENCH_PIN"); pin && std::string(pin) == "0") return;
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return;
    std::vector<int> cores;
    for (int c = 0; c < CPU_SETSIZE; ++c) {
        if (CPU_ISSET(c, &allowed)) cores.push_back(c);
    }
    if (cores.size() < 2) return;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cores[static_cast<std::size_t>(i) % cores.size()], &one);
    sched_setaffinity(0, sizeof(one), &one);
}

double throughputSeconds(Impl impl, Token token, std::size_t capacity, std::uint64_t tokens) {
    static std::vector<Payload> pool(1024);
    auto makeInt = [](std::uint64_t i) { return static_cast<int>(i); };
    auto checkInt = [](int v) { return static_cast<std::uint64_t>(v); };
    auto makeRaw = [](std::uint64_t i) { return &pool[i % pool.size()]; };
    auto checkRaw = [](Payload* p) { return p->value; };
    auto makePtr = [](std::uint64_t i) { return PayloadPtr(&pool[i % pool.size()]); };
    auto checkPtr = [](const PayloadPtr& p) { return p ? p->value : 0; };
    const WaitStrategy ws =
        impl == Impl::KpnSpin ? WaitStrategy::SpinYield : WaitStrategy::Blocking;
    if (impl == Impl::Boost) {
        return token == Token::Int ? boostThroughput<int>(capacity, tokens, makeInt, checkInt)
                                   : boostThroughput<Payload*>(capacity, tokens, makeRaw, checkRaw);
    }
    return token == Token::Int ? kpnThroughput<int>(ws, capacity, tokens, makeInt, checkInt)
                               : kpnThroughput<PayloadPtr>(ws, capacity, tokens, makePtr, checkPtr);
}

std::vector<double> pingPongHandoffNs(Impl impl, int rounds) {
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(rounds));
    if (impl == Impl::Boost) {
        boost::lockfree::spsc_queue<int> ping(1), pong(1);
        std::thread echo([&] {
            pinToAllowed(0);
            for (int i = 0; i < rounds; ++i) boostPush(pong, boostPop<decltype(ping), int>(ping));
        });
        pinToAllowed(1);
        for (int i = 0; i < rounds; ++i) {
            const auto t0 = Clock::now();
            boostPush(ping, i);
            boostPop<decltype(pong), int>(pong);
            out.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / 2);
        }
        echo.join();
        return out;
    }
    const WaitStrategy ws =
        impl == Impl::KpnSpin ? WaitStrategy::SpinYield : WaitStrategy::Blocking;
    auto ping = makeChannel<int>("ping", 1, ws);
    auto pong = makeChannel<int>("pong", 1, ws);
    std::thread echo([&] {
        pinToAllowed(0);
        while (auto v = ping.reader.read()) pong.writer.write(*v);
    });
    pinToAllowed(1);
    for (int i = 0; i < rounds; ++i) {
        const auto t0 = Clock::now();
        ping.writer.write(i);
        pong.reader.read();
        out.push_back(std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / 2);
    }
    ping.writer.close();
    echo.join();
    return out;
}

}  // namespace kpn::bench
