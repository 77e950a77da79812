// The replication transform: order preservation for N = 1..8, the ring of
// sequential state, and output identity under random delays and capacities.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "kpn/graph.h"
#include "test_processes.h"

namespace kpn {
namespace {

using namespace std::chrono_literals;
using test::mix;
using test::Sink;
using test::Source;

std::int64_t f(std::int64_t x) {
    return x * x + 3 * x + 1;
}

// f with a pseudo-random amount of work per token (0..200 us), so replicas
// finish out of order.
class RandomWork : public Process {
public:
    explicit RandomWork(std::uint64_t seed) : seed_(seed) {}
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        while (auto x = in.read()) {
            test::busyFor(
                std::chrono::microseconds(mix(seed_, static_cast<std::uint64_t>(*x)) % 200));
            if (!out.write(f(*x))) return;
        }
    }

private:
    std::uint64_t seed_;
};

TEST(Replication, ReplicationPreservesOrder) {
    constexpr std::int64_t kTokens = 300;
    for (int n = 1; n <= 8; ++n) {
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(kTokens)));
        ASSERT_TRUE(g.addReplicated("work", n, [n](int r) {
            return std::make_unique<RandomWork>(static_cast<std::uint64_t>(n * 100 + r));
        }));
        Sink* sink = g.add("sink", std::make_unique<Sink>()).value();
        ASSERT_TRUE(g.connect("src.out", "work.in", {.capacity = 4}));
        ASSERT_TRUE(g.connect("work.out", "sink.in", {.capacity = 4}));
        if (n > 1) {
            EXPECT_NE(g.find("work#" + std::to_string(n - 1)), nullptr);
            EXPECT_NE(g.find("work#split.in"), nullptr);
            EXPECT_NE(g.find("work#merge.out"), nullptr);
        }
        ASSERT_TRUE(g.start());
        Status s = g.wait();
        ASSERT_TRUE(s) << s.error().message;
        ASSERT_EQ(sink->got.size(), static_cast<std::size_t>(kTokens)) << "n=" << n;
        for (std::int64_t k = 0; k < kTokens; ++k) {
            ASSERT_EQ(sink->got[static_cast<std::size_t>(k)], f(k)) << "n=" << n << " k=" << k;
        }
    }
}

// Running sum over the stream, the sequential part passed around the ring:
// token k's replica reads the sum up to k-1 from its predecessor.
struct Tagged {
    std::int64_t value = 0;
    int replica = -1;
};

class RunningSum : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    OutPort<std::int64_t> who{*this, "who"};
    InPort<std::int64_t> ringIn{*this, "ring_in"};
    OutPort<std::int64_t> ringOut{*this, "ring_out"};
    void run() override {
        // This replica's first token is k = replica(); it then handles every
        // replicas()-th token.
        for (std::int64_t k = replica();; k += replicas()) {
            std::optional<std::int64_t> x = in.read();
            if (!x) return;
            // Parallel part: may run ahead of the predecessor.
            test::busyFor(std::chrono::microseconds(mix(7, static_cast<std::uint64_t>(k)) % 100));
            std::int64_t before = 0;
            if (k > 0) {
                std::optional<std::int64_t> prev = ringIn.read();
                if (!prev) return;
                before = *prev;
            }
            const std::int64_t sum = before + *x;
            if (!ringOut.write(sum)) return;
            if (!out.write(sum)) return;
            if (!who.write(replica())) return;
        }
    }
};

TEST(Replication, RingPassesStateInTokenOrder) {
    constexpr std::int64_t kTokens = 200;
    for (int n : {1, 2, 3, 5, 8}) {
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(kTokens, 1)));
        ASSERT_TRUE(g.addReplicated("sum", n, [](int) { return std::make_unique<RunningSum>(); },
                                    {.ringOut = "ring_out", .ringIn = "ring_in"}));
        Sink* sums = g.add("sums", std::make_unique<Sink>()).value();
        Sink* who = g.add("who", std::make_unique<Sink>()).value();
        ASSERT_TRUE(g.connect("src.out", "sum.in"));
        ASSERT_TRUE(g.connect("sum.out", "sums.in"));
        ASSERT_TRUE(g.connect("sum.who", "who.in"));
        ASSERT_TRUE(g.start());
        Status s = g.wait();
        ASSERT_TRUE(s) << s.error().message;
        ASSERT_EQ(sums->got.size(), static_cast<std::size_t>(kTokens));
        std::int64_t expect = 0;
        for (std::int64_t k = 0; k < kTokens; ++k) {
            expect += k + 1;
            ASSERT_EQ(sums->got[static_cast<std::size_t>(k)], expect) << "n=" << n << " k=" << k;
            ASSERT_EQ(who->got[static_cast<std::size_t>(k)], k % n) << "n=" << n << " k=" << k;
        }
    }
}

