// Mapping: core checks (strict), the fold policy, pinning of real threads,
// re-pinning a running graph, and serial work on the first replica's cores.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "kpn/graph.h"
#include "temp_dir.h"
#include "test_processes.h"

namespace kpn {
namespace {

using namespace std::chrono_literals;
using test::Sink;
using test::Source;

std::vector<int> threadCores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    sched_getaffinity(0, sizeof(set), &set);
    std::vector<int> out;
    for (int c = 0; c < CPU_SETSIZE; ++c) {
        if (CPU_ISSET(c, &set)) out.push_back(c);
    }
    return out;
}

TEST(MappingErrors, StrictRejectsMissingAndDisallowedCores) {
    const CpuInfo xu4Subset{.configured = 8, .allowed = {0, 1, 4, 5}};
    Result<std::vector<int>> missing = resolveCores("T#1", {9}, xu4Subset, CorePolicy::Strict);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().message,
              "process 'T#1': core 9 does not exist (this machine has cores 0-7); the fold "
              "policy maps it onto the allowed cores");
    Result<std::vector<int>> disallowed = resolveCores("LI", {2}, xu4Subset, CorePolicy::Strict);
    ASSERT_FALSE(disallowed);
    EXPECT_EQ(disallowed.error().message,
              "process 'LI': core 2 is not in this process's allowed CPU set {0-1,4-5} "
              "(sched_getaffinity)");
    EXPECT_FALSE(resolveCores("LI", {-1}, xu4Subset, CorePolicy::Fold));
    EXPECT_FALSE(resolveCores("LI", {}, xu4Subset, CorePolicy::Strict));
    EXPECT_EQ(*resolveCores("LI", {5, 4, 5}, xu4Subset, CorePolicy::Strict),
              (std::vector<int>{4, 5}));
}

TEST(MappingFold, CoreModAllowedCount) {
    const CpuInfo twoCores{.configured = 2, .allowed = {0, 1}};
    EXPECT_EQ(*resolveCores("T#0", {5}, twoCores, CorePolicy::Fold), std::vector<int>{1});
    EXPECT_EQ(*resolveCores("T#1", {0}, twoCores, CorePolicy::Fold), std::vector<int>{0});
    EXPECT_EQ(*resolveCores("T#2", {2}, twoCores, CorePolicy::Fold), std::vector<int>{0});
    EXPECT_EQ(*resolveCores("LM", {4, 5, 6, 7}, twoCores, CorePolicy::Fold),
              (std::vector<int>{0, 1}));
    const CpuInfo sparse{.configured = 16, .allowed = {3, 9, 12}};
    EXPECT_EQ(*resolveCores("x", {4}, sparse, CorePolicy::Fold), std::vector<int>{9});
}

// Records the CPU set its thread runs with, on every token.
class AffinityProbe : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    void run() override {
        record();
        while (in.read()) record();
    }
    std::vector<int> first() const {
        std::lock_guard lock(mutex_);
        return seen_.front();
    }
    std::vector<int> last() const {
        std::lock_guard lock(mutex_);
        return seen_.back();
    }

private:
    void record() {
        std::lock_guard lock(mutex_);
        seen_.push_back(threadCores());
    }
    mutable std::mutex mutex_;
    std::vector<std::vector<int>> seen_;
};

// Writes a token every millisecond until told to stop.
class Ticker : public Process {
public:
    OutPort<std::int64_t> out{*this, "out"};
    std::atomic<bool> stop{false};
    void run() override {
        for (std::int64_t i = 0; !stop.load(); ++i) {
            if (!out.write(i)) return;
            std::this_thread::sleep_for(1ms);
        }
    }
};

TEST(MappingErrors, GraphStartNamesProcessAndCore) {
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(1)));
    ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
    ASSERT_TRUE(g.connect("src.out", "sink.in"));
    Status s = g.start({{"sink", {CPU_SETSIZE + 5}}});
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("process 'sink': core " + std::to_string(CPU_SETSIZE + 5) +
                                     " does not exist"),
              std::string::npos)
        << s.error().message;
    Status unknown = g.start({{"nobody", {0}}});
    ASSERT_FALSE(unknown);
    EXPECT_EQ(unknown.error().message,
              "mapping names 'nobody', which is not a process of this graph");
    // Nothing ran: the graph can still start with a valid mapping.
    ASSERT_TRUE(g.start({{"sink", {threadCores().front()}}}));
    EXPECT_TRUE(g.wait());
}

