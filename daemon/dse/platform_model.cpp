#include "dse/platform_model.h"

#include <set>

#include "dse/yaml_fields.h"

namespace dse {

kpn::Result<double> CoreType::voltage(int mhz) const {
    auto it = voltsByMhz.find(mhz);
    if (it == voltsByMhz.end())
        return kpn::Error("core type '" + name + "': no DVFS entry for " + std::to_string(mhz) +
                          " MHz");
    return it->second;
}

kpn::Result<double> CoreType::busyPowerW(int mhz) const {
    auto v = voltage(mhz);
    if (!v) return v;
    return dynScale * dynCoeffUwPerMhzV2 * 1e-6 * mhz * *v * *v;
}

const Cluster* PlatformModel::clusterOfCpu(int cpu) const {
    for (const auto& c : clusters)
        for (int x : c.cpus)
            if (x == cpu) return &c;
    return nullptr;
}

const Cluster* PlatformModel::cluster(const std::string& clusterName) const {
    for (const auto& c : clusters)
        if (c.name == clusterName) return &c;
    return nullptr;
}

const CoreType& PlatformModel::coreTypeOf(const Cluster& c) const {
    return coreTypes.at(c.coreType);  // validated by the loader
}

namespace {

kpn::Result<CoreType> readCoreType(const YAML::Node& node, const YamlWhere& where,
                                   const std::string& name) {
    auto keys = checkKeys(node, where,
                          {"capacity", "mem_fraction", "dyn_coeff_uw_per_mhz_v2", "dyn_scale",
                           "dvfs_volts"});
    if (!keys) return keys.error();
    CoreType t;
    t.name = name;
    struct Field {
        const char* key;
        double* dst;
        double lo, hi;
    };
    const Field fields[] = {{"capacity", &t.capacity, 1.0, 100000.0},
                           {"mem_fraction", &t.memFraction, 0.0, 1.0},
                           {"dyn_coeff_uw_per_mhz_v2", &t.dynCoeffUwPerMhzV2, 0.0, 100000.0}};
    for (const auto& f : fields) {
        auto n = requireChild(node, where, f.key);
        if (!n) return n.error();
        auto v = readDoubleIn(*n, where.child(f.key), f.lo, f.hi);
        if (!v) return v.error();
        *f.dst = *v;
    }
    if (node["dyn_scale"]) {
        auto v = readDoubleIn(node["dyn_scale"], where.child("dyn_scale"), 0.0, 100.0);
        if (!v) return v.error();
        t.dynScale = *v;
    }
    auto dvfs = requireChild(node, where, "dvfs_volts");
    if (!dvfs) return dvfs.error();
    const YamlWhere dw = where.child("dvfs_volts");
    if (!dvfs->IsMap() || dvfs->size() == 0) return dw.error("expected a map MHz -> volts");
    for (const auto& kv : *dvfs) {
        auto mhz = readInt(kv.first, dw, 1, 100000);
        if (!mhz) return mhz.error();
        auto volts = readDoubleIn(kv.second, dw.child(kv.first.Scalar()), 0.3, 2.0);
        if (!volts) return volts.error();
        t.voltsByMhz[static_cast<int>(*mhz)] = *volts;
    }
    return t;
}

kpn::Result<Cluster> readCluster(const YAML::Node& node, const YamlWhere& where,
                                 const std::string& name, const PlatformModel& model) {
    auto keys = checkKeys(node, where, {"core_type", "cpus", "cpufreq_policy"});
    if (!keys) return keys.error();
    Cluster c;
    c.name = name;
    auto type = requireChild(node, where, "core_type");
    if (!type) return type.error();
    auto typeName = readString(*type, where.child("core_type"));
    if (!typeName) return typeName.error();
    if (!model.coreTypes.count(*typeName))
        return where.child("core_type").error("unknown core type '" + *typeName + "'");
    c.coreType = *typeName;
    auto cpus = requireChild(node, where, "cpus");
    if (!cpus) return cpus.error();
    if (!cpus->IsSequence() || cpus->size() == 0)
        return where.child("cpus").error("expected a non-empty list of CPU numbers");
    for (const auto& n : *cpus) {
        auto cpu = readInt(n, where.child("cpus"), 0, 1023);
        if (!cpu) return cpu.error();
        c.cpus.push_back(static_cast<int>(*cpu));
    }
    auto policy = requireChild(node, where, "cpufreq_policy");
    if (!policy) return policy.error();
    auto policyName = readString(*policy, where.child("cpufreq_policy"));
    if (!policyName) return policyName.error();
    c.cpufreqPolicy = *policyName;
    return c;
}

}  // namespace

kpn::Result<PlatformModel> loadPlatformModel(const std::string& path) {
    auto root = loadYamlFile(path);
    if (!root) return root.error();
    auto version = checkVersion(*root, path);
    if (!version) return version.error();
    const YamlWhere top{path, ""};
    auto keys = checkKeys(*root, top, {"version", "name", "static_power_w", "core_types",
                                       "clusters"});
    if (!keys) return keys.error();
    PlatformModel model;
    auto name = requireChild(*root, top, "name");
    if (!name) return name.error();
    auto nameStr = readString(*name, top.child("name"));
    if (!nameStr) return nameStr.error();
    model.name = *nameStr;
    auto sp = requireChild(*root, top, "static_power_w");
    if (!sp) return sp.error();
    auto spv = readDoubleIn(*sp, top.child("static_power_w"), 0.0, 1000.0);
    if (!spv) return spv.error();
    model.staticPowerW = *spv;

    auto types = requireChild(*root, top, "core_types");
    if (!types) return types.error();
    if (!types->IsMap()) return top.child("core_types").error("expected a map");
    for (const auto& kv : *types) {
        const std::string typeName = kv.first.Scalar();
        auto t = readCoreType(kv.second, top.child("core_types").child(typeName), typeName);
        if (!t) return t.error();
        model.coreTypes[typeName] = std::move(*t);
    }
    auto clusters = requireChild(*root, top, "clusters");
    if (!clusters) return clusters.error();
    if (!clusters->IsMap() || clusters->size() == 0)
        return top.child("clusters").error("expected a non-empty map");
    std::set<int> seen;
    for (const auto& kv : *clusters) {
        const std::string clusterName = kv.first.Scalar();
        const YamlWhere cw = top.child("clusters").child(clusterName);
        auto c = readCluster(kv.second, cw, clusterName, model);
        if (!c) return c.error();
        for (int cpu : c->cpus)
            if (!seen.insert(cpu).second)
                return cw.child("cpus").error("cpu " + std::to_string(cpu) +
                                              " belongs to two clusters");
        model.clusters.push_back(std::move(*c));
    }
    return model;
}

}  // namespace dse
