// slam-dse measure end to end on a fake sysfs tree with a scripted power
// meter, resuming after a real SIGKILL of the slam-dse process, and
// slam-dse analyze on a hand-made log with throttled points.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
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

// A measurement log is read back by analyze and by a resumed measure. A
// number in an integer field that does not fit its type (JSON gives a
// float for one with too many digits) used to reach nlohmann::json's
// get<int>(), a cast with undefined behaviour (found by the dse_files fuzz
// target); now it is an error naming the line and the key.
TEST(ResultsLog, AnIntegerFieldBeyondItsTypeIsAnErrorNamingLineAndKey) {
    // A record at `mhz` on the big cluster, with one field's text replaced.
    auto record = [](int mhz, const std::string& from = "", const std::string& to = "") {
        std::string line = R"({"mapping":"map3","freq_mhz":{"big":)" + std::to_string(mhz) +
                           R"(},"fps":17.2,"power_w":11.7,"duration_s":60,"frames":1034,"power_samples":120,)"
                           R"("target_khz":{"big":1800000},"min_cur_khz":{"big":1800000},"max_temp_c":60,)"
                           R"("throttled":false})";
        if (!from.empty()) line.replace(line.find(from), from.size(), to);
        return line;
    };
    const std::string path = ::testing::TempDir() + "/results_range.jsonl";
    auto withSecond = [&](const std::string& second) {
        std::ofstream(path) << record(1800) << "\n" << second << "\n";
        return ResultsLog::open(path);
    };
    auto ok = withSecond(record(1600));
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    EXPECT_EQ(ok->records().size(), 2u);
    struct Case {
        std::string from, to, expect;
    } cases[] = {
        {"\"power_samples\":120", "\"power_samples\":1666666666666666666666666",
         ":2: key 'power_samples': expected an integer in [-2147483648, 2147483647], got 1.66"},
        {"\"power_samples\":120", "\"power_samples\":3000000000", "key 'power_samples'"},
        {"\"frames\":1034", "\"frames\":1e30", "key 'frames': expected an integer"},
        {"\"frames\":1034", "\"frames\":18446744073709551615", "key 'frames'"},
        {"\"min_cur_khz\":{\"big\":1800000}", "\"min_cur_khz\":{\"big\":1.5e300}", "key 'min_cur_khz.big'"},
        {"\"min_cur_khz\":{\"big\":1800000}", "\"min_cur_khz\":[1]", "key 'min_cur_khz': expected an object"},
        {"\"big\":1600}", "\"big\":3000000000}", "key 'freq_mhz.big': expected an integer in [1, 100000]"},
    };
    for (const auto& c : cases) {
        auto r = withSecond(record(1600, c.from, c.to));
        ASSERT_FALSE(r.ok()) << c.to;
        EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << r.error().message;
    }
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

// One line of measure's JSONL log, as measure writes it.
std::string logLine(const std::string& mapping, int big, int little, double fps, double watts,
                    int minBigMhz, double maxTempC, bool throttled) {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "{\"key\":\"%s/big=%d/little=%d\",\"mapping\":\"%s\","
                  "\"freq_mhz\":{\"big\":%d,\"little\":%d},\"fps\":%.2f,\"power_w\":%.2f,"
                  "\"duration_s\":60.0,\"frames\":%d,\"power_samples\":120,"
                  "\"target_khz\":{\"big\":%d000,\"little\":%d000},"
                  "\"min_cur_khz\":{\"big\":%d000,\"little\":%d000},"
                  "\"max_temp_c\":%.1f,\"throttled\":%s}\n",
                  mapping.c_str(), big, little, mapping.c_str(), big, little, fps, watts,
                  static_cast<int>(fps * 60), big, little, minBigMhz, little, maxTempC,
                  throttled ? "true" : "false");
    return buf;
}

