// Monitoring: channel and process counters, snapshots while running, and the
// bottleneck report.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "kpn/graph.h"
#include "kpn/report.h"
#include "kpn/report_json.h"
#include "test_processes.h"

namespace kpn {
namespace {

using namespace std::chrono_literals;
using test::Sink;
using test::Source;

// Takes 3 ms per token, sleeping so the test is robust on a loaded machine.
// The sleep is work (busy, i.e. not inside a channel wait), or with
// `waitsOutsideChannels` a wait for a result outside the channels (as
// tracking waits for an adjustment in shared memory), said so.
class Slow : public Process {
public:
    explicit Slow(bool waitsOutsideChannels = false)
        : waits_(waitsOutsideChannels), wait_(waits_ ? declareWait("results", "feeder") : -1) {}
    InPort<std::int64_t> in{*this, "in"};
    OutPort<std::int64_t> out{*this, "out"};
    void run() override {
        while (auto x = in.read()) {
            if (waits_) {
                BlockedScope waiting(*this, wait_);
                std::this_thread::sleep_for(3ms);
            } else {
                std::this_thread::sleep_for(3ms);
            }
            if (!out.write(*x)) return;
        }
    }

private:
    bool waits_;
    int wait_;
};

// src -> `name` -> sink, channels of capacity 4.
void addPipeline(Graph& g, int tokens, const std::string& name, std::unique_ptr<Process> middle) {
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(tokens)));
    ASSERT_TRUE(g.add(name, std::move(middle)));
    ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", name + ".in", {.capacity = 4}));
    ASSERT_TRUE(g.connect(name + ".out", "sink.in", {.capacity = 4}));
}

const ChannelStats& channel(const GraphSnapshot& s, const std::string& name) {
    for (const ChannelStats& c : s.channels) {
        if (c.name == name) return c;
    }
    throw std::runtime_error("no channel " + name);
}

const ProcessStats& process(const GraphSnapshot& s, const std::string& name) {
    for (const ProcessStats& p : s.processes) {
        if (p.name == name) return p;
    }
    throw std::runtime_error("no process " + name);
}

TEST(Monitoring, WaitsOutsideChannelsCountAsBlocked) {
    constexpr int kTokens = 30;
    Graph g;
    addPipeline(g, kTokens, "waiter", std::make_unique<Slow>(true));
    ASSERT_FALSE(HasFatalFailure());
    ASSERT_TRUE(g.start());
    ASSERT_TRUE(g.wait());
    const GraphSnapshot s = g.snapshot();
    const ProcessStats& w = process(s, "waiter");
    EXPECT_GE(w.blockedNs, static_cast<std::uint64_t>(kTokens) * 3'000'000u);
    EXPECT_EQ(w.busyNs + w.blockedNs, w.elapsedNs);
    EXPECT_LT(w.busyNs, w.elapsedNs / 2);
    // The declared wait has its own counter, a part of the blocked time.
    ASSERT_EQ(w.waits.size(), 1u);
    EXPECT_EQ(w.waits[0].what, "results");
    EXPECT_EQ(w.waits[0].producer, "feeder");
    EXPECT_GE(w.waits[0].blockedNs, static_cast<std::uint64_t>(kTokens) * 3'000'000u);
    EXPECT_LE(w.waits[0].blockedNs, w.blockedNs);
    EXPECT_TRUE(process(s, "src").waits.empty());
    const Report r = makeReport(s);
    ASSERT_EQ(r.waits.size(), 1u);
    EXPECT_EQ(r.waits[0].process, "waiter");
    EXPECT_GT(r.waits[0].blockedShare, 0.0);
    EXPECT_LE(r.waits[0].blockedShare, 1.0);
    const std::string text = formatReport(r);
    EXPECT_NE(text.find("wait outside channels"), std::string::npos) << text;
    const nlohmann::json j = r;
    EXPECT_EQ(j["waits"][0]["what"], "results");
    EXPECT_EQ(j["waits"][0]["producer"], "feeder");
    bool found = false;
    for (const auto& p : j["snapshot"]["processes"])
        if (p["name"] == "waiter") found = p["waits"][0]["blocked_ns"].get<std::uint64_t>() == w.waits[0].blockedNs;
    EXPECT_TRUE(found) << j.dump();
}

