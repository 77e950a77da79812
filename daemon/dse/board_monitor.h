#pragma once
// Reads back what the board is really doing while measure runs: each
// cluster's scaling_cur_freq and the thermal zones' temperatures, under a
// sysfs root so tests feed a fake tree. Bound to one thread.

#include <map>
#include <string>
#include <vector>

#include "dse/platform_model.h"
#include "kpn/result.h"

namespace dse {

struct BoardSample {
    std::map<std::string, long long> curKhz;  // per cluster
    double maxTempC = 0.0;                    // hottest zone; 0 when none configured
};

class BoardMonitor {
public:
    BoardMonitor(std::string sysfsRoot, PlatformModel platform, std::vector<std::string> zones);
    kpn::Result<BoardSample> sample() const;

private:
    std::string root_;
    PlatformModel platform_;
    std::vector<std::string> zones_;
};

}  // namespace dse
