#pragma once
// Maps process type names (as topology files write them) to factories, and
// builds a Graph from a Topology.
//
//   kpn::ProcessRegistry reg;
//   reg.add("tracking", [&](const kpn::ProcessSpec& spec, int replica)
//               -> kpn::Result<std::unique_ptr<kpn::Process>> {
//           return std::make_unique<Tracking>(...);
//       }, {.ringOut = "ring_out", .ringIn = "ring_in"});
//   kpn::Graph graph;
//   kpn::Status s = kpn::buildGraph(topology, reg, graph);
//   graph.start(topology.mapping(), topology.policy);
//
// Thread-compatible: fill it, then use it from any one thread at a time.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "kpn/graph.h"
#include "kpn/process.h"
#include "kpn/result.h"
#include "kpn/topology.h"

namespace kpn {

// A type whose processes pass sequential state around a replica ring names
// its ring ports here; topology files need not know them.
struct RingPorts {
    std::string ringOut{};
    std::string ringIn{};
    std::size_t capacity = 1;
};

class ProcessRegistry {
public:
    // A factory may fail (a bad param): return an Error, best one built by
    // spec.intParam() & co, which name the file and key.
    using Factory =
        std::function<Result<std::unique_ptr<Process>>(const ProcessSpec& spec, int replica)>;

    // Error if the type is already registered or the factory is empty.
    Status add(std::string type, Factory factory, RingPorts ring = {});

    struct Entry {
        Factory factory;
        RingPorts ring;
    };
    const Entry* find(const std::string& type) const;
    std::vector<std::string> types() const;  // sorted

private:
    std::map<std::string, Entry, std::less<>> entries_;
};

// Adds every process (replicated as the topology says) and channel of
// `topology` to `graph`. Errors name the file, the key and the line.
Status buildGraph(const Topology& topology, const ProcessRegistry& registry, Graph& graph);

}  // namespace kpn
