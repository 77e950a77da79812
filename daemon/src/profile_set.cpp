#include "profile_set.h"

#include <algorithm>
#include <numeric>
#include <set>

#include <yaml-cpp/yaml.h>

namespace slamd {

namespace {

struct Ctx {
    std::string file;
    kpn::Error err(const std::string& key, const YAML::Node& n, const std::string& what) const {
        std::string s = file + ": key '" + key + "'";
        if (n && n.Mark().line >= 0) s += " (line " + std::to_string(n.Mark().line + 1) + ")";
        return kpn::Error(s + ": " + what);
    }
};

template <typename T>
bool scalar(const YAML::Node& n, T& out) {
    if (!n || !n.IsScalar()) return false;
    try {
        out = n.as<T>();
        return true;
    } catch (const YAML::Exception&) {
        return false;
    }
}

kpn::Result<Cluster> parseCluster(const Ctx& c, const std::string& name, const YAML::Node& n) {
    const std::string key = "platform.clusters." + name;
    Cluster cl;
    cl.name = name;
    if (!n.IsMap()) return c.err(key, n, "expected a map with 'cpus' and 'cpufreq_policy'");
    const YAML::Node cpus = n["cpus"];
    if (!cpus || !cpus.IsSequence() || cpus.size() == 0)
        return c.err(key + ".cpus", cpus ? cpus : n, "expected a non-empty list of CPU numbers");
    for (const auto& cpu : cpus) {
        int v = -1;
        if (!scalar(cpu, v) || v < 0 || v > 1023) return c.err(key + ".cpus", cpu, "expected CPU numbers 0..1023");
        cl.cpus.push_back(v);
    }
    if (!scalar(n["cpufreq_policy"], cl.cpufreqPolicy) || cl.cpufreqPolicy.empty() ||
        cl.cpufreqPolicy.find('/') != std::string::npos)
        return c.err(key + ".cpufreq_policy", n, "expected a policy directory name like 'policy4'");
    return cl;
}

kpn::Result<Profile> parseProfile(const Ctx& c, std::size_t i, const YAML::Node& n,
                                  const std::vector<Cluster>& clusters) {
    const std::string key = "profiles[" + std::to_string(i) + "]";
    Profile p;
    if (!n.IsMap()) return c.err(key, n, "expected a map");
    for (const auto& kv : n) {
        if (!kv.first.IsScalar()) return c.err(key, kv.first, "expected key names");
        const std::string& k = kv.first.Scalar();
        if (k != "name" && k != "mapping" && k != "freq_khz" && k != "expected_fps" && k != "expected_power_w")
            return c.err(key + "." + k, kv.first, "unknown key");
    }
    if (!scalar(n["name"], p.name) || p.name.empty()) return c.err(key + ".name", n, "expected a profile name");
    if (!scalar(n["mapping"], p.mapping) || p.mapping.empty() || p.mapping.find('/') != std::string::npos)
        return c.err(key + ".mapping", n, "expected a mapping name like 'map3'");
    if (!scalar(n["expected_fps"], p.expectedFps) || !(p.expectedFps > 0.0) || p.expectedFps > 1000.0)
        return c.err(key + ".expected_fps", n, "expected a number in (0, 1000]");
    if (!scalar(n["expected_power_w"], p.expectedPowerW) || !(p.expectedPowerW > 0.0) || p.expectedPowerW > 1000.0)
        return c.err(key + ".expected_power_w", n, "expected a number of watts in (0, 1000]");
    const YAML::Node f = n["freq_khz"];
    if (!f || !f.IsMap()) return c.err(key + ".freq_khz", n, "expected a map cluster -> kHz");
    for (const auto& kv : f) {
        if (!kv.first.IsScalar()) return c.err(key + ".freq_khz", kv.first, "expected cluster names as keys");
        const std::string& cl = kv.first.Scalar();
        if (std::none_of(clusters.begin(), clusters.end(), [&](const Cluster& x) { return x.name == cl; }))
            return c.err(key + ".freq_khz." + cl, kv.first, "no such cluster in platform.clusters");
        long khz = 0;
        if (!scalar(kv.second, khz) || khz < 10000 || khz > 10000000)
            return c.err(key + ".freq_khz." + cl, kv.second, "expected a frequency in kHz (10000..10000000)");
        p.freqKhz[cl] = khz;
    }
    for (const auto& cl : clusters)
        if (!p.freqKhz.count(cl.name)) return c.err(key + ".freq_khz." + cl.name, f, "missing (every cluster needs a frequency)");
    return p;
}

}  // namespace

int ProfileSet::find(const std::string& name) const {
    for (std::size_t i = 0; i < profiles.size(); ++i)
        if (profiles[i].name == name) return static_cast<int>(i);
    return -1;
}

std::vector<int> ProfileSet::bySpeed() const {
    std::vector<int> idx(profiles.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
        const auto& pa = profiles[static_cast<std::size_t>(a)];
        const auto& pb = profiles[static_cast<std::size_t>(b)];
        if (pa.expectedFps != pb.expectedFps) return pa.expectedFps > pb.expectedFps;
        return pa.expectedPowerW < pb.expectedPowerW;
    });
    return idx;
}