TEST(MappingErrors, DisallowedCoreOfThisProcess) {
    const std::vector<int> allowed = threadCores();
    if (allowed.size() < 2) GTEST_SKIP() << "needs 2 allowed CPUs to restrict one away";
    // Start the graph from a thread restricted to the first allowed core:
    // the second is then outside the starting thread's sched_getaffinity set.
    Status s;
    std::thread starter([&] {
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(allowed[0], &one);
        ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(1)));
        ASSERT_TRUE(g.add("sink", std::make_unique<Sink>()));
        ASSERT_TRUE(g.connect("src.out", "sink.in"));
        s = g.start({{"sink", {allowed[1]}}});
        if (!s) {
            // Fold is the explicit way to run such a mapping anyway.
            ASSERT_TRUE(g.start({{"sink", {allowed[1]}}}, CorePolicy::Fold));
            EXPECT_TRUE(g.wait());
        }
    });
    starter.join();
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().message, "process 'sink': core " + std::to_string(allowed[1]) +
                                     " is not in this process's allowed CPU set {" +
                                     std::to_string(allowed[0]) + "} (sched_getaffinity)");
}

TEST(Mapping, ThreadsArePinnedAndRepinnedLive) {
    const std::vector<int> allowed = threadCores();
    Graph g;
    Ticker* ticker = g.add("ticker", std::make_unique<Ticker>()).value();
    AffinityProbe* probe = g.add("probe", std::make_unique<AffinityProbe>()).value();
    ASSERT_TRUE(g.connect("ticker.out", "probe.in"));
    ASSERT_TRUE(g.start({{"probe", {allowed.front()}}}));
    std::this_thread::sleep_for(20ms);
    EXPECT_EQ(probe->first(), std::vector<int>{allowed.front()});
    EXPECT_EQ(g.snapshot().processes[1].cores, std::vector<int>{allowed.front()});
    // The snapshot reads the affinity back from the kernel: pinned, and the
    // unpinned ticker on every allowed core.
    EXPECT_EQ(g.snapshot().processes[1].affinity, std::vector<int>{allowed.front()});
    EXPECT_TRUE(g.snapshot().processes[0].cores.empty());
    EXPECT_EQ(g.snapshot().processes[0].affinity, allowed);
    // Re-pin the running probe (a power profile switch).
    ASSERT_TRUE(g.setMapping({{"probe", {allowed.back()}}, {"ticker", {allowed.back()}}}));
    for (int i = 0; i < 200 && probe->last() != std::vector<int>{allowed.back()}; ++i) {
        std::this_thread::sleep_for(2ms);
    }
    EXPECT_EQ(probe->last(), std::vector<int>{allowed.back()});
    EXPECT_EQ(g.snapshot().processes[1].affinity, std::vector<int>{allowed.back()});
    Status bad = g.setMapping({{"probe", {CPU_SETSIZE}}});
    EXPECT_FALSE(bad);
    ticker->stop.store(true);
    EXPECT_TRUE(g.wait());
    EXPECT_TRUE(g.snapshot().processes[1].affinity.empty());  // no thread any more
}

TEST(Mapping, GroupNameMapsEveryThreadOfTheGroup) {
    const std::vector<int> allowed = threadCores();
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(10)));
    ASSERT_TRUE(g.addReplicated("sink", 2, [](int) { return std::make_unique<AffinityProbe>(); }));
    ASSERT_TRUE(g.connect("src.out", "sink.in"));
    ASSERT_TRUE(g.start({{"sink", {allowed.back()}}, {"sink#0", {allowed.front()}}}));
    ASSERT_TRUE(g.wait());
    for (const ProcessStats& p : g.snapshot().processes) {
        if (p.name == "src") {
            EXPECT_TRUE(p.cores.empty());
        } else if (p.name == "sink#0") {
            EXPECT_EQ(p.cores, std::vector<int>{allowed.front()});
        } else {
            EXPECT_EQ(p.cores, std::vector<int>{allowed.back()}) << p.name;
        }
    }
}

