#include "dse/frequency_applier.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace dse {

kpn::Result<std::string> readSysfsText(const std::string& path) {
    std::ifstream in(path);
    if (!in) return kpn::Error(path + ": cannot open for reading");
    std::string text;
    char buf[512];
    while (in.read(buf, sizeof(buf)) || in.gcount() > 0)
        text.append(buf, static_cast<size_t>(in.gcount()));
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    return text;
}

kpn::Result<long long> readSysfsInt(const std::string& path) {
    auto text = readSysfsText(path);
    if (!text) return text.error();
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text->c_str(), &end, 10);
    if (end == text->c_str() || *end != '\0' || errno != 0)
        return kpn::Error(path + ": expected an integer, got '" + *text + "'");
    return v;
}

kpn::Status writeSysfsText(const std::string& path, const std::string& value) {
    std::ofstream out(path);
    if (!out) return kpn::Error(path + ": cannot open for writing: " + std::strerror(errno));
    out << value << "\n";
    out.close();
    if (!out) return kpn::Error(path + ": write of '" + value + "' failed");
    return kpn::Status::success();
}

SysfsCpufreqApplier::SysfsCpufreqApplier(std::string sysfsRoot, PlatformModel platform)
    : root_(std::move(sysfsRoot)), platform_(std::move(platform)) {}

kpn::Status SysfsCpufreqApplier::apply(const std::map<std::string, long long>& khz) {
    for (const auto& cluster : platform_.clusters) {
        auto it = khz.find(cluster.name);
        if (it == khz.end())
            return kpn::Error("no frequency given for cluster '" + cluster.name + "'");
        if (auto s = applyCluster(cluster, it->second); !s) return s;
    }
    return kpn::Status::success();
}

kpn::Status SysfsCpufreqApplier::applyCluster(const Cluster& cluster, long long khz) {
    const std::string dir = root_ + "/devices/system/cpu/cpufreq/" + cluster.cpufreqPolicy + "/";
    auto available = readSysfsText(dir + "scaling_available_frequencies");
    if (available) {
        std::istringstream is(*available);
        bool found = false;
        for (long long f; is >> f;) found = found || f == khz;
        if (!found)
            return kpn::Error(dir + "scaling_available_frequencies: " + std::to_string(khz) +
                              " kHz is not offered (have: " + *available + ")");
    }
    auto currentMin = readSysfsInt(dir + "scaling_min_freq");
    if (!currentMin) return currentMin.error();
    const std::string value = std::to_string(khz);
    // Raising: move max up first; lowering: move min down first.
    const bool raising = khz >= *currentMin;
    const char* first = raising ? "scaling_max_freq" : "scaling_min_freq";
    const char* second = raising ? "scaling_min_freq" : "scaling_max_freq";
    if (auto s = writeSysfsText(dir + first, value); !s) return s;
    return writeSysfsText(dir + second, value);
}

}  // namespace dse
