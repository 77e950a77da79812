// Topology files: schema, the mapping they describe, building a graph from a
// registry, and errors that name the file, the key and the line.
#include <gtest/gtest.h>
#include <sched.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "kpn/process_registry.h"
#include "kpn/topology.h"
#include "test_processes.h"

namespace kpn {
namespace {

using test::Map;
using test::Sink;
using test::Source;

const char* kPipeline = R"(policy: fold
defaults: {capacity: 3, wait: blocking}
processes:
  - {name: LI, type: source, cores: [4], params: {count: 50}}
  - {name: T, type: map, replicas: 3, cores: [[5], [0], [2]], fan: {capacity: 1, wait: spin},
     serial_on: faster}
  - {name: LM, type: map, replicas: 2, cores: [6, 7], serial_on: own}
  - {name: out, type: sink}
channels:
  - {from: LI.out, to: T.in, capacity: 8}
  - {from: T.out, to: LM.in, wait: spin}
  - {from: LM.out, to: out.in}
)";

ProcessRegistry testRegistry() {
    ProcessRegistry reg;
    EXPECT_TRUE(
        reg.add("source", [](const ProcessSpec& s, int) -> Result<std::unique_ptr<Process>> {
            Result<std::int64_t> n = s.intParam("count", 10);
            if (!n) return n.error();
            return std::unique_ptr<Process>(std::make_unique<Source>(*n));
        }));
    EXPECT_TRUE(reg.add("map", [](const ProcessSpec&, int) -> Result<std::unique_ptr<Process>> {
        return std::unique_ptr<Process>(
            std::make_unique<Map>([](std::int64_t x) { return x * 3; }));
    }));
    EXPECT_TRUE(reg.add("sink", [](const ProcessSpec&, int) -> Result<std::unique_ptr<Process>> {
        return std::unique_ptr<Process>(std::make_unique<Sink>());
    }));
    return reg;
}

TEST(Topology, ParsesSchema) {
    Result<Topology> t = parseTopology(kPipeline, "pipe.yaml");
    ASSERT_TRUE(t) << t.error().message;
    EXPECT_EQ(t->policy, CorePolicy::Fold);
    ASSERT_EQ(t->processes.size(), 4u);
    EXPECT_EQ(t->processes[1].replicas, 3);
    EXPECT_EQ(t->processes[1].fan.capacity, 1u);
    EXPECT_EQ(t->processes[1].fan.strategy, WaitStrategy::SpinYield);
    ASSERT_EQ(t->channels.size(), 3u);
    EXPECT_EQ(t->channels[0].options.capacity, 8u);
    EXPECT_EQ(t->channels[1].options.capacity, 3u);  // from defaults
    EXPECT_EQ(t->channels[1].options.strategy, WaitStrategy::SpinYield);
    EXPECT_EQ(t->channels[2].mark.line, 12);
    EXPECT_EQ(t->processes[1].serialOn, SerialPlacement::Faster);
    EXPECT_EQ(t->processes[2].serialOn, SerialPlacement::Own);
    EXPECT_EQ(t->processes[0].serialOn, SerialPlacement::Own);  // the default
    const Mapping expected{{"LI", {4}}, {"T#0", {5}}, {"T#1", {0}}, {"T#2", {2}}, {"LM", {6, 7}}};
    EXPECT_EQ(t->mapping(), expected);
}

TEST(Topology, BuildsAndRunsAGraph) {
    Result<Topology> t = parseTopology(kPipeline, "pipe.yaml");
    ASSERT_TRUE(t);
    ProcessRegistry reg = testRegistry();
    Graph g;
    Status built = buildGraph(*t, reg, g);
    ASSERT_TRUE(built) << built.error().message;
    EXPECT_NE(g.find("T#2"), nullptr);
    EXPECT_NE(g.find("LM#merge.out"), nullptr);
    // The file's cores are XU4 cores; fold runs them on this machine.
    ASSERT_TRUE(g.start(t->mapping(), t->policy));
    ASSERT_TRUE(g.wait());
    auto* sink = dynamic_cast<Sink*>(g.find("out"));
    ASSERT_NE(sink, nullptr);
    ASSERT_EQ(sink->got.size(), 50u);
    for (std::int64_t k = 0; k < 50; ++k) EXPECT_EQ(sink->got[static_cast<std::size_t>(k)], 9 * k);
}

// Records, per token, the cores it ran on inside a SerialScope.
class SerialCores : public Process {
public:
    InPort<std::int64_t> in{*this, "in"};
    std::vector<std::vector<int>> seen;
    void run() override {
        while (in.read()) {
            SerialScope serial(*this);
            seen.push_back(cores());
        }
    }
    static std::vector<int> cores() {
        cpu_set_t set;
        CPU_ZERO(&set);
        sched_getaffinity(0, sizeof(set), &set);
        std::vector<int> out;
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &set)) out.push_back(c);
        return out;
    }
};

