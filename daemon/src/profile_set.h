#pragma once
// Power profiles, format v1 (docs/profiles.md): a platform with CPU clusters
// (cpus, cpufreq policy directory) and profiles (mapping, one frequency per
// cluster, expected fps and power). slam-dse writes files of this shape;
// loadProfiles() is the one parser. Plain value types.

#include <map>
#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

struct Cluster {
    std::string name;  // "big", "little"
    std::vector<int> cpus;
    std::string cpufreqPolicy;  // directory under <sysfs>/devices/system/cpu/cpufreq/
};

struct Profile {
    std::string name;
    std::string mapping;
    std::map<std::string, long> freqKhz;  // cluster name -> kHz
    double expectedFps = 0.0;
    double expectedPowerW = 0.0;
};

struct ProfileSet {
    std::string source;
    std::string platform;
    std::vector<Cluster> clusters;
    std::vector<Profile> profiles;  // in file order

    // Index of the profile named `name`, or -1.
    int find(const std::string& name) const;
    // Indices ordered fastest (highest expected fps) first; ties: lower power first.
    std::vector<int> bySpeed() const;
    // The profile with the lowest expected power.
    int mostFrugal() const;
    std::vector<int> allCpus() const;
};

// Parses and validates a format-v1 file. Every error names the file and key.
kpn::Result<ProfileSet> loadProfiles(const std::string& path);

}  // namespace slamd
