#pragma once
// A fake ODROID-XU4 sysfs tree for the measure tests, with a scripted power
// meter: a shell script that plays the kernel (scaling_cur_freq follows
// scaling_max_freq, capped per policy to fake thermal throttling) and prints
// watts = 2 + 3 * f_big[GHz] + f_little[GHz].

#include <string>

namespace dse::test {

struct FakeBoard {
    std::string root;
    std::string powerCommand;

    std::string cpufreq(const std::string& policy, const std::string& file) const;
    std::string read(const std::string& path) const;
    // Without trailing whitespace (sysfs writers may or may not add a newline).
    std::string readValue(const std::string& path) const;
    void write(const std::string& path, const std::string& value) const;
    void setCapKhz(const std::string& policy, long long khz) const;
};

FakeBoard makeFakeBoard(const std::string& name);

// Expected scripted watts for a configuration (no throttling).
double scriptedWatts(int bigMhz, int littleMhz);

// A dse config in `board.root` using the shipped XU4 model files.
std::string writeDseConfig(const FakeBoard& board, const std::string& explore);

}  // namespace dse::test
