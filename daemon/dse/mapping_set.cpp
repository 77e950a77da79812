#include "dse/mapping_set.h"

#include <set>

#include "dse/yaml_fields.h"

namespace dse {

int Mapping::replicas(const std::string& process) const {
    int n = 0;
    for (const auto& i : instances) n += i.process == process ? 1 : 0;
    return n;
}

const Mapping* MappingSet::find(const std::string& mappingName) const {
    auto it = mappings.find(mappingName);
    return it == mappings.end() ? nullptr : &it->second;
}

kpn::Result<MappingSet> loadMappings(const std::string& path, const PlatformModel& platform) {
    auto root = loadYamlFile(path);
    if (!root) return root.error();
    auto version = checkVersion(*root, path);
    if (!version) return version.error();
    const YamlWhere top{path, ""};
    auto keys = checkKeys(*root, top, {"version", "mappings"});
    if (!keys) return keys.error();
    auto maps = requireChild(*root, top, "mappings");
    if (!maps) return maps.error();
    if (!maps->IsMap() || maps->size() == 0)
        return top.child("mappings").error("expected a non-empty map");
    MappingSet set;
    for (const auto& kv : *maps) {
        Mapping m;
        m.name = kv.first.Scalar();
        const YamlWhere mw = top.child("mappings").child(m.name);
        if (!kv.second.IsSequence() || kv.second.size() == 0)
            return mw.error("expected a non-empty list of {name, process, cpu}");
        std::set<std::string> names;
        for (size_t i = 0; i < kv.second.size(); ++i) {
            const YAML::Node n = kv.second[i];
            const YamlWhere iw = mw.child(std::to_string(i));
            auto ik = checkKeys(n, iw, {"name", "process", "cpu"});
            if (!ik) return ik.error();
            ProcessInstance inst;
            auto nameNode = requireChild(n, iw, "name");
            if (!nameNode) return nameNode.error();
            auto nm = readString(*nameNode, iw.child("name"));
            if (!nm) return nm.error();
            inst.name = *nm;
            if (!names.insert(inst.name).second)
                return iw.child("name").error("duplicate instance '" + inst.name + "'");
            inst.process = inst.name;
            if (n["process"]) {
                auto pr = readString(n["process"], iw.child("process"));
                if (!pr) return pr.error();
                inst.process = *pr;
            }
            auto cpuNode = requireChild(n, iw, "cpu");
            if (!cpuNode) return cpuNode.error();
            auto cpu = readInt(*cpuNode, iw.child("cpu"), 0, 1023);
            if (!cpu) return cpu.error();
            inst.cpu = static_cast<int>(*cpu);
            if (!platform.clusterOfCpu(inst.cpu))
                return iw.child("cpu").error("cpu " + std::to_string(inst.cpu) +
                                             " is in no cluster of platform '" + platform.name +
                                             "'");
            m.instances.push_back(std::move(inst));
        }
        set.mappings[m.name] = std::move(m);
    }
    return set;
}

}  // namespace dse