// The SLAM network's shape: T feeds LM through a FIFO that never fills, and
// waits instead for LM's results in shared memory (a declared wait). That
// wait is the upstream evidence; without it the verdict cannot be confirmed.
TEST(Monitoring, DeclaredWaitIsUpstreamEvidenceForItsProducer) {
    auto snapshot = [](std::uint64_t waitNs0, std::uint64_t waitNs1) {
        GraphSnapshot s;
        s.elapsedNs = 1000;
        s.processes.push_back({"T#0", "T", false, {}, ProcessState::Finished, 1000, 700, 300, {}, {}});
        s.processes.back().waits.push_back({"adjustments", "LM", waitNs0});
        s.processes.push_back({"T#1", "T", false, {}, ProcessState::Finished, 1000, 700, 300, {}, {}});
        s.processes.back().waits.push_back({"adjustments", "LM", waitNs1});
        s.processes.push_back({"LM", "", false, {}, ProcessState::Finished, 1000, 300, 700, {}, {}});
        s.processes.push_back({"LC", "", false, {}, ProcessState::Finished, 1000, 990, 10, {}, {}});
        ChannelStats in;
        in.name = "T#merge.out.out->LM.in";
        in.writerProcess = "T#merge.out";
        in.readerProcess = "LM";
        s.processes.push_back({"T#merge.out", "T", true, {}, ProcessState::Finished, 1000, 999, 1, {}, {}});
        s.channels.push_back(in);
        ChannelStats out;
        out.name = "LM.out->LC.in";
        out.writerProcess = "LM";
        out.readerProcess = "LC";
        out.readerBlockedNs = 900;
        s.channels.push_back(out);
        return s;
    };
    // The replicas take turns: 30% + 30% of the run waiting for LM.
    const Report r = makeReport(snapshot(300, 300));
    EXPECT_EQ(r.bottleneck, "LM");
    EXPECT_TRUE(r.fifoEvidence) << r.reason;
    EXPECT_NE(r.reason.find("blocked on full 0%, waiting for its adjustments 60%"), std::string::npos)
        << r.reason;
    ASSERT_EQ(r.waits.size(), 2u);
    EXPECT_DOUBLE_EQ(r.waits[1].blockedShare, 0.3);

    const Report weak = makeReport(snapshot(100, 100));
    EXPECT_EQ(weak.bottleneck, "LM");
    EXPECT_FALSE(weak.fifoEvidence) << weak.reason;
    EXPECT_NE(weak.reason.find("waiting for its adjustments 20%"), std::string::npos) << weak.reason;
}

// With LocalMapping replicated, each replica is less busy than tracking,
// which waits for their results most of the run: LocalMapping paces it.
TEST(Monitoring, CandidateWaitingMostlyForAnotherDefersToIt) {
    GraphSnapshot s;
    s.elapsedNs = 1000;
    s.processes.push_back({"T", "", false, {}, ProcessState::Finished, 1000, 550, 450, {}, {}});
    s.processes.back().waits.push_back({"adjustments", "LM", 520});
    s.processes.push_back({"LM#0", "LM", false, {}, ProcessState::Finished, 1000, 600, 400, {}, {}});
    s.processes.push_back({"LM#1", "LM", false, {}, ProcessState::Finished, 1000, 650, 350, {}, {}});
    const Report r = makeReport(s);
    EXPECT_EQ(r.bottleneck, "LM");
    EXPECT_EQ(r.bottleneckProcess, "LM#0");
    EXPECT_DOUBLE_EQ(r.bottleneckBusyShare, 0.4);
    EXPECT_NE(r.reason.find("T has the highest busy share (45%) but waits for LM's adjustments 52% of the run; "
                            "LM has busy share (40% on LM#0"),
              std::string::npos)
        << r.reason;
    EXPECT_TRUE(r.fifoEvidence) << r.reason;  // T's wait is the upstream side
    // Waiting less than half the run, tracking stays the bottleneck.
    s.processes[0].waits[0].blockedNs = 300;
    EXPECT_EQ(makeReport(s).bottleneck, "T");
}