// Runs `slam-dse analyze` on `results`; stdout to `report`, stderr to `log`.
int runAnalyze(const std::string& config, const std::string& results, const std::string& out,
               const std::string& plot, const std::string& report, const std::string& log,
               bool allowThrottled) {
    const std::string cmd = std::string("'") + SLAM_DSE_BIN + "' analyze --config '" + config +
                            "' --results '" + results + "'" +
                            (allowThrottled ? " --allow-throttled" : "") + " --out '" + out +
                            "' --plot '" + plot + "' >'" + report + "' 2>'" + log + "'";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(SlamDseAnalyze, LeavesThrottledPointsOutOfTheFrontAndTheChoice) {
    const FakeBoard b = test::makeFakeBoard("analyze-throttled");
    const std::string config = test::writeDseConfig(b, kSmallSpace);
    const std::string results = b.root + "/measured.jsonl";
    // map3 at 2.0/1.4 GHz is the fastest point: it would be A, but the board
    // held big at 1.8 GHz (logged throttled, 85 C). 2.0/1.2 GHz read back
    // 1.8 GHz too, not flagged in the log (the read-back alone counts); it
    // dominates 1.8/1.4 GHz, which must still be on the front once the
    // throttled points are left out, and so become A.
    std::ofstream(results) << logLine("map3", 2000, 1400, 19.00, 11.80, 1800, 85.0, true)
                           << logLine("map3", 2000, 1200, 18.50, 10.90, 1800, 80.0, false)
                           << logLine("map3", 1800, 1400, 18.00, 11.00, 1800, 70.0, false)
                           << logLine("map3", 1800, 1000, 17.00, 10.00, 1800, 66.0, false)
                           << logLine("map3", 1600, 800, 15.00, 9.00, 1600, 60.0, false)
                           << logLine("map1", 2000, 1400, 7.00, 9.50, 2000, 60.0, false);
    const std::string out = b.root + "/profiles.yaml", plot = b.root + "/plot.svg";
    const std::string report = b.root + "/report.md", log = b.root + "/stderr.txt";

    ASSERT_EQ(runAnalyze(config, results, out, plot, report, log, false), 0) << b.read(log);
    auto set = slamd::loadProfiles(out);
    ASSERT_TRUE(set.ok()) << set.error().message;
    ASSERT_EQ(set->profiles.size(), 3u);
    EXPECT_EQ(set->profiles[0].name, "A");
    EXPECT_EQ(set->profiles[0].mapping, "map3");
    EXPECT_EQ(set->profiles[0].freqKhz.at("big"), 1800000) << b.read(out);
    EXPECT_EQ(set->profiles[0].freqKhz.at("little"), 1400000) << b.read(out);
    EXPECT_DOUBLE_EQ(set->profiles[0].expectedFps, 18.0);
    for (const auto& p : set->profiles) EXPECT_LE(p.freqKhz.at("big"), 1800000) << p.name;
    const std::string text = b.read(out);
    EXPECT_NE(text.find("2 of them throttled and left out of the choice"), std::string::npos)
        << text;
    EXPECT_EQ(text.find("--allow-throttled"), std::string::npos) << text;

    const std::string r = b.read(report);
    EXPECT_NE(r.find("| throttled |"), std::string::npos) << r;  // the table's column
    // Listed under all points, marked, not on the front, not chosen.
    const std::string all = r.substr(r.find("## All"), r.find("## Pareto") - r.find("## All"));
    const size_t row = all.find("| map3   | 2.0 / 1.4 ");
    ASSERT_NE(row, std::string::npos) << r;
    const std::string line = all.substr(row, all.find('\n', row) - row);
    EXPECT_NE(line.find("|        | yes    |         | yes       |"), std::string::npos) << line;
    const size_t frontAt = r.find("## Pareto");
    const std::string front = r.substr(frontAt, r.find("## Chosen") - frontAt);
    EXPECT_EQ(front.find("| 2.0 / 1.4 "), std::string::npos) << front;
    EXPECT_NE(front.find("| 1.8 / 1.4 "), std::string::npos) << front;
    EXPECT_NE(r.find("## Throttled while measured (2 of 6)"), std::string::npos) << r;
    EXPECT_NE(r.find("- map3/big=2000/little=1400: big read back 1800 MHz at the lowest, "
                     "2000 MHz asked; hottest zone 85.0 C"),
              std::string::npos)
        << r;
    EXPECT_NE(r.find("With --allow-throttled the choice would be: A map3/big=2000/little=1400 "
                     "(throttled)"),
              std::string::npos)
        << r;
    EXPECT_NE(b.read(log).find("not chosen as a profile"), std::string::npos) << b.read(log);
    EXPECT_NE(b.read(plot).find("throttled (left out)"), std::string::npos);

    // Allowed explicitly: the throttled point is A again, and the header's
    // command says so.
    ASSERT_EQ(runAnalyze(config, results, out, plot, report, log, true), 0) << b.read(log);
    auto allowed = slamd::loadProfiles(out);
    ASSERT_TRUE(allowed.ok()) << allowed.error().message;
    EXPECT_EQ(allowed->profiles[0].freqKhz.at("big"), 2000000);
    EXPECT_EQ(allowed->profiles[0].freqKhz.at("little"), 1400000);
    const std::string allowedText = b.read(out);
    EXPECT_NE(allowedText.find("--results " + results + " --allow-throttled --out " + out),
              std::string::npos)
        << allowedText;
    EXPECT_NE(allowedText.find("allowed in the choice by --allow-throttled"), std::string::npos);
}

}  // namespace
}  // namespace dse
