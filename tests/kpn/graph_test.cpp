// Conformance of Graph with the KPN rules: end of stream through a chain,
// cancellation of blocked processes, exception propagation, wiring errors.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>

#include "kpn/graph.h"
#include "test_processes.h"

namespace kpn {
namespace {

using namespace std::chrono_literals;
using test::Map;
using test::Sink;
using test::Source;

TEST(GraphRules, EndOfStreamThroughChain) {
    for (WaitStrategy ws : {WaitStrategy::Blocking, WaitStrategy::SpinYield}) {
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(1000)));
        ASSERT_TRUE(g.add("a", std::make_unique<Map>([](std::int64_t x) { return x + 1; })));
        ASSERT_TRUE(g.add("b", std::make_unique<Map>([](std::int64_t x) { return 2 * x; })));
        Sink* sink = g.add("sink", std::make_unique<Sink>()).value();
        ASSERT_TRUE(g.connect("src.out", "a.in", {.capacity = 1, .strategy = ws}));
        ASSERT_TRUE(g.connect("a.out", "b.in", {.capacity = 3, .strategy = ws}));
        ASSERT_TRUE(g.connect("b.out", "sink.in", {.capacity = 2, .strategy = ws}));
        ASSERT_TRUE(g.start());
        Status s = g.wait();
        ASSERT_TRUE(s) << s.error().message;
        ASSERT_EQ(sink->got.size(), 1000u);
        for (std::int64_t i = 0; i < 1000; ++i) {
            EXPECT_EQ(sink->got[static_cast<std::size_t>(i)], 2 * (i + 1));
        }
        EXPECT_EQ(sink->endedWith, ChannelStatus::EndOfStream);
    }
}

// A process that blocks reading `in` forever: nothing is ever written to it.
class Stuck : public Process {
public:
    InPort<std::int64_t> data{*this, "data"};  // never read: its writer fills it
    InPort<std::int64_t> in{*this, "in"};      // read: stays empty
    OutPort<std::int64_t> out{*this, "out"};   // never written
    void run() override {
        while (auto x = in.read()) {
        }
    }
};

TEST(GraphRules, CancelWhileProducerBlockedOnFullAndConsumerOnEmpty) {
    for (WaitStrategy ws : {WaitStrategy::Blocking, WaitStrategy::SpinYield}) {
        Graph g;
        ASSERT_TRUE(g.add("producer", std::make_unique<Source>(-1)));
        ASSERT_TRUE(g.add("x", std::make_unique<Stuck>()));
        ASSERT_TRUE(g.add("y", std::make_unique<Stuck>()));
        ASSERT_TRUE(g.add("z", std::make_unique<Source>(0)));  // ends at once
        ASSERT_TRUE(g.connect("producer.out", "x.data", {.capacity = 4, .strategy = ws}));
        // x and y each wait on empty for the other's (never written) output.
        ASSERT_TRUE(g.connect("x.out", "y.in", {.capacity = 4, .strategy = ws}));
        ASSERT_TRUE(g.connect("y.out", "x.in", {.capacity = 4, .strategy = ws}));
        ASSERT_TRUE(g.connect("z.out", "y.data", {.capacity = 4, .strategy = ws}));
        ASSERT_TRUE(g.start());
        // Wait until the producer has filled its FIFO and is blocked.
        for (int i = 0; i < 500 && g.snapshot().channels[0].fill < 4; ++i)
            std::this_thread::sleep_for(2ms);
        ASSERT_EQ(g.snapshot().channels[0].fill, 4u);
        std::this_thread::sleep_for(20ms);
        const auto t0 = std::chrono::steady_clock::now();
        g.cancel();
        Status s = g.wait();
        const auto joined = std::chrono::steady_clock::now() - t0;
        EXPECT_LT(joined, 100ms) << toString(ws);
        ASSERT_FALSE(s);
        EXPECT_NE(s.error().message.find("cancelled"), std::string::npos) << s.error().message;
    }
}

class Thrower : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        while (auto x = in.read()) {
            if (*x == 7) throw std::runtime_error("bad token 7");
            if (!out.write(*x)) return;
        }
    }
};

TEST(GraphRules, ExceptionPropagationNamesProcess) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(-1)));  // never ends by itself
    ASSERT_TRUE(g.add("mid", std::make_unique<Thrower>()));
    ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "mid.in", {.capacity = 2}));
    ASSERT_TRUE(g.connect("mid.out", "sink.in", {.capacity = 2}));
    ASSERT_TRUE(g.start());
    Status s = g.wait();
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().message, "process 'mid' threw: bad token 7");
    const GraphSnapshot snap = g.snapshot();
    for (const ProcessStats& p : snap.processes) {
        EXPECT_NE(p.state, ProcessState::Running) << p.name;
        if (p.name == "mid") {
            EXPECT_EQ(p.state, ProcessState::Failed);
        }
    }
    for (const ChannelStats& c : snap.channels) EXPECT_TRUE(c.cancelled) << c.name;
}

