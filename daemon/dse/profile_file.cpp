#include "dse/profile_file.h"

#include <cstdio>
#include <fstream>
#include <sstream>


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

}  // namespace dse