TEST(Mapping, ReplicaEntriesAndHelperUnion) {
    const std::vector<int> allowed = threadCores();
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(10)));
    ASSERT_TRUE(g.addReplicated("sink", 2, [](int) { return std::make_unique<AffinityProbe>(); }));
    ASSERT_TRUE(g.connect("src.out", "sink.in"));
    // Replica entries win over the group entry; the helpers nobody placed
    // run on the union of the replicas' cores.
    ASSERT_TRUE(g.start({{"sink#1", {allowed.back()}}, {"sink#0", {allowed.front()}}}));
    ASSERT_TRUE(g.wait());
    auto* r0 = dynamic_cast<AffinityProbe*>(g.find("sink#0"));
    auto* r1 = dynamic_cast<AffinityProbe*>(g.find("sink#1"));
    ASSERT_TRUE(r0 && r1);
    EXPECT_EQ(r0->first(), std::vector<int>{allowed.front()});
    EXPECT_EQ(r1->first(), std::vector<int>{allowed.back()});
    for (const ProcessStats& p : g.snapshot().processes) {
        if (p.name == "sink#split.in") {
            std::vector<int> both{allowed.front(), allowed.back()};
            both.erase(std::unique(both.begin(), both.end()), both.end());
            EXPECT_EQ(p.cores, both);
        }
    }
}

// Records its affinity outside and inside a SerialScope for every token;
// with `gate`, waits inside the scope of its first token until released.
class SerialProbe : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    std::atomic<bool>* gate = nullptr;
    std::atomic<bool> insideFirst{false};
    void run() override {
        while (in.read()) {
            std::vector<int> outside = threadCores(), inside;
            {
                SerialScope serial(*this);
                inside = threadCores();
                insideFirst.store(true);
                while (gate && !gate->load()) std::this_thread::sleep_for(1ms);
                gate = nullptr;
            }
            std::lock_guard lock(mutex_);
            outside_.push_back(std::move(outside));
            inside_.push_back(std::move(inside));
            after_ = threadCores();
        }
    }
    std::vector<std::vector<int>> outside() const {
        std::lock_guard lock(mutex_);
        return outside_;
    }
    std::vector<std::vector<int>> inside() const {
        std::lock_guard lock(mutex_);
        return inside_;
    }
    std::vector<int> after() const {
        std::lock_guard lock(mutex_);
        return after_;
    }

private:
    mutable std::mutex mutex_;
    std::vector<std::vector<int>> outside_, inside_;
    std::vector<int> after_;
};

TEST(Mapping, SerialScopeRunsOnTheFirstReplicasCores) {
    const std::vector<int> allowed = threadCores();
    if (allowed.size() < 2)
        GTEST_SKIP() << "needs 2 allowed CPUs for two replicas on different cores";
    const std::vector<int> a{allowed.front()}, b{allowed.back()};
    for (SerialPlacement placement : {SerialPlacement::First, SerialPlacement::Own}) {
        SCOPED_TRACE(toString(placement));
        const bool moves = placement == SerialPlacement::First;
        Graph g;
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(6)));
        ASSERT_TRUE(g.addReplicated("w", 2, [](int) { return std::make_unique<SerialProbe>(); },
                                    {.serialOn = placement}));
        ASSERT_TRUE(g.connect("src.out", "w.in"));
        ASSERT_TRUE(g.start({{"w#0", a}, {"w#1", b}}));
        ASSERT_TRUE(g.wait());
        auto* r0 = dynamic_cast<SerialProbe*>(g.find("w#0"));
        auto* r1 = dynamic_cast<SerialProbe*>(g.find("w#1"));
        ASSERT_TRUE(r0 && r1);
        ASSERT_EQ(r1->inside().size(), 3u);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_EQ(r0->outside()[i], a);
            EXPECT_EQ(r0->inside()[i], a);
            // The second replica moves for the scope and comes back after it.
            EXPECT_EQ(r1->outside()[i], b);
            EXPECT_EQ(r1->inside()[i], moves ? a : b);
        }
        EXPECT_EQ(r1->after(), b);
        // The snapshot counts the scopes of a replica whose work may move.
        const GraphSnapshot snap = g.snapshot();
        auto w1 = std::find_if(snap.processes.begin(), snap.processes.end(),
                               [](const ProcessStats& p) { return p.name == "w#1"; });
        ASSERT_NE(w1, snap.processes.end());
        EXPECT_EQ(w1->serialScopes, moves ? 3u : 0u);
        EXPECT_EQ(w1->serialMoved, moves ? 3u : 0u);
        EXPECT_EQ(snapshotDifference(snap, snap).processes[2].serialMoved, 0u);
    }
}