// A report over the last seconds: the counters between two snapshots.
TEST(Monitoring, SnapshotDifferenceIsTheWindowBetweenTwoSnapshots) {
    GraphSnapshot a;
    a.elapsedNs = 1000;
    a.processes.push_back({"T", "", false, {5}, ProcessState::Running, 1000, 900, 100, {}, {}});
    a.processes.back().waits.push_back({"adjustments", "LM", 800});
    a.processes.push_back({"LM", "", false, {6}, ProcessState::Running, 1000, 100, 900, {}, {}});
    ChannelStats c;
    c.name = "T.out->LM.in";
    c.written = 10;
    c.tokens = 9;
    c.readerBlockedNs = 50;
    c.highWater = 3;
    a.channels.push_back(c);

    // The next 1000 ns: LM became idle and T busy.
    GraphSnapshot b = a;
    b.elapsedNs = 2000;
    b.processes[0] = {"T", "", false, {4}, ProcessState::Running, 2000, 1200, 800, {}, {}};
    b.processes[0].waits.push_back({"adjustments", "LM", 820});
    b.processes[1] = {"LM", "", false, {6}, ProcessState::Running, 2000, 1000, 1000, {}, {}};
    b.processes.push_back({"LC", "", false, {}, ProcessState::Running, 500, 400, 100, {}, {}});  // new
    b.channels[0].written = 30;
    b.channels[0].tokens = 29;
    b.channels[0].readerBlockedNs = 950;
    b.channels[0].fill = 1;

    const GraphSnapshot d = snapshotDifference(b, a);
    EXPECT_EQ(d.elapsedNs, 1000u);
    EXPECT_EQ(process(d, "T").elapsedNs, 1000u);
    EXPECT_EQ(process(d, "T").blockedNs, 300u);
    EXPECT_EQ(process(d, "T").busyNs, 700u);
    EXPECT_EQ(process(d, "T").waits[0].blockedNs, 20u);
    EXPECT_EQ(process(d, "T").cores, std::vector<int>{4});  // the later state
    EXPECT_EQ(process(d, "LM").blockedNs, 900u);
    EXPECT_EQ(process(d, "LC").elapsedNs, 500u);  // counts from zero
    EXPECT_EQ(channel(d, "T.out->LM.in").written, 20u);
    EXPECT_EQ(channel(d, "T.out->LM.in").tokens, 20u);
    EXPECT_EQ(channel(d, "T.out->LM.in").readerBlockedNs, 900u);
    EXPECT_EQ(channel(d, "T.out->LM.in").fill, 1u);
    EXPECT_EQ(channel(d, "T.out->LM.in").highWater, 3u);
    // Over the window T is the bottleneck; over the whole run LM is.
    EXPECT_EQ(makeReport(d).bottleneck, "T");
    EXPECT_EQ(makeReport(b).bottleneck, "LM");
    // Another graph's snapshot (counters restarted) is taken as it is.
    EXPECT_EQ(snapshotDifference(a, b).elapsedNs, a.elapsedNs);
}

// The live window: the run so far for the first half window, then from an
// anchor half a window to a window old, in the graph's elapsed time.
TEST(Monitoring, SnapshotWindowCoversTheLastHalfToWholeWindow) {
    auto at = [](std::uint64_t elapsed, std::uint64_t busy) {
        GraphSnapshot s;
        s.elapsedNs = elapsed;
        s.processes.push_back({"P", "", false, {}, ProcessState::Running, elapsed, elapsed - busy, busy, {}, {}});
        return s;
    };
    SnapshotWindow w(1000);
    EXPECT_EQ(w.update(at(100, 100)).elapsedNs, 100u);  // the run so far
    EXPECT_EQ(w.update(at(400, 400)).elapsedNs, 400u);
    // 500 after the first anchor (100): that anchor becomes the start.
    GraphSnapshot d = w.update(at(600, 400));
    EXPECT_EQ(d.elapsedNs, 500u);
    EXPECT_EQ(d.processes[0].busyNs, 300u);
    EXPECT_EQ(w.update(at(1000, 400)).elapsedNs, 900u);  // a window old at most
    d = w.update(at(1100, 400));                          // the anchor moves on to 600
    EXPECT_EQ(d.elapsedNs, 500u);
    EXPECT_EQ(d.processes[0].busyNs, 0u);  // idle since 600
    // A stopped graph's elapsed time stands still: the window is the end of its run.
    EXPECT_EQ(w.update(at(1100, 400)).elapsedNs, 500u);
    // Another graph (elapsed went back), and reset(): the run so far again.
    EXPECT_EQ(w.update(at(50, 50)).elapsedNs, 50u);
    w.reset();
    EXPECT_EQ(w.update(at(70, 70)).elapsedNs, 70u);
}