TEST(Replication, BadRingPortsAreErrors) {
    Graph g;
    Status s = g.addReplicated("sum", 2, [](int) { return std::make_unique<RunningSum>(); },
                               {.ringOut = "ring_out", .ringIn = "nope"});
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().message, "replicated process 'sum': no input port 'nope' for the ring");
    EXPECT_FALSE(g.addReplicated("x", 0, [](int) { return std::make_unique<RunningSum>(); }));
    Status mixed = g.addReplicated("m", 2, [](int r) -> std::unique_ptr<Process> {
        if (r == 0) return std::make_unique<RandomWork>(1);
        return std::make_unique<Sink>();
    });
    ASSERT_FALSE(mixed);
    EXPECT_EQ(mixed.error().message,
              "replicated process 'm': replica 1 has other ports than replica 0");
}

// Sleeps a pseudo-random 0..300 us before passing a token on.
class Jitter : public Process {
public:
    explicit Jitter(std::uint64_t seed) : seed_(seed) {}
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        for (std::uint64_t i = 0;; ++i) {
            auto x = in.read();
            if (!x) return;
            const std::uint64_t r = mix(seed_, i);
            if (r % 4 == 0) std::this_thread::sleep_for(std::chrono::microseconds(r % 300));
            if (!out.write(f(*x) % 1000003)) return;
        }
    }

private:
    std::uint64_t seed_;
};

TEST(Replication, IdenticalOutputUnderRandomDelaysAndCapacities) {
    constexpr std::int64_t kTokens = 400;
    std::vector<std::int64_t> reference;
    for (std::int64_t k = 0; k < kTokens; ++k) reference.push_back(f(f(k) % 1000003) % 1000003);
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        auto capacity = [&](std::uint64_t i) {
            return static_cast<std::size_t>(1 + mix(seed, 1000 + i) % 64);  // 1..64
        };
        const WaitStrategy ws = seed % 2 ? WaitStrategy::Blocking : WaitStrategy::SpinYield;
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(kTokens)));
        ASSERT_TRUE(g.addReplicated("a", static_cast<int>(1 + seed % 4),
                                    [seed](int r) {
                                        return std::make_unique<Jitter>(
                                            seed * 10 + static_cast<std::uint64_t>(r));
                                    },
                                    {.fan = {.capacity = capacity(0), .strategy = ws}}));
        ASSERT_TRUE(g.addReplicated("b", static_cast<int>(1 + (seed * 3) % 5),
                                    [seed](int r) {
                                        return std::make_unique<Jitter>(
                                            seed * 20 + static_cast<std::uint64_t>(r));
                                    },
                                    {.fan = {.capacity = capacity(1), .strategy = ws}}));
        Sink* sink = g.add("sink", std::make_unique<Sink>()).value();
        ASSERT_TRUE(g.connect("src.out", "a.in", {.capacity = capacity(2), .strategy = ws}));
        ASSERT_TRUE(g.connect("a.out", "b.in", {.capacity = capacity(3), .strategy = ws}));
        ASSERT_TRUE(g.connect("b.out", "sink.in", {.capacity = capacity(4), .strategy = ws}));
        ASSERT_TRUE(g.start());
        Status s = g.wait();
        ASSERT_TRUE(s) << s.error().message;
        EXPECT_EQ(sink->got, reference) << "seed " << seed;
    }
}

// One output per input is the replication contract; a replica that emits two
// makes the collector fail loudly rather than reorder silently.
class Doubler : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        while (auto x = in.read()) {
            if (!out.write(*x)) return;
            if (replica() == 1 && !out.write(*x)) return;
        }
    }
};

TEST(Replication, BrokenOneToOneContractIsAnError) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(2)));
    ASSERT_TRUE(g.addReplicated("d", 2, [](int) { return std::make_unique<Doubler>(); }));
    ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "d.in"));
    ASSERT_TRUE(g.connect("d.out", "sink.in"));
    ASSERT_TRUE(g.start());
    Status s = g.wait();
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("process 'd#merge.out' threw"), std::string::npos)
        << s.error().message;
}

}  // namespace
}  // namespace kpn