TEST(Mapping, SerialScopeReturnsToCoresSetWhileInside) {
    const std::vector<int> allowed = threadCores();
    if (allowed.size() < 2)
        GTEST_SKIP() << "needs 2 allowed CPUs for two replicas on different cores";
    const std::vector<int> a{allowed.front()}, b{allowed.back()};
    std::vector<int> both{allowed.front(), allowed.back()};
    std::atomic<bool> gate{false};
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(2)));
    ASSERT_TRUE(g.addReplicated("w", 2,
                                [&](int i) {
                                    auto p = std::make_unique<SerialProbe>();
                                    if (i == 1) p->gate = &gate;
                                    return p;
                                },
                                {.serialOn = SerialPlacement::First}));
    ASSERT_TRUE(g.connect("src.out", "w.in"));
    ASSERT_TRUE(g.start({{"w#0", a}, {"w#1", b}}));
    auto* r1 = dynamic_cast<SerialProbe*>(g.find("w#1"));
    ASSERT_TRUE(r1);
    for (int i = 0; i < 2000 && !r1->insideFirst.load(); ++i) std::this_thread::sleep_for(1ms);
    ASSERT_TRUE(r1->insideFirst.load());
    // A profile switch while the replica works on the first one's cores:
    // recorded, the thread stays there until the scope ends.
    ASSERT_TRUE(g.setMapping({{"w#0", a}, {"w#1", both}}));
    const GraphSnapshot snap = g.snapshot();
    auto w1 = std::find_if(snap.processes.begin(), snap.processes.end(),
                           [](const ProcessStats& p) { return p.name == "w#1"; });
    ASSERT_NE(w1, snap.processes.end());
    EXPECT_EQ(w1->affinity, a);
    EXPECT_EQ(w1->cores, both);
    gate.store(true);
    ASSERT_TRUE(g.wait());
    EXPECT_EQ(r1->inside().front(), a);
    EXPECT_EQ(r1->after(), both);
}

// Starts one Process::Worker per token (inside a SerialScope when asked)
// and records the worker's cores at its start and after `release`.
class WorkerProbe : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    bool inScope = false;
    std::atomic<bool> release{false};
    std::atomic<bool> started{false};
    std::vector<int> atStart, atEnd;
    void run() override {
        while (in.read()) {
            std::optional<SerialScope> serial;
            if (inScope) serial.emplace(*this);
            Worker w(*this, [this] {
                atStart = threadCores();
                started.store(true);
                while (!release.load()) std::this_thread::sleep_for(1ms);
                atEnd = threadCores();
            });
            serial.reset();
            w.join();
        }
    }
};

const ProcessStats& statsOf(const GraphSnapshot& s, const std::string& name) {
    auto it = std::find_if(s.processes.begin(), s.processes.end(),
                           [&](const ProcessStats& p) { return p.name == name; });
    if (it == s.processes.end()) throw std::runtime_error("no process " + name);
    return *it;
}

// A worker starts on its process's cores, follows a profile switch and is
// counted in the snapshot while it runs and after.
TEST(Mapping, WorkerRunsOnItsProcessesCoresAndFollowsASwitch) {
    const std::vector<int> allowed = threadCores();
    if (allowed.size() < 2) GTEST_SKIP() << "needs 2 allowed CPUs to see a worker move";
    const std::vector<int> a{allowed.front()}, b{allowed.back()};
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(1)));
    ASSERT_TRUE(g.add("lc", std::make_unique<WorkerProbe>()));
    ASSERT_TRUE(g.connect("src.out", "lc.in"));
    ASSERT_TRUE(g.start({{"lc", a}}));
    auto* probe = dynamic_cast<WorkerProbe*>(g.find("lc"));
    ASSERT_TRUE(probe);
    for (int i = 0; i < 2000 && !probe->started.load(); ++i) std::this_thread::sleep_for(1ms);
    ASSERT_TRUE(probe->started.load());
    std::this_thread::sleep_for(20ms);
    GraphSnapshot running = g.snapshot();
    EXPECT_EQ(statsOf(running, "lc").workers, 1);
    EXPECT_GE(statsOf(running, "lc").workerNs, 20'000'000u);
    EXPECT_EQ(statsOf(running, "src").workers, 0);
    ASSERT_TRUE(g.setMapping({{"lc", b}}));
    probe->release.store(true);
    ASSERT_TRUE(g.wait());
    EXPECT_EQ(probe->atStart, a);
    EXPECT_EQ(probe->atEnd, b);
    const GraphSnapshot done = g.snapshot();
    EXPECT_EQ(statsOf(done, "lc").workers, 0);
    EXPECT_GE(statsOf(done, "lc").workerNs, statsOf(running, "lc").workerNs);
    EXPECT_EQ(snapshotDifference(done, done).processes[1].workerNs, 0u);
}

