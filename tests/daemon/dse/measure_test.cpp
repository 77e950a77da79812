// slam-dse measure end to end on a fake sysfs tree with a scripted power
// meter, and resuming after a real SIGKILL of the slam-dse process.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "dse/board_monitor.h"
#include "dse/burn_workload.h"
#include "dse/dse_config.h"
#include "dse/policy_hook.h"
#include "dse/mapping_set.h"
#include "dse/measure_runner.h"
#include "dse/power_source.h"
#include "profile_set.h"  // slamd's parser of v1
#include "dse/results_log.h"
#include "dse/service_times.h"
#include "fake_board.h"

namespace dse {
namespace {

using test::FakeBoard;

const char* kSmallSpace =
    "  mappings: [map1, map3]\n"
    "  freq_mhz: {big: [800, 2000], little: [800, 1400]}\n";

struct Rig {
    DseConfig config;
    PlatformModel platform;
    ServiceTimes times;
    MappingSet mappings;
};

Rig loadRig(const std::string& configPath) {
    Rig r;
    auto c = loadDseConfig(configPath);
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
    r.config = *c;
    r.platform = *loadPlatformModel(r.config.platformPath);
    r.times = *loadServiceTimes(r.config.serviceTimesPath);
    r.mappings = *loadMappings(r.config.mappingsPath, r.platform);
    return r;
}

TEST(ConfigurationApplier, SetsBothBoundsAndRejectsUnofferedFrequencies) {
    const FakeBoard b = test::makeFakeBoard("applier");
    Rig rig = loadRig(test::writeDseConfig(b, kSmallSpace));
    auto applierPtr = makeConfigurationApplier(b.root, rig.platform);
    ConfigurationApplier& applier = *applierPtr;
    const Mapping& map3 = *rig.mappings.find("map3");
    ASSERT_TRUE(applier.apply(map3, {{"big", 1800000}, {"little", 800000}}).ok());
    EXPECT_EQ(b.readValue(b.cpufreq("policy4", "scaling_min_freq")), "1800000");
    EXPECT_EQ(b.readValue(b.cpufreq("policy4", "scaling_max_freq")), "1800000");
    EXPECT_EQ(b.readValue(b.cpufreq("policy0", "scaling_max_freq")), "800000");
    ASSERT_TRUE(applier.apply(map3, {{"big", 800000}, {"little", 1400000}}).ok());
    EXPECT_EQ(b.readValue(b.cpufreq("policy4", "scaling_min_freq")), "800000");
    EXPECT_EQ(b.readValue(b.cpufreq("policy0", "scaling_min_freq")), "1400000");
    auto bad = applier.apply(map3, {{"big", 2100000}, {"little", 800000}});
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("policy4/scaling_available_frequencies"), std::string::npos)
        << bad.error().message;
    EXPECT_FALSE(applier.apply(map3, {{"big", 800000}}).ok());
}

TEST(PowerSources, HwmonViAndSerialParseTheirFormats) {
    const FakeBoard b = test::makeFakeBoard("power");
    b.write(b.root + "/hwmon/power1_input", "11700000");
    b.write(b.root + "/hwmon/curr1_input", "2000");
    b.write(b.root + "/hwmon/in1_input", "5100");
    auto hw = makePowerSource({"hwmon", b.root + "/hwmon/power1_input", "", "", "", 0});
    ASSERT_TRUE(hw.ok());
    EXPECT_NEAR(*(*hw)->readWatts(), 11.7, 1e-12);
    auto vi = makePowerSource({"hwmon_vi", "", b.root + "/hwmon/curr1_input",
                               b.root + "/hwmon/in1_input", "", 0});
    ASSERT_TRUE(vi.ok());
    EXPECT_NEAR(*(*vi)->readWatts(), 10.2, 1e-12);

    const std::string serial = b.root + "/meter.csv";
    std::ofstream(serial) << "# t,volts,watts\n0.0,5.1,9.5\n0.5,5.1,9.75\n0.9,5";
    auto s = makePowerSource({"serial", serial, "", "", "", 2});
    ASSERT_TRUE(s.ok());
    EXPECT_NEAR(*(*s)->readWatts(), 9.75, 1e-12);  // newest complete line
    std::ofstream(serial, std::ios::app) << ".1,10.25\n";
    EXPECT_NEAR(*(*s)->readWatts(), 10.25, 1e-12);  // the completed partial line
    EXPECT_NEAR(*(*s)->readWatts(), 10.25, 1e-12);  // nothing new: last value

    auto missing = makePowerSource({"hwmon", b.root + "/nope", "", "", "", 0});
    ASSERT_TRUE(missing.ok());
    auto err = (*missing)->readWatts();
    ASSERT_FALSE(err.ok());
    EXPECT_NE(err.error().message.find("/nope"), std::string::npos);
    auto cmd = makePowerSource({"command", "", "", "", "echo not-watts", 0});
    ASSERT_TRUE(cmd.ok());
    EXPECT_FALSE((*cmd)->readWatts().ok());
}

TEST(BurnWorkload, KeyframesAreSpreadEvenly) {
    int keyframes = 0;
    for (long long k = 0; k < 100; ++k) keyframes += BurnWorkload::isKeyframe(k, 0.2) ? 1 : 0;
    EXPECT_EQ(keyframes, 20);
    EXPECT_FALSE(BurnWorkload::isKeyframe(0, 0.2));
    EXPECT_TRUE(BurnWorkload::isKeyframe(4, 0.2));
}

TEST(MeasureRunner, MeasuresEveryConfigurationOnTheFakeBoard) {
    const FakeBoard b = test::makeFakeBoard("runner");
    b.setCapKhz("policy4", 1800000);  // the fake kernel throttles the A15s above 1.8 GHz
    Rig rig = loadRig(test::writeDseConfig(b, kSmallSpace));
    const MeasureConfig& m = rig.config.measure;
    auto power = makePowerSource(m.power);
    ASSERT_TRUE(power.ok());
    auto applier = makeConfigurationApplier(b.root, rig.platform);
    BoardMonitor monitor(b.root, rig.platform, m.thermalZones);
    BurnWorkload workload(rig.times, m.workload);
    MeasureRunner runner(*applier, **power, workload, monitor, rig.mappings,
                         {m.warmupS, m.durationS, m.sampleIntervalS});
    const std::string logPath = b.root + "/results.jsonl";
    auto log = ResultsLog::open(logPath);
    ASSERT_TRUE(log.ok());
    const auto configs = rig.config.explore.configurations();
    auto n = runner.run(configs, *log);
    ASSERT_TRUE(n.ok()) << n.error().message;
    EXPECT_EQ(*n, 8);
    ASSERT_EQ(log->records().size(), 8u);
    for (const auto& r : log->records()) {
        const int big = r.point.config.freqMhz.at("big");
        const int little = r.point.config.freqMhz.at("little");
        EXPECT_GT(r.frames, 0) << r.point.config.key();
        EXPECT_NEAR(r.point.fps, static_cast<double>(r.frames) / r.durationS, 1e-9);
        EXPECT_GE(r.durationS, 0.12);
        EXPECT_GE(r.powerSamples, 3);
        EXPECT_EQ(r.maxTempC, 61.5);
        // The scripted meter reads the frequencies the runner applied.
        EXPECT_NEAR(r.point.powerW, test::scriptedWatts(std::min(big, 1800), little), 1e-3)
            << r.point.config.key();
        EXPECT_EQ(r.throttled, big == 2000) << r.point.config.key();
        EXPECT_EQ(r.minCurKhz.at("big"), std::min(big, 1800) * 1000LL);
    }
    // Reopening sees everything and measures nothing again.
    auto reopened = ResultsLog::open(logPath);
    ASSERT_TRUE(reopened.ok());
    auto again = runner.run(configs, *reopened);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(*again, 0);
}

std::vector<std::string> lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

// stderr goes to `log`, so a failing run can say why.
pid_t spawnMeasure(const std::string& config, const std::string& results,
                   const std::string& profiles, const std::string& log) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        std::freopen(log.c_str(), "w", stderr);
        execl(SLAM_DSE_BIN, SLAM_DSE_BIN, "measure", "--config", config.c_str(), "--results",
              results.c_str(), "--out", profiles.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    return pid;
}

TEST(SlamDseMeasure, ResumesAfterAKillWithoutRepeatingAPoint) {
    const FakeBoard b = test::makeFakeBoard("resume");
    const std::string config = test::writeDseConfig(
        b, "  mappings: [map1, map2, map3]\n  freq_mhz: {big: [800, 1400, 2000], little: [800, 1400]}\n");
    const std::string results = b.root + "/results.jsonl";
    const std::string profiles = b.root + "/profiles.yaml";

    const pid_t first = spawnMeasure(config, results, profiles, b.root + "/first.log");
    ASSERT_GT(first, 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (lines(results).size() < 3 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(first, SIGKILL);
    int status = 0;
    waitpid(first, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    const auto before = lines(results);
    ASSERT_GE(before.size(), 3u);
    ASSERT_LT(before.size(), 18u) << "the kill came too late to test resuming";
    // A record cut short by the kill must be dropped, not parsed.
    std::ofstream(results, std::ios::app) << "{\"key\":\"map3/big=2000/lit";

    const pid_t second = spawnMeasure(config, results, profiles, b.root + "/second.log");
    waitpid(second, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 0) << "slam-dse measure (resumed) said:\n"
                                      << [&] {
                                             std::ifstream in(b.root + "/second.log");
                                             return std::string(std::istreambuf_iterator<char>(in), {});
                                         }();

    const auto after = lines(results);
    ASSERT_EQ(after.size(), 18u);
    for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i], before[i]) << "line " << i;
    auto log = ResultsLog::open(results);  // also rejects a configuration logged twice
    ASSERT_TRUE(log.ok()) << log.error().message;
    std::set<std::string> keys;
    for (const auto& r : log->records()) keys.insert(r.point.config.key());
    auto cfg = loadDseConfig(config);
    ASSERT_TRUE(cfg.ok());
    for (const auto& c : cfg->explore.configurations()) EXPECT_EQ(keys.count(c.key()), 1u) << c.key();

    // The profiles measure writes load back.
    auto set = slamd::loadProfiles(profiles);
    ASSERT_TRUE(set.ok()) << set.error().message;
    EXPECT_FALSE(set->profiles.empty());
    EXPECT_EQ(set->platform, "odroid-xu4");
}

}  // namespace
}  // namespace dse
