#include "dse/board_monitor.h"

#include <algorithm>

#include "sysfs_file.h"  // slamd (daemon/src)

namespace dse {

BoardMonitor::BoardMonitor(std::string sysfsRoot, PlatformModel platform,
                           std::vector<std::string> zones)
    : root_(std::move(sysfsRoot)), platform_(std::move(platform)), zones_(std::move(zones)) {}

kpn::Result<BoardSample> BoardMonitor::sample() const {
    BoardSample s;
    for (const auto& c : platform_.clusters) {
        auto khz = slamd::readLong(root_ + "/devices/system/cpu/cpufreq/" + c.cpufreqPolicy +
                                "/scaling_cur_freq");
        if (!khz) return khz.error();
        s.curKhz[c.name] = *khz;
    }
    for (const auto& z : zones_) {
        auto milli = slamd::readLong(root_ + "/class/thermal/" + z + "/temp");
        if (!milli) return milli.error();
        s.maxTempC = std::max(s.maxTempC, static_cast<double>(*milli) / 1000.0);
    }
    return s;
}

}  // namespace dse