// Started inside a SerialScope on the first replica's cores, a worker still
// runs on its own process's cores: the scope moves only the serial part.
TEST(Mapping, WorkerStartedInsideASerialScopeRunsOnItsOwnCores) {
    const std::vector<int> allowed = threadCores();
    if (allowed.size() < 2)
        GTEST_SKIP() << "needs 2 allowed CPUs for two replicas on different cores";
    const std::vector<int> a{allowed.front()}, b{allowed.back()};
    Graph g;
    ASSERT_TRUE(g.add("src", std::make_unique<Source>(2)));
    ASSERT_TRUE(g.addReplicated("w", 2,
                                [](int) {
                                    auto p = std::make_unique<WorkerProbe>();
                                    p->inScope = true;
                                    p->release.store(true);
                                    return p;
                                },
                                {.serialOn = SerialPlacement::First}));
    ASSERT_TRUE(g.connect("src.out", "w.in"));
    ASSERT_TRUE(g.start({{"w#0", a}, {"w#1", b}}));
    ASSERT_TRUE(g.wait());
    auto* r1 = dynamic_cast<WorkerProbe*>(g.find("w#1"));
    ASSERT_TRUE(r1);
    EXPECT_EQ(r1->atStart, b);
    EXPECT_EQ(statsOf(g.snapshot(), "w#1").serialMoved, 1u);
}

// Outside a graph a worker is a plain thread; what its work throws reaches
// join().
TEST(ProcessWorker, OutsideAGraphRunsAndRethrowsFromJoin) {
    test::Sink unattached;
    bool ran = false;
    Process::Worker ok(unattached, [&] { ran = true; });
    ok.join();
    EXPECT_TRUE(ran);
    Process::Worker bad(unattached, [] { throw std::runtime_error("solver failed"); });
    try {
        bad.join();
        ADD_FAILURE() << "join() did not rethrow";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "solver failed");
    }
    bad.join();  // the exception is handed over once
}

