#include "kpn/process_registry.h"

#include <exception>

namespace kpn {

Status ProcessRegistry::add(std::string type, Factory factory, RingPorts ring) {
    if (!factory) return Error("process type '" + type + "': empty factory");
    if (ring.ringIn.empty() != ring.ringOut.empty()) {
        return Error("process type '" + type + "': give both ring ports or neither");
    }
    if (!entries_.emplace(type, Entry{std::move(factory), std::move(ring)}).second) {
        return Error("process type '" + type + "' is already registered");
    }
    return Status::success();
}

const ProcessRegistry::Entry* ProcessRegistry::find(const std::string& type) const {
    auto it = entries_.find(type);
    return it == entries_.end() ? nullptr : &it->second;
}

std::vector<std::string> ProcessRegistry::types() const {
    std::vector<std::string> out;
    for (const auto& [type, entry] : entries_) out.push_back(type);
    return out;
}

Status buildGraph(const Topology& topology, const ProcessRegistry& registry, Graph& graph) {
    for (const ProcessSpec& spec : topology.processes) {
        const ProcessRegistry::Entry* entry = registry.find(spec.type);
        if (!entry) {
            std::string known;
            for (const std::string& t : registry.types()) known += (known.empty() ? "" : ", ") + t;
            SourceMark m = spec.mark;
            m.key += ".type";
            return m.error("unknown process type '" + spec.type +
                           "' (registered: " + (known.empty() ? std::string("none") : known) + ")");
        }
        std::optional<Error> factoryError;
        Graph::Factory make = [&](int replica) -> std::unique_ptr<Process> {
            try {
                Result<std::unique_ptr<Process>> p = entry->factory(spec, replica);
                if (p) return std::move(*p);
                factoryError = p.error();
            } catch (const std::exception& e) {
                factoryError = spec.mark.error("creating process '" + spec.name + "': " + e.what());
            }
            return nullptr;
        };
        ReplicationOptions options{.ringOut = entry->ring.ringOut,
                                   .ringIn = entry->ring.ringIn,
                                   .ringCapacity = entry->ring.capacity,
                                   .fan = spec.fan,
                                   .serialOn = spec.serialOn};
        Status s = graph.addReplicated(spec.name, spec.replicas, make, options);
        if (factoryError) return *factoryError;
        if (!s) return spec.mark.error(s.error().message);
    }
    for (const ChannelSpec& c : topology.channels) {
        if (Status s = graph.connect(c.from, c.to, c.options); !s)
            return c.mark.error(s.error().message);
    }
    return Status::success();
}

}  // namespace kpn
