#include "cpufreq_control.h"

#include <sstream>

#include "kpn/log.h"
#include "sysfs_file.h"

namespace slamd {

CpufreqControl::CpufreqControl(std::string sysfsRoot, std::string policy)
    : dir_(std::move(sysfsRoot) + "/devices/system/cpu/cpufreq/" + std::move(policy)) {}

std::string CpufreqControl::method() const {
    auto govs = readText(dir_ + "/scaling_available_governors");
    if (govs && fileExists(dir_ + "/scaling_setspeed")) {
        std::istringstream ss(*govs);
        std::string g;
        while (ss >> g)
            if (g == "userspace") return "userspace";
    }
    return "minmax";
}

kpn::Result<long> CpufreqControl::currentKhz() const { return readLong(dir_ + "/scaling_cur_freq"); }

kpn::Status CpufreqControl::writeVerified(const std::string& file, long khz, SysfsWriter& writer) {
    const std::string path = dir_ + "/" + file;
    if (auto st = writer.write(path, std::to_string(khz)); !st) return st;
    if (writer.dryRun()) return {};
    auto back = readLong(path);
    if (!back) return back.error();
    if (*back != khz)
        return kpn::Error(path + ": wrote " + std::to_string(khz) + " kHz but reads back " + std::to_string(*back) +
                          " kHz (frequency not supported or clamped by a limit)");
    return {};
}

kpn::Status CpufreqControl::setFrequency(long khz, SysfsWriter& writer) {
    if (!fileExists(dir_)) return kpn::Error(dir_ + ": no such cpufreq policy");
    if (auto avail = readText(dir_ + "/scaling_available_frequencies"); avail) {
        std::istringstream ss(*avail);
        long f = 0;
        bool found = false;
        while (ss >> f) found = found || f == khz;
        if (!found)
            return kpn::Error(dir_ + "/scaling_available_frequencies: " + std::to_string(khz) +
                              " kHz is not offered (available: " + *avail + ")");
    }
    if (method() == "userspace") {
        auto gov = readText(dir_ + "/scaling_governor");
        if (!gov || *gov != "userspace") {
            const std::string path = dir_ + "/scaling_governor";
            if (auto st = writer.write(path, "userspace"); !st) return st;
            if (!writer.dryRun()) {
                auto back = readText(path);
                if (!back) return back.error();
                if (*back != "userspace")
                    return kpn::Error(path + ": wrote 'userspace' but reads back '" + *back + "'");
            }
        }
        return writeVerified("scaling_setspeed", khz, writer);
    }
    // The kernel rejects min > max, so widen in the direction of travel first.
    auto curMax = readLong(dir_ + "/scaling_max_freq");
    if (!curMax) {
        // Unreadable maximum (seen: a fake tree whose file a killed writer
        // had just truncated): the order cannot be chosen, so try both.
        KPN_LOG_WARN("policy") << curMax.error().message << "; writing both bounds";
        if (writeVerified("scaling_max_freq", khz, writer) && writeVerified("scaling_min_freq", khz, writer))
            return {};
        if (auto st = writeVerified("scaling_min_freq", khz, writer); !st) return st;
        return writeVerified("scaling_max_freq", khz, writer);
    }
    if (khz > *curMax) {
        if (auto st = writeVerified("scaling_max_freq", khz, writer); !st) return st;
        return writeVerified("scaling_min_freq", khz, writer);
    }
    if (auto st = writeVerified("scaling_min_freq", khz, writer); !st) return st;
    return writeVerified("scaling_max_freq", khz, writer);
}

}  // namespace slamd