int ProfileSet::mostFrugal() const {
    int best = -1;
    for (std::size_t i = 0; i < profiles.size(); ++i)
        if (best < 0 || profiles[i].expectedPowerW < profiles[static_cast<std::size_t>(best)].expectedPowerW)
            best = static_cast<int>(i);
    return best;
}

std::vector<int> ProfileSet::allCpus() const {
    std::set<int> s;
    for (const auto& c : clusters) s.insert(c.cpus.begin(), c.cpus.end());
    return {s.begin(), s.end()};
}

namespace {
kpn::Result<ProfileSet> parseProfileSet(const Ctx& c, const YAML::Node& root) {
    const std::string& path = c.file;
    if (!root.IsMap()) return kpn::Error(path + ": expected a YAML map with 'version', 'platform', 'profiles'");
    int version = 0;
    if (!scalar(root["version"], version) || version != 1)
        return c.err("version", root["version"], "expected 1 (profile format v1)");
    ProfileSet set;
    set.source = path;
    const YAML::Node plat = root["platform"];
    if (!plat || !plat.IsMap()) return c.err("platform", root, "expected a map with 'name' and 'clusters'");
    if (!scalar(plat["name"], set.platform) || set.platform.empty())
        return c.err("platform.name", plat, "expected a platform name");
    const YAML::Node clusters = plat["clusters"];
    if (!clusters || !clusters.IsMap() || clusters.size() == 0)
        return c.err("platform.clusters", plat, "expected a non-empty map of clusters");
    std::set<int> seenCpus;
    for (const auto& kv : clusters) {
        if (!kv.first.IsScalar()) return c.err("platform.clusters", kv.first, "expected cluster names as keys");
        auto cl = parseCluster(c, kv.first.Scalar(), kv.second);
        if (!cl) return cl.error();
        for (int cpu : cl->cpus)
            if (!seenCpus.insert(cpu).second)
                return c.err("platform.clusters." + cl->name + ".cpus", kv.second, "CPU " + std::to_string(cpu) + " is in two clusters");
        set.clusters.push_back(std::move(*cl));
    }
    const YAML::Node profiles = root["profiles"];
    if (!profiles || !profiles.IsSequence() || profiles.size() == 0)
        return c.err("profiles", root, "expected a non-empty list of profiles");
    for (std::size_t i = 0; i < profiles.size(); ++i) {
        auto p = parseProfile(c, i, profiles[i], set.clusters);
        if (!p) return p.error();
        if (set.find(p->name) >= 0)
            return c.err("profiles[" + std::to_string(i) + "].name", profiles[i], "duplicate profile name '" + p->name + "'");
        set.profiles.push_back(std::move(*p));
    }
    return set;
}
}  // namespace

kpn::Result<ProfileSet> loadProfiles(const std::string& path) {
    Ctx c{path};
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        return kpn::Error(path + ": cannot open profile file");
    } catch (const YAML::Exception& e) {
        return kpn::Error(path + ": " + e.what());
    }
    // The checks below name what they refuse; a conversion they missed
    // is still an error naming the file, not an exception out of here.
    try {
        return parseProfileSet(c, root);
    } catch (const YAML::Exception& e) {
        return kpn::Error(path + ": " + e.what());
    }
}

}  // namespace slamd
