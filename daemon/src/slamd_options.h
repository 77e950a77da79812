#pragma once
// slamd's command line. Options that mirror a configuration key are turned
// into "section.key=value" overrides applied on top of the file.

#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

struct SlamdOptions {
    std::string configPath = "/etc/kpnslam/slamd.conf";
    bool configGiven = false;
    std::vector<std::string> overrides;
    bool checkOnly = false;
    bool help = false;
};

kpn::Result<SlamdOptions> parseSlamdOptions(int argc, char** argv);
const char* slamdUsage();

}  // namespace slamd