TEST(Topology, SerialOnFirstReachesTheGraph) {
    const std::vector<int> allowed = SerialCores::cores();
    if (allowed.size() < 2)
        GTEST_SKIP() << "needs 2 allowed CPUs for two replicas on different cores";
    ProcessRegistry reg = testRegistry();
    ASSERT_TRUE(reg.add("probe", [](const ProcessSpec&, int) -> Result<std::unique_ptr<Process>> {
        return std::unique_ptr<Process>(std::make_unique<SerialCores>());
    }));
    const std::string yaml =
        "processes:\n  - {name: S, type: source, params: {count: 4}}\n"
        "  - {name: P, type: probe, replicas: 2, cores: [[" +
        std::to_string(allowed.front()) + "], [" + std::to_string(allowed.back()) +
        "]], serial_on: first}\nchannels:\n  - {from: S.out, to: P.in}\n";
    Result<Topology> t = parseTopology(yaml, "serial.yaml");
    ASSERT_TRUE(t) << t.error().message;
    Graph g;
    ASSERT_TRUE(buildGraph(*t, reg, g));
    ASSERT_TRUE(g.start(t->mapping(), t->policy));
    ASSERT_TRUE(g.wait());
    auto* second = dynamic_cast<SerialCores*>(g.find("P#1"));
    ASSERT_NE(second, nullptr);
    ASSERT_EQ(second->seen.size(), 2u);
    for (const auto& cores : second->seen) EXPECT_EQ(cores, std::vector<int>{allowed.front()});
}

TEST(Topology, LoadsExampleFiles) {
    for (const char* name : {"demo_pipeline.yaml", "demo_pipeline_xu4.yaml"}) {
        const std::string path = std::string(KPNSLAM_SOURCE_DIR) + "/kpn/examples/" + name;
        Result<Topology> t = loadTopology(path);
        EXPECT_TRUE(t) << t.error().message;
    }
}

std::string errorOf(const std::string& yaml) {
    Result<Topology> t = parseTopology(yaml, "bad.yaml");
    return t ? std::string("<no error>") : t.error().message;
}