TEST(GraphRules, ExceptionInReplicaNamesReplica) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(100)));
    ASSERT_TRUE(g.addReplicated("mid", 3, [](int) { return std::make_unique<Thrower>(); }));
    ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "mid.in"));
    ASSERT_TRUE(g.connect("mid.out", "sink.in"));
    ASSERT_TRUE(g.start());
    Status s = g.wait();
    ASSERT_FALSE(s);
    // Token 7 goes to replica 7 mod 3.
    EXPECT_EQ(s.error().message, "process 'mid#1' threw: bad token 7");
}

TEST(GraphWiring, PortsConnectOnce) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(1)));
    ASSERT_TRUE(g.add("a", std::make_unique<Sink>()));
    ASSERT_TRUE(g.add("b", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "a.in"));
    Status again = g.connect("src.out", "b.in");
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error().message, "port src.out is already connected");
}

class DoubleSink : public Process {
public:
    InPort<double> in{*this, "in"};
    void run() override {
        while (in.read()) {
        }
    }
};

TEST(GraphWiring, Errors) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(1)));
    ASSERT_TRUE(g.add("d", std::make_unique<DoubleSink>()));
    ASSERT_TRUE(g.add("s", std::make_unique<Sink>()));
    Status typed = g.connect("src.out", "d.in");
    ASSERT_FALSE(typed);
    EXPECT_NE(typed.error().message.find("tokens of type long"), std::string::npos)
        << typed.error().message;
    EXPECT_NE(typed.error().message.find("tokens of type double"), std::string::npos);
    EXPECT_EQ(g.connect("src.nope", "s.in").error().message,
              "'src.nope': process 'src' has no such output port");
    EXPECT_EQ(g.connect("nobody.out", "s.in").error().message, "'nobody.out': no process 'nobody'");
    EXPECT_EQ(g.connect("src", "s.in").error().message, "'src': expected <process>.<port>");
    EXPECT_EQ(g.connect("src.out", "s.in", {.capacity = 0}).error().message,
              "channel src.out->s.in: capacity must be >= 1 token");
    EXPECT_EQ(g.add("s", std::make_unique<Sink>()).error().message,
              "process name 's' is already used");
    EXPECT_FALSE(g.add("a.b", std::make_unique<Sink>()));
    EXPECT_FALSE(g.add("a#b", std::make_unique<Sink>()));
    Status unconnected = g.start();
    ASSERT_FALSE(unconnected);
    EXPECT_EQ(unconnected.error().message, "port src.out is not connected");
    EXPECT_FALSE(g.wait());  // never started
}

TEST(GraphWiring, StartsOnce) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(3)));
    ASSERT_TRUE(g.add("s", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "s.in"));
    ASSERT_TRUE(g.start());
    EXPECT_FALSE(g.start());
    EXPECT_FALSE(g.connect("src.out", "s.in"));
    EXPECT_TRUE(g.wait());
}

TEST(GraphRules, CancelAfterTheLastProcessEndedKeepsSuccess) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(3)));
    Sink* sink = g.add("s", std::make_unique<Sink>()).value();
    ASSERT_TRUE(g.connect("src.out", "s.in"));
    ASSERT_TRUE(g.start());
    for (int i = 0; i < 1000 && sink->seen.load() < 3; ++i) std::this_thread::sleep_for(1ms);
    for (int i = 0; i < 1000 && g.snapshot().processes[1].state == ProcessState::Running; ++i) {
        std::this_thread::sleep_for(1ms);
    }
    g.cancel();
    EXPECT_TRUE(g.wait());
    EXPECT_EQ(sink->got.size(), 3u);
}

TEST(GraphWiring, DestructorCancelsARunningGraph) {
    const auto t0 = std::chrono::steady_clock::now();
    {
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(-1)));
        ASSERT_TRUE(g.add("x", std::make_unique<Stuck>()));
        ASSERT_TRUE(g.add("z", std::make_unique<Source>(0)));
        ASSERT_TRUE(g.add("w", std::make_unique<Sink>()));
        ASSERT_TRUE(g.connect("src.out", "x.data"));
        ASSERT_TRUE(g.connect("z.out", "x.in"));
        ASSERT_TRUE(g.connect("x.out", "w.in"));
        ASSERT_TRUE(g.start());
        std::this_thread::sleep_for(10ms);
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
}

}  // namespace
}  // namespace kpn
