// kpn-demo: builds a small pipeline with a replicated stage from a YAML
// topology, runs it, checks the output against a single-threaded
// recomputation, and prints the monitoring report.
//
//   kpn-demo [topology.yaml] [--json]
#include <cstdio>
#include <cstring>
#include <string>

#include "demo_processes.h"
#include "kpn/graph.h"
#include "kpn/process_registry.h"
#include "kpn/report.h"
#include "kpn/report_json.h"
#include "kpn/topology.h"

namespace {

// The reference must be recomputed with the file's parameters.
void demoParams(const kpn::Topology& t, std::int64_t* count, std::size_t* pixels, int* rounds) {
    for (const kpn::ProcessSpec& p : t.processes) {
        if (p.type == "frames") {
            if (auto n = p.intParam("count", 1000)) *count = *n;
            if (auto px = p.intParam("pixels", 4096)) *pixels = static_cast<std::size_t>(*px);
        }
        if (p.type == "checksum") {
            if (auto r = p.intParam("rounds", 4)) *rounds = static_cast<int>(*r);
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    std::string path = KPN_DEMO_DEFAULT_TOPOLOGY;
    bool json = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--json") == 0) {
            json = true;
        } else if (std::strcmp(argv[i], "--help") == 0) {
            std::printf("usage: kpn-demo [topology.yaml] [--json]\n");
            return 0;
        } else {
            path = argv[i];
        }
    }
    kpn::Result<kpn::Topology> topology = kpn::loadTopology(path);
    if (!topology) {
        std::fprintf(stderr, "kpn-demo: %s\n", topology.error().message.c_str());
        return 2;
    }
    std::int64_t count = 1000;
    std::size_t pixels = 4096;
    int rounds = 4;
    demoParams(*topology, &count, &pixels, &rounds);

    kpn::ProcessRegistry registry;
    if (kpn::Status s = kpn::demo::registerDemoTypes(registry); !s) {
        std::fprintf(stderr, "kpn-demo: %s\n", s.error().message.c_str());
        return 1;
    }
    kpn::Graph graph;
    if (kpn::Status s = kpn::buildGraph(*topology, registry, graph); !s) {
        std::fprintf(stderr, "kpn-demo: %s\n", s.error().message.c_str());
        return 2;
    }
    if (kpn::Status s = graph.start(topology->mapping(), topology->policy); !s) {
        std::fprintf(stderr, "kpn-demo: %s\n", s.error().message.c_str());
        return 1;
    }
    const kpn::Status result = graph.wait();
    const kpn::Report report = kpn::makeReport(graph.snapshot());
    if (json) {
        std::printf("%s\n", nlohmann::json(report).dump(2).c_str());
    } else {
        std::printf("topology %s (policy %s)\n%s", path.c_str(), kpn::toString(topology->policy),
                    kpn::formatReport(report).c_str());
    }
    if (!result) {
        std::fprintf(stderr, "kpn-demo: %s\n", result.error().message.c_str());
        return 1;
    }
    const std::vector<std::uint64_t> reference = kpn::demo::referenceRunning(count, pixels, rounds);
    for (const std::string& name : graph.processNames()) {
        auto* collect = dynamic_cast<kpn::demo::Collect*>(graph.find(name));
        if (!collect) continue;
        if (collect->running() != reference) {
            std::fprintf(stderr, "kpn-demo: %s: output differs from the single-process result\n",
                         name.c_str());
            return 1;
        }
        if (!json) {
            std::printf("%s: %zu frames, order and running checksums identical to one process\n",
                        name.c_str(), reference.size());
        }
    }
    return 0;
}