TEST(TopologyErrors, NameFileKeyAndLine) {
    EXPECT_EQ(
        errorOf("processes:\n  - {name: A, type: source, replica: 2}\n"),
        "bad.yaml:2:29: processes[0].replica: unknown key (expected one of: cores, fan, name, "
        "params, replicas, serial_on, type)");
    EXPECT_EQ(errorOf("processes:\n  - {name: A, type: source, replicas: 0}\n"),
              "bad.yaml:2:39: processes[0].replicas: expected an integer >= 1");
    EXPECT_EQ(
        errorOf("processes:\n  - {name: A, type: source, replicas: 2, cores: [[1], [2], [3]]}\n"),
        "bad.yaml:2:49: processes[0].cores: expected one core list per replica (2), got 3");
    EXPECT_EQ(errorOf("processes:\n  - {name: A, type: source, cores: [x]}\n"),
              "bad.yaml:2:37: processes[0].cores[0]: expected an integer >= 0");
    EXPECT_EQ(errorOf("processes:\n  - {name: A}\n"),
              "bad.yaml:2:5: processes[0]: missing key 'type'");
    EXPECT_EQ(
        errorOf("processes:\n  - {name: A.b, type: t}\n"),
        "bad.yaml:2:12: processes[0].name: expected a non-empty process name without '.' or '#'");
    EXPECT_EQ(errorOf("processes:\n  - {name: A, type: t}\n  - {name: A, type: t}\n"),
              "bad.yaml:3:12: processes[1].name: process name 'A' is used twice");
    EXPECT_EQ(errorOf("processes:\n  - {name: A, type: t}\nchannels:\n  - {from: A.out, to: B, "
                      "capacity: 2}\n"),
              "bad.yaml:4:23: channels[0].to: expected <process>.<port>, got 'B'");
    EXPECT_EQ(errorOf("processes:\n  - {name: A, type: t}\nchannels:\n  - {from: A.o, to: B.i, "
                      "capacity: -1}\n"),
              "bad.yaml:4:36: channels[0].capacity: expected an integer >= 1");
    EXPECT_EQ(errorOf("processes:\n  - {name: A, type: t}\nchannels:\n  - {from: A.o, to: B.i, "
                      "wait: fast}\n"),
              "bad.yaml:4:32: channels[0].wait: expected 'blocking' or 'spin', got 'fast'");
    EXPECT_EQ(
        errorOf("processes:\n  - {name: A, type: t, replicas: 2, serial_on: last}\n"),
        "bad.yaml:2:48: processes[0].serial_on: expected 'own', 'first' or 'faster', got 'last'");
    EXPECT_EQ(errorOf("policy: loose\nprocesses:\n  - {name: A, type: t}\n"),
              "bad.yaml:1:9: policy: expected 'strict' or 'fold', got 'loose'");
    EXPECT_EQ(errorOf("procs: []\n"),
              "bad.yaml:1:1: procs: unknown key (expected one of: channels, defaults, policy, "
              "processes)");
    EXPECT_EQ(errorOf("channels: []\n"),
              "bad.yaml:1:1: processes: expected a non-empty list of processes");
    EXPECT_NE(errorOf("processes: [\n").find("bad.yaml:2:1: invalid YAML"), std::string::npos)
        << errorOf("processes: [\n");
}

TEST(TopologyErrors, MissingFile) {
    Result<Topology> t = loadTopology("/nonexistent/map9.yaml");
    ASSERT_FALSE(t);
    EXPECT_EQ(t.error().message, "/nonexistent/map9.yaml: cannot open topology file");
}

std::string buildErrorOf(const std::string& yaml) {
    Result<Topology> t = parseTopology(yaml, "net.yaml");
    if (!t) return "parse: " + t.error().message;
    ProcessRegistry reg = testRegistry();
    Graph g;
    Status s = buildGraph(*t, reg, g);
    return s ? std::string("<no error>") : s.error().message;
}

TEST(TopologyErrors, BuildErrorsNameFileAndKey) {
    EXPECT_EQ(
        buildErrorOf("processes:\n  - {name: A, type: tracker}\n"),
        "net.yaml:2:5: processes[0].type: unknown process type 'tracker' (registered: map, sink, "
        "source)");
    EXPECT_EQ(buildErrorOf("processes:\n  - {name: A, type: source, params: {count: many}}\n"),
              "net.yaml:2:45: processes[0].params.count: expected an integer, got 'many'");
    EXPECT_EQ(buildErrorOf("processes:\n  - {name: A, type: source}\n  - {name: B, type: sink}\n"
                           "channels:\n  - {from: A.out, to: B.input}\n"),
              "net.yaml:5:5: channels[0]: 'B.input': process 'B' has no such input port");
    EXPECT_EQ(buildErrorOf(
                  "processes:\n  - {name: A, type: source}\n  - {name: B, type: map, replicas: 2}\n"
                  "channels:\n  - {from: A.out, to: B.inn}\n"),
              "net.yaml:5:5: channels[0]: 'B.inn': replicated process 'B' has no such input port");
}

}  // namespace
}  // namespace kpn