// A declared wait for the bottleneck from a process with no channel into it
// is a side of its own.
TEST(Monitoring, DeclaredWaitWithoutAChannelIsASideOfItsOwn) {
    GraphSnapshot s;
    s.elapsedNs = 1000;
    s.processes.push_back({"solver", "", false, {}, ProcessState::Finished, 1000, 100, 900, {}, {}});
    s.processes.push_back({"user", "", false, {}, ProcessState::Finished, 1000, 800, 200, {}, {}});
    s.processes.back().waits.push_back({"solutions", "solver", 800});
    const Report r = makeReport(s);
    EXPECT_EQ(r.bottleneck, "solver");
    EXPECT_TRUE(r.fifoEvidence) << r.reason;
    EXPECT_NE(r.reason.find("; user waiting for its solutions 80%"), std::string::npos) << r.reason;
    EXPECT_FALSE(r.inputBound);
    // A wait for another process is no evidence about this one; one for
    // something outside the graph for half the run says the graph keeps up
    // with its input.
    s.processes.back().waits[0].producer = "camera";
    const Report input = makeReport(s);
    EXPECT_FALSE(input.fifoEvidence);
    EXPECT_TRUE(input.inputBound);
    EXPECT_NE(input.reason.find("; the network keeps up with its input: user waited for solutions from camera 80%"),
              std::string::npos)
        << input.reason;
    s.processes.back().waits[0].blockedNs = 300;
    EXPECT_FALSE(makeReport(s).inputBound);
}

TEST(Monitoring, CountersAndBottleneck) {
    constexpr int kTokens = 60;
    Graph g;
    addPipeline(g, kTokens, "slow", std::make_unique<Slow>());
    ASSERT_FALSE(HasFatalFailure());
    ASSERT_TRUE(g.start());

    // Snapshots while it runs: counters only grow.
    std::uint64_t lastTokens = 0;
    for (int i = 0; i < 20; ++i) {
        const GraphSnapshot s = g.snapshot();
        const ChannelStats& in = channel(s, "src.out->slow.in");
        EXPECT_GE(in.tokens, lastTokens);
        EXPECT_LE(in.fill, in.capacity);
        lastTokens = in.tokens;
        std::this_thread::sleep_for(2ms);
    }
    ASSERT_TRUE(g.wait());

    const GraphSnapshot s = g.snapshot();
    const ChannelStats& in = channel(s, "src.out->slow.in");
    const ChannelStats& out = channel(s, "slow.out->sink.in");
    EXPECT_EQ(in.tokens, static_cast<std::uint64_t>(kTokens));
    EXPECT_EQ(in.written, static_cast<std::uint64_t>(kTokens));
    EXPECT_EQ(out.tokens, static_cast<std::uint64_t>(kTokens));
    EXPECT_EQ(in.fill, 0u);
    EXPECT_EQ(in.highWater, 4u);  // the source always runs ahead
    EXPECT_GE(out.highWater, 1u);
    EXPECT_LE(out.highWater, out.capacity);
    EXPECT_EQ(in.writerProcess, "src");
    EXPECT_EQ(in.readerProcess, "slow");
    EXPECT_TRUE(in.closed);

    // The run takes >= 60 * 3 ms; the source waits on full and the sink on
    // empty for most of it.
    EXPECT_GE(s.elapsedNs, 180'000'000u);
    EXPECT_GT(in.writerBlockedNs, s.elapsedNs / 2);
    EXPECT_GT(out.readerBlockedNs, s.elapsedNs / 2);
    EXPECT_LT(in.readerBlockedNs, s.elapsedNs / 4);
    const ProcessStats& slow = process(s, "slow");
    EXPECT_EQ(slow.state, ProcessState::Finished);
    EXPECT_EQ(slow.busyNs + slow.blockedNs, slow.elapsedNs);
    EXPECT_GT(slow.busyNs, slow.elapsedNs / 2);
    const ProcessStats& sink = process(s, "sink");
    EXPECT_GT(sink.blockedNs, sink.elapsedNs / 2);

    const Report r = makeReport(s);
    EXPECT_EQ(r.bottleneck, "slow");
    EXPECT_TRUE(r.fifoEvidence) << r.reason;
    EXPECT_GT(r.bottleneckBusyShare, 0.5);
    const std::string text = formatReport(r);
    EXPECT_NE(text.find("bottleneck: slow"), std::string::npos) << text;
    EXPECT_NE(text.find("src.out->slow.in"), std::string::npos) << text;

    const nlohmann::json j = r;
    EXPECT_EQ(j["bottleneck"], "slow");
    EXPECT_EQ(j["fifo_evidence"], true);
    EXPECT_EQ(j["snapshot"]["channels"][0]["tokens"], kTokens);
    EXPECT_EQ(j["snapshot"]["channels"][0]["high_water"], 4);
    EXPECT_EQ(j["snapshot"]["processes"][1]["name"], "slow");
}

