#include "mapping.h"

#include <algorithm>
#include <set>

#include <yaml-cpp/yaml.h>

namespace slamd {

namespace {

std::string where(const std::string& file, const std::string& key, const YAML::Node& node) {
    std::string s = file + ": key '" + key + "'";
    if (node.Mark().line >= 0) s += " (line " + std::to_string(node.Mark().line + 1) + ")";
    return s;
}

kpn::Result<std::vector<int>> cpuList(const YAML::Node& node, const std::string& context) {
    if (!node.IsSequence() || node.size() == 0)
        return kpn::Error(context + ": expected a non-empty list of CPU numbers");
    std::vector<int> cpus;
    for (const auto& c : node) {
        int cpu = -1;
        try {
            cpu = c.as<int>();
        } catch (const YAML::Exception&) {
            return kpn::Error(context + ": expected CPU numbers, got '" + YAML::Dump(c) + "'");
        }
        if (cpu < 0 || cpu > 1023) return kpn::Error(context + ": CPU " + std::to_string(cpu) + " out of range 0..1023");
        cpus.push_back(cpu);
    }
    return cpus;
}

}  // namespace

int Mapping::replicas(const std::string& process) const {
    return static_cast<int>(std::count_if(pins.begin(), pins.end(),
                                          [&](const ProcessPin& p) { return p.process == process; }));
}

bool Mapping::sameTopology(const Mapping& other) const {
    std::set<std::pair<std::string, int>> a, b;
    for (const auto& p : pins) a.emplace(p.process, p.replica);
    for (const auto& p : other.pins) b.emplace(p.process, p.replica);
    return a == b;
}

std::vector<int> Mapping::allCpus() const {
    std::set<int> s;
    for (const auto& p : pins) s.insert(p.cpus.begin(), p.cpus.end());
    return {s.begin(), s.end()};
}

kpn::Result<Mapping> loadMapping(const std::string& dir, const std::string& name) {
    const std::string file = dir + "/" + name + ".yaml";
    YAML::Node root;
    try {
        root = YAML::LoadFile(file);
    } catch (const YAML::BadFile&) {
        return kpn::Error(file + ": cannot open topology file for mapping '" + name + "'");
    } catch (const YAML::Exception& e) {
        return kpn::Error(file + ": " + e.what());
    }
    const YAML::Node procs = root["processes"];
    if (!procs || !procs.IsSequence() || procs.size() == 0)
        return kpn::Error(file + ": key 'processes': expected a non-empty list");
    Mapping m;
    m.name = name;
    m.source = file;
    for (std::size_t i = 0; i < procs.size(); ++i) {
        const YAML::Node p = procs[i];
        const std::string key = "processes[" + std::to_string(i) + "]";
        if (!p["name"] || !p["name"].IsScalar())
            return kpn::Error(where(file, key + ".name", p) + ": expected a process name");
        const std::string pname = p["name"].as<std::string>();
        int replicas = 1;
        if (p["replicas"]) {
            try {
                replicas = p["replicas"].as<int>();
            } catch (const YAML::Exception&) {
                replicas = 0;
            }
            if (replicas < 1 || replicas > 64)
                return kpn::Error(where(file, key + ".replicas", p["replicas"]) + ": expected an integer 1..64");
        }
        const YAML::Node cores = p["cores"];
        const std::string ckey = where(file, key + ".cores", cores ? cores : p);
        if (!cores) return kpn::Error(ckey + ": missing (process '" + pname + "' needs a placement)");
        const bool perReplica = cores.IsSequence() && cores.size() > 0 && cores[0].IsSequence();
        if (perReplica && cores.size() != static_cast<std::size_t>(replicas))
            return kpn::Error(ckey + ": expected " + std::to_string(replicas) + " CPU lists, one per replica");
        for (int r = 0; r < replicas; ++r) {
            auto cpus = cpuList(perReplica ? cores[static_cast<std::size_t>(r)] : cores, ckey);
            if (!cpus) return cpus.error();
            m.pins.push_back({pname, r, std::move(*cpus)});
        }
    }
    return m;
}

Mapping foldMapping(const Mapping& mapping, const std::vector<int>& allowed) {
    if (allowed.empty()) return mapping;
    Mapping out = mapping;
    for (auto& pin : out.pins) {
        std::set<int> folded;
        for (int c : pin.cpus) folded.insert(allowed[static_cast<std::size_t>(c) % allowed.size()]);
        pin.cpus.assign(folded.begin(), folded.end());
    }
    return out;
}

}  // namespace slamd
