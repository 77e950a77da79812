#include "fake_board.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dse::test {

namespace fs = std::filesystem;

std::string FakeBoard::cpufreq(const std::string& policy, const std::string& file) const {
    return root + "/devices/system/cpu/cpufreq/" + policy + "/" + file;
}

std::string FakeBoard::read(const std::string& path) const {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string FakeBoard::readValue(const std::string& path) const {
    std::string s = read(path);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
}

void FakeBoard::write(const std::string& path, const std::string& value) const {
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << value << "\n";
}

void FakeBoard::setCapKhz(const std::string& policy, long long khz) const {
    write(root + "/cap_" + policy, std::to_string(khz));
}

FakeBoard makeFakeBoard(const std::string& name) {
    FakeBoard b;
    b.root = ::testing::TempDir() + "/fake_board_" + name;
    fs::remove_all(b.root);
    const std::pair<const char*, const char*> policies[] = {
        {"policy4", "800000 1000000 1200000 1400000 1600000 1800000 2000000"},
        {"policy0", "800000 1000000 1200000 1400000"}};
    for (const auto& [policy, freqs] : policies) {
        b.write(b.cpufreq(policy, "scaling_available_frequencies"), freqs);
        b.write(b.cpufreq(policy, "scaling_min_freq"), "200000");
        b.write(b.cpufreq(policy, "scaling_max_freq"), "2000000");
        b.write(b.cpufreq(policy, "scaling_cur_freq"), "200000");
        b.setCapKhz(policy, 10000000);
    }
    b.write(b.root + "/class/thermal/thermal_zone0/temp", "55000");
    b.write(b.root + "/class/thermal/thermal_zone1/temp", "61500");
    const std::string script = b.root + "/power.sh";
    std::ofstream(script) << "#!/bin/sh\n"
                             "R='" << b.root << "'\n"
                             "for p in policy0 policy4; do\n"
                             "  d=$R/devices/system/cpu/cpufreq/$p\n"
                             "  max=$(cat $d/scaling_max_freq); cap=$(cat $R/cap_$p)\n"
                             "  cur=$max; [ \"$cur\" -gt \"$cap\" ] && cur=$cap\n"
                             "  echo $cur > $d/scaling_cur_freq\n"
                             "done\n"
                             "b=$(cat $R/devices/system/cpu/cpufreq/policy4/scaling_cur_freq)\n"
                             "l=$(cat $R/devices/system/cpu/cpufreq/policy0/scaling_cur_freq)\n"
                             "awk -v b=$b -v l=$l 'BEGIN { printf \"%.4f\\n\", 2 + 3*b/1e6 + l/1e6 }'\n";
    fs::permissions(script, fs::perms::owner_all);
    b.powerCommand = script;
    return b;
}

double scriptedWatts(int bigMhz, int littleMhz) { return 2.0 + 3.0 * bigMhz / 1000.0 + littleMhz / 1000.0; }

std::string writeDseConfig(const FakeBoard& board, const std::string& explore) {
    const std::string src = std::string(KPNSLAM_SOURCE_DIR) + "/config/platforms/";
    const std::string path = board.root + "/dse.yaml";
    std::ofstream(path) << "version: 1\n"
                        << "platform: " << src << "odroid-xu4.yaml\n"
                        << "service_times: " << src << "odroid-xu4-service-times.yaml\n"
                        << "mappings: " << src << "odroid-xu4-mappings.yaml\n"
                        << "flight: {battery_mah: 1800, battery_v: 14.8, motor_power_w: 71}\n"
                        << "constraints: {fps: [0, 100000], power_w: [0, 100]}\n"
                        << "explore:\n" << explore
                        << "choice: {names: [A, B, C], min_flight_gain_s: 1}\n"
                        << "measure:\n"
                        << "  sysfs_root: " << board.root << "\n"
                        << "  warmup_s: 0.02\n  duration_s: 0.12\n  sample_interval_s: 0.04\n"
                        << "  thermal_zones: [thermal_zone0, thermal_zone1]\n"
                        << "  power: {type: command, command: \"" << board.powerCommand << "\"}\n"
                        << "  workload: {type: burn, iterations_per_ms: 20000, pin: false}\n";
    return path;
}

}  // namespace dse::test
