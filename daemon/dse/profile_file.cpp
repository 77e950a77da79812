#include "dse/profile_file.h"

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "dse/yaml_fields.h"

namespace dse {

ProfileSet profileSetFor(const PlatformModel& platform) {
    ProfileSet set;
    set.platform = platform.name;
    for (const auto& c : platform.clusters) set.clusters[c.name] = {c.cpus, c.cpufreqPolicy};
    return set;
}

std::string formatProfiles(const ProfileSet& set, const std::string& comment) {
    std::ostringstream os;
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) os << "# " << line << "\n";
    os << "version: 1\nplatform:\n  name: " << set.platform << "\n  clusters:\n"
       << "    # cpufreq policy directory under <sysfs>/devices/system/cpu/cpufreq/\n";
    // big first, as in the shipped file, then any other cluster by name.
    std::vector<std::string> order;
    if (set.clusters.count("big")) order.push_back("big");
    for (const auto& [name, info] : set.clusters)
        if (name != "big") order.push_back(name);
    for (const auto& name : order) {
        const auto& info = set.clusters.at(name);
        std::string cpus;
        for (int c : info.cpus) cpus += (cpus.empty() ? "" : ", ") + std::to_string(c);
        os << "    " << name << ":" << std::string(name.size() < 6 ? 6 - name.size() : 0, ' ')
           << " {cpus: [" << cpus << "], cpufreq_policy: " << info.cpufreqPolicy << "}\n";
    }
    os << "profiles:\n";
    for (const auto& p : set.profiles) {
        os << "  - name: " << p.name << "\n    mapping: " << p.mapping;
        if (&p == &set.profiles.front()) os << "          # a KPN topology under config/kpn/<mapping>.yaml";
        os << "\n    freq_khz: {";
        bool first = true;
        for (const auto& name : order) {
            auto it = p.freqKhz.find(name);
            if (it == p.freqKhz.end()) continue;
            os << (first ? "" : ", ") << name << ": " << it->second;
            first = false;
        }
        char buf[128];
        std::snprintf(buf, sizeof(buf), "}\n    expected_fps: %.2f\n    expected_power_w: %.2f\n",
                      p.expectedFps, p.expectedPowerW);
        os << buf;
    }
    return os.str();
}

kpn::Status writeProfiles(const std::string& path, const ProfileSet& set,
                          const std::string& comment) {
    // Write a sibling and rename, so slamd never reads a half-written file.
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        if (!out) return kpn::Error(tmp + ": cannot open for writing");
        out << formatProfiles(set, comment);
        out.close();
        if (!out) return kpn::Error(tmp + ": write failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        return kpn::Error(path + ": cannot rename " + tmp + " into place");
    return kpn::Status::success();
}

kpn::Result<ProfileSet> loadProfiles(const std::string& path) {
    auto root = loadYamlFile(path);
    if (!root) return root.error();
    if (auto v = checkVersion(*root, path); !v) return v.error();
    const YamlWhere top{path, ""};
    if (auto k = checkKeys(*root, top, {"version", "platform", "profiles"}); !k) return k.error();
    ProfileSet set;
    auto platform = requireChild(*root, top, "platform");
    if (!platform) return platform.error();
    const YamlWhere pw = top.child("platform");
    if (auto k = checkKeys(*platform, pw, {"name", "clusters"}); !k) return k.error();
    auto name = requireChild(*platform, pw, "name");
    if (!name) return name.error();
    auto nameStr = readString(*name, pw.child("name"));
    if (!nameStr) return nameStr.error();
    set.platform = *nameStr;
    auto clusters = requireChild(*platform, pw, "clusters");
    if (!clusters) return clusters.error();
    if (!clusters->IsMap() || clusters->size() == 0)
        return pw.child("clusters").error("expected a non-empty map");
    for (const auto& kv : *clusters) {
        const YamlWhere cw = pw.child("clusters").child(kv.first.Scalar());
        if (auto k = checkKeys(kv.second, cw, {"cpus", "cpufreq_policy"}); !k) return k.error();
        ProfileClusterInfo info;
        auto cpus = requireChild(kv.second, cw, "cpus");
        if (!cpus) return cpus.error();
        if (!cpus->IsSequence() || cpus->size() == 0)
            return cw.child("cpus").error("expected a non-empty list");
        for (const auto& c : *cpus) {
            auto v = readInt(c, cw.child("cpus"), 0, 1023);
            if (!v) return v.error();
            info.cpus.push_back(static_cast<int>(*v));
        }
        auto pol = requireChild(kv.second, cw, "cpufreq_policy");
        if (!pol) return pol.error();
        auto polStr = readString(*pol, cw.child("cpufreq_policy"));
        if (!polStr) return polStr.error();
        info.cpufreqPolicy = *polStr;
        set.clusters[kv.first.Scalar()] = info;
    }
    auto profiles = requireChild(*root, top, "profiles");
    if (!profiles) return profiles.error();
    if (!profiles->IsSequence() || profiles->size() == 0)
        return top.child("profiles").error("expected a non-empty list");
    std::set<std::string> names;
    for (size_t i = 0; i < profiles->size(); ++i) {
        const YAML::Node n = (*profiles)[i];
        const YamlWhere w = top.child("profiles").child(std::to_string(i));
        if (auto k = checkKeys(n, w, {"name", "mapping", "freq_khz", "expected_fps",
                                      "expected_power_w"});
            !k)
            return k.error();
        Profile p;
        auto pn = requireChild(n, w, "name");
        if (!pn) return pn.error();
        auto pnStr = readString(*pn, w.child("name"));
        if (!pnStr) return pnStr.error();
        p.name = *pnStr;
        if (!names.insert(p.name).second) return w.child("name").error("duplicate profile name");
        auto pm = requireChild(n, w, "mapping");
        if (!pm) return pm.error();
        auto pmStr = readString(*pm, w.child("mapping"));
        if (!pmStr) return pmStr.error();
        p.mapping = *pmStr;
        auto fk = requireChild(n, w, "freq_khz");
        if (!fk) return fk.error();
        if (!fk->IsMap()) return w.child("freq_khz").error("expected a map cluster -> kHz");
        for (const auto& kv : *fk) {
            const YamlWhere fw = w.child("freq_khz").child(kv.first.Scalar());
            if (!set.clusters.count(kv.first.Scalar())) return fw.error("unknown cluster");
            auto v = readInt(kv.second, fw, 1, 100000000);
            if (!v) return v.error();
            p.freqKhz[kv.first.Scalar()] = *v;
        }
        auto ef = requireChild(n, w, "expected_fps");
        if (!ef) return ef.error();
        auto efv = readDoubleIn(*ef, w.child("expected_fps"), 0.0, 10000.0);
        if (!efv) return efv.error();
        p.expectedFps = *efv;
        auto ep = requireChild(n, w, "expected_power_w");
        if (!ep) return ep.error();
        auto epv = readDoubleIn(*ep, w.child("expected_power_w"), 0.0, 10000.0);
        if (!epv) return epv.error();
        p.expectedPowerW = *epv;
        set.profiles.push_back(std::move(p));
    }
    return set;
}

}  // namespace dse