// Faster moves only onto cores known to be faster than the replica's own:
// the first replica on a big core, the second on a LITTLE one moves; equal,
// slower or unknown speeds stay. With this machine's own speeds (sysfs; an
// x86 host reports cpu_capacity 1024 for every core) as well.
TEST(Mapping, SerialScopeFasterMovesOnlyOntoFasterCores) {
    const std::vector<int> allowed = threadCores();
    if (allowed.size() < 2)
        GTEST_SKIP() << "needs 2 allowed CPUs for two replicas on different cores";
    const std::size_t ia = static_cast<std::size_t>(allowed.front()),
                      ib = static_cast<std::size_t>(allowed.back());
    const std::vector<int> a{allowed.front()}, b{allowed.back()};
    auto speeds = [&](long sa, long sb) {
        std::vector<long> s(ib + 1, 0);
        s[ia] = sa;
        s[ib] = sb;
        return s;
    };
    const std::vector<long> host = coreSpeeds(allowed.back() + 1);
    const bool hostFaster = host[ia] > 0 && host[ib] > 0 && host[ia] > host[ib];
    struct Case {
        const char* what;
        std::vector<long> speeds;  // empty: this machine's
        bool moves;
    };
    for (const Case& c : {Case{"first on a big core", speeds(1024, 539), true},
                          Case{"first on a LITTLE core", speeds(539, 1024), false},
                          Case{"equal", speeds(1024, 1024), false},
                          Case{"own speed unknown", speeds(1024, 0), false},
                          Case{"this machine", {}, hostFaster}}) {
        SCOPED_TRACE(c.what);
        Graph g;
        if (!c.speeds.empty()) g.setCoreSpeeds(c.speeds);
        ASSERT_TRUE(g.add("src", std::make_unique<Source>(4)));
        ASSERT_TRUE(g.addReplicated("w", 2, [](int) { return std::make_unique<SerialProbe>(); },
                                    {.serialOn = SerialPlacement::Faster}));
        ASSERT_TRUE(g.connect("src.out", "w.in"));
        ASSERT_TRUE(g.start({{"w#0", a}, {"w#1", b}}));
        ASSERT_TRUE(g.wait());
        auto* r1 = dynamic_cast<SerialProbe*>(g.find("w#1"));
        ASSERT_TRUE(r1);
        ASSERT_EQ(r1->inside().size(), 2u);
        for (const auto& inside : r1->inside()) EXPECT_EQ(inside, c.moves ? a : b);
        EXPECT_EQ(r1->after(), b);
        const GraphSnapshot snap = g.snapshot();
        auto w1 = std::find_if(snap.processes.begin(), snap.processes.end(),
                               [](const ProcessStats& p) { return p.name == "w#1"; });
        ASSERT_NE(w1, snap.processes.end());
        EXPECT_EQ(w1->serialScopes, 2u);
        EXPECT_EQ(w1->serialMoved, c.moves ? 2u : 0u);
    }
}

// A fake /sys/devices/system/cpu: cpu<N>/cpu_capacity and
// cpu<N>/cpufreq/cpuinfo_max_freq as given ("" = no file).
class FakeCpuSysfs {
public:
    void core(int n, const std::string& capacity, const std::string& maxFreq) const {
        const std::string d = "cpu" + std::to_string(n);
        dir_.write(d + "/uevent", "");
        if (!capacity.empty()) dir_.write(d + "/cpu_capacity", capacity + "\n");
        if (!maxFreq.empty()) dir_.write(d + "/cpufreq/cpuinfo_max_freq", maxFreq + "\n");
    }
    const std::string& root() const { return dir_.path(); }

private:
    kpnslam::test::TempDir dir_;
};

TEST(CoreSpeeds, CapacityThenMaximumFrequencyThenUnknown) {
    {
        FakeCpuSysfs fs;  // the XU4: A7 cpu0-1, A15 cpu2-3 here
        fs.core(0, "539", "1400000");
        fs.core(1, "539", "1400000");
        fs.core(2, "1024", "2000000");
        fs.core(3, "1024", "2000000");
        EXPECT_EQ(coreSpeeds(4, fs.root()), (std::vector<long>{539, 539, 1024, 1024}));
    }
    {
        FakeCpuSysfs fs;  // a kernel without capacities: cpufreq's maxima, for every core
        fs.core(0, "", "1400000");
        fs.core(1, "1024", "2000000");
        EXPECT_EQ(coreSpeeds(2, fs.root()), (std::vector<long>{1400000, 2000000}));
    }
    {
        FakeCpuSysfs fs;  // equal capacities (no device tree values): the maxima tell
        fs.core(0, "1024", "1400000");
        fs.core(1, "1024", "2000000");
        EXPECT_EQ(coreSpeeds(2, fs.root()), (std::vector<long>{1400000, 2000000}));
    }
    {
        FakeCpuSysfs fs;  // equal capacities and no cpufreq (this x86 host): equal
        fs.core(0, "1024", "");
        fs.core(1, "1024", "");
        EXPECT_EQ(coreSpeeds(2, fs.root()), (std::vector<long>{1024, 1024}));
    }
    {
        FakeCpuSysfs fs;  // neither for every core, or nonsense: unknown
        fs.core(0, "1024", "");
        fs.core(1, "", "0");
        EXPECT_EQ(coreSpeeds(2, fs.root()), (std::vector<long>{0, 0}));
        EXPECT_EQ(coreSpeeds(3, fs.root()), (std::vector<long>{0, 0, 0}));  // cpu2 has no directory
    }
    EXPECT_EQ(coreSpeeds(2, "/nonexistent"), (std::vector<long>{0, 0}));
}

}  // namespace
}  // namespace kpn
