#include "kpn/mapping.h"

#include <sched.h>
#include <sys/sysinfo.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

namespace kpn {

const char* toString(CorePolicy policy) {
    switch (policy) {
        case CorePolicy::Strict:
            return "strict";
        case CorePolicy::Fold:
            return "fold";
    }
    return "?";
}

Result<CpuInfo> CpuInfo::current() {
    CpuInfo info;
    info.configured = get_nprocs_conf();
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof(set), &set) != 0) {
        return Error(std::string("sched_getaffinity: ") + std::strerror(errno));
    }
    for (int c = 0; c < CPU_SETSIZE; ++c) {
        if (CPU_ISSET(c, &set)) info.allowed.push_back(c);
    }
    if (info.allowed.empty()) return Error("sched_getaffinity: empty CPU set");
    info.configured = std::max(info.configured, info.allowed.back() + 1);
    return info;
}

const char* toString(SerialPlacement placement) {
    switch (placement) {
        case SerialPlacement::Own:
            return "own";
        case SerialPlacement::First:
            return "first";
        case SerialPlacement::Faster:
            return "faster";
    }
    return "?";
}

std::vector<long> coreSpeeds(int configured, const std::string& root) {
    const std::size_t n = configured > 0 ? static_cast<std::size_t>(configured) : 0;
    // Every core's value from `file`, or nothing when a core lacks one.
    auto read = [&](const char* file) -> std::optional<std::vector<long>> {
        std::vector<long> v(n, 0);
        for (std::size_t c = 0; c < n; ++c) {
            std::ifstream in(root + "/cpu" + std::to_string(c) + "/" + file);
            if (!(in >> v[c]) || v[c] <= 0) return std::nullopt;
        }
        if (n == 0) return std::nullopt;
        return v;
    };
    const auto capacity = read("cpu_capacity");
    const auto uniform = [](const std::vector<long>& v) {
        return std::all_of(v.begin(), v.end(), [&](long x) { return x == v.front(); });
    };
    // A kernel without the device tree's capacities reports 1024 for every
    // core; cpufreq's maxima may still tell the clusters apart.
    if (capacity && !uniform(*capacity)) return *capacity;
    if (auto freq = read("cpufreq/cpuinfo_max_freq")) return *freq;
    if (capacity) return *capacity;
    return std::vector<long>(n, 0);
}

std::string formatCpuList(const std::vector<int>& cores) {
    std::string out;
    for (std::size_t i = 0; i < cores.size();) {
        std::size_t j = i;
        while (j + 1 < cores.size() && cores[j + 1] == cores[j] + 1) ++j;
        if (!out.empty()) out += ",";
        out += std::to_string(cores[i]);
        if (j > i) out.append("-").append(std::to_string(cores[j]));
        i = j + 1;
    }
    return out.empty() ? "none" : out;
}

Result<std::vector<int>> resolveCores(const std::string& process, const std::vector<int>& cores,
                                      const CpuInfo& cpus, CorePolicy policy) {
    const std::string who = "process '" + process + "': ";
    if (cores.empty()) return Error(who + "the mapping lists no core");
    if (cpus.allowed.empty()) return Error(who + "no CPU is allowed to this process");
    std::vector<int> out;
    for (int c : cores) {
        if (c < 0) return Error(who + "core " + std::to_string(c) + " is negative");
        if (policy == CorePolicy::Fold) {
            out.push_back(cpus.allowed[static_cast<std::size_t>(c) % cpus.allowed.size()]);
            continue;
        }
        if (c >= cpus.configured || c >= CPU_SETSIZE) {
            return Error(who + "core " + std::to_string(c) +
                         " does not exist (this machine has cores " +
                         (cpus.configured > 1 ? "0-" + std::to_string(cpus.configured - 1)
                                              : std::string("0")) +
                         "); the fold policy maps it onto the allowed cores");
        }
        if (!std::binary_search(cpus.allowed.begin(), cpus.allowed.end(), c)) {
            return Error(who + "core " + std::to_string(c) +
                         " is not in this process's allowed CPU set {" +
                         formatCpuList(cpus.allowed) + "} (sched_getaffinity)");
        }
        out.push_back(c);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace kpn
