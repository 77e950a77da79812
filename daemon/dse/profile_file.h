#pragma once
// Writing profile format v1 (config/profiles/xu4.yaml, docs/profiles.md): the
// operating points slamd's governor chooses among. The one parser of the
// format is slamd's loadProfiles (daemon/src/profile_set.h); the tests load
// what this writes through it. Plain value types.

#include <map>
#include <string>
#include <vector>

#include "dse/platform_model.h"
#include "kpn/result.h"

namespace dse {

struct Profile {
    std::string name;
    std::string mapping;
    std::map<std::string, long long> freqKhz;  // cluster -> kHz
    double expectedFps = 0.0;
    double expectedPowerW = 0.0;
};

struct ProfileClusterInfo {
    std::vector<int> cpus;
    std::string cpufreqPolicy;
};

struct ProfileSet {
    std::string platform;
    std::map<std::string, ProfileClusterInfo> clusters;
    std::vector<Profile> profiles;
};

// The text of a v1 file; `comment` lines go on top, each prefixed "# ".
std::string formatProfiles(const ProfileSet& set, const std::string& comment);
kpn::Status writeProfiles(const std::string& path, const ProfileSet& set,
                          const std::string& comment);

// The platform section of a profile file from a platform model.
ProfileSet profileSetFor(const PlatformModel& platform);

}  // namespace dse