TEST(Monitoring, ReplicatedGroupIsOneCandidate) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(60)));
    ASSERT_TRUE(g.addReplicated("slow", 2, [](int) { return std::make_unique<Slow>(); }));
    ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "slow.in", {.capacity = 4}));
    ASSERT_TRUE(g.connect("slow.out", "sink.in", {.capacity = 4}));
    ASSERT_TRUE(g.start());
    ASSERT_TRUE(g.wait());
    const Report r = makeReport(g.snapshot());
    EXPECT_EQ(r.bottleneck, "slow");
    EXPECT_TRUE(r.fifoEvidence) << r.reason;
    // Only the channels crossing the group boundary are evidence.
    EXPECT_NE(r.reason.find("writer of src.out->slow#split.in.in blocked on full"),
              std::string::npos)
        << r.reason;
    EXPECT_EQ(r.reason.find("slow#0.in"), std::string::npos) << r.reason;
    EXPECT_EQ(process(r.snapshot, "slow#1").group, "slow");
    EXPECT_TRUE(process(r.snapshot, "slow#merge.out").helper);
}

// Work that all lands on one replica (the others idle) makes the group the
// bottleneck at that replica's share, not at the mean.
TEST(Monitoring, UnbalancedGroupCountsByItsBusiestReplica) {
    GraphSnapshot s;
    s.elapsedNs = 1000;
    s.processes.push_back({"T", "", false, {}, ProcessState::Finished, 1000, 400, 600, {}, {}});
    for (const char* name : {"LM#0", "LM#1", "LM#2"})
        s.processes.push_back({name, "LM", false, {}, ProcessState::Finished, 1000,
                               std::string(name) == "LM#1" ? 300u : 950u, std::string(name) == "LM#1" ? 700u : 50u, {}, {}});
    const Report r = makeReport(s);
    EXPECT_EQ(r.bottleneck, "LM");
    EXPECT_EQ(r.bottleneckProcess, "LM#1");
    EXPECT_DOUBLE_EQ(r.bottleneckBusyShare, 0.7);
    EXPECT_NE(r.reason.find("70% on LM#1, its busiest replica; mean 27%"), std::string::npos) << r.reason;
}

TEST(Monitoring, ReportWithoutEvidence) {
    GraphSnapshot s;
    s.elapsedNs = 1000;
    s.processes.push_back({"a", "", false, {}, ProcessState::Finished, 1000, 900, 100, {}, {}});
    s.processes.push_back({"b", "", false, {}, ProcessState::Finished, 1000, 200, 800, {}, {}});
    ChannelStats c;
    c.name = "a.out->b.in";
    c.writerProcess = "a";
    c.readerProcess = "b";
    c.writerBlockedNs = 100;  // upstream hardly waits for b
    s.channels.push_back(c);
    const Report r = makeReport(s);
    EXPECT_EQ(r.bottleneck, "b");
    EXPECT_DOUBLE_EQ(r.bottleneckBusyShare, 0.8);
    EXPECT_EQ(r.bottleneckProcess, "b");
    EXPECT_FALSE(r.fifoEvidence);
    EXPECT_EQ(makeReport(GraphSnapshot{}).bottleneck, "");
}

}  // namespace
}  // namespace kpn
