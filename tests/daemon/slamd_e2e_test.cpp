// slamd end to end: the real binary on a recorded (ASL) replay with the
// passthrough backend, a fake sysfs/cgroup tree and a test NOTIFY_SOCKET;
// slamctl for status, watch and a profile switch; SIGTERM.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <atomic>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "libcamera_source.h"
#include "slamd_process.h"
#include "sysfs_file.h"
#include "temp_dir.h"


namespace slamd {
namespace {

using nlohmann::json;
using test::TempDir;

constexpr int kFrames = 100;

void writeAslSequence(const TempDir& t) {
    t.write("seq/mav0/cam0/sensor.yaml",
            "sensor_type: camera\ncamera_model: pinhole\nintrinsics: [100, 100, 80, 60]\n"
            "resolution: [160, 120]\nrate_hz: 20\n"
            "T_BS:\n  cols: 4\n  rows: 4\n  data: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n");
    std::string csv = "#timestamp [ns],filename\n";
    std::filesystem::create_directories(t / "seq/mav0/cam0/data");
    for (int i = 0; i < kFrames; ++i) {
        const long long ns = 1403636579763555584LL + 50000000LL * i;
        const std::string name = std::to_string(ns) + ".png";
        cv::Mat img(120, 160, CV_8UC1, cv::Scalar(static_cast<double>(i)));
        cv::imwrite(t / ("seq/mav0/cam0/data/" + name), img);
        csv += std::to_string(ns) + "," + name + "\n";
    }
    t.write("seq/mav0/cam0/data.csv", csv);
}

void writeFakeSysfs(const TempDir& t) {
    for (const char* p : {"policy0", "policy1"}) {
        const std::string d = std::string("sys/devices/system/cpu/cpufreq/") + p + "/";
        t.write(d + "scaling_available_governors", "ondemand userspace\n");
        t.write(d + "scaling_governor", "ondemand\n");
        t.write(d + "scaling_setspeed", "<unsupported>\n");
        t.write(d + "scaling_cur_freq", "1000000\n");
    }
    t.write("cgroup/slam/cpuset.cpus", "0-1\n");
}

std::string writeConfig(const TempDir& t) {
    t.write("profiles.yaml",
            "version: 1\nplatform:\n  name: test-2core\n  clusters:\n"
            "    big: {cpus: [1], cpufreq_policy: policy1}\n"
            "    little: {cpus: [0], cpufreq_policy: policy0}\n"
            "profiles:\n"
            "  - {name: A, mapping: mapa, freq_khz: {big: 1800000, little: 1000000}, expected_fps: 17.24, expected_power_w: 11.70}\n"
            "  - {name: C, mapping: mapc, freq_khz: {big: 1600000, little: 800000}, expected_fps: 15.60, expected_power_w: 9.57}\n");
    // Both CPUs of a 2-core CI machine; fold keeps it valid on one core.
    t.write("kpn/mapa.yaml", "processes:\n  - {name: LI, type: load_images, cores: [0]}\n");
    t.write("kpn/mapc.yaml", "processes:\n  - {name: LI, type: load_images, cores: [1]}\n");
    return t.write("slamd.conf",
                   "[daemon]\nbackend = null\nstate_dir = " + (t / "state") +
                       "\ntick_ms = 100\nexit_at_end = false\n"
                       "[capture]\nsource = replay\n[replay]\npath = " + (t / "seq") + "\nrate = 1\n"
                       "[profiles]\nfile = " + (t / "profiles.yaml") + "\nkpn_dir = " + (t / "kpn") +
                       "\ninitial = A\nfold_cpus = true\n"
                       "[governor]\nrequired_flight_time_s = 60\n"
                       "[policy]\nsysfs_root = " + (t / "sys") + "\ncgroup_root = " + (t / "cgroup") +
                       "\ncgroup_path = /slam\n"
                       "[control]\nsocket = " + (t / "slamd.sock") + "\n");
}

using test::CtlRun;
using test::NotifySocket;
using test::slamctl;
using test::spawnSlamd;
using test::waitExit;

// Cpus_allowed_list of the thread named `name` in process `pid`.
std::string threadCpus(pid_t pid, const std::string& name) {
    const std::string base = "/proc/" + std::to_string(pid) + "/task";
    for (const auto& e : std::filesystem::directory_iterator(base)) {
        auto comm = readText(e.path().string() + "/comm");
        if (!comm || *comm != name) continue;
        std::ifstream in(e.path().string() + "/status");
        std::string line;
        while (std::getline(in, line))
            if (line.rfind("Cpus_allowed_list:", 0) == 0) return line.substr(line.find_first_not_of(" \t", 18));
    }
    return "?";
}

TEST(SlamdEndToEnd, ReplayStatusProfileSwitchWatchdogAndSigterm) {
    if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs two CPUs to see an affinity change";
    TempDir t;
    writeAslSequence(t);
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    NotifySocket notify(t / "notify.sock");
    const std::string sock = t / "slamd.sock";
    const pid_t pid = spawnSlamd({"--config", conf}, {"NOTIFY_SOCKET=" + (t / "notify.sock"), "WATCHDOG_USEC=400000"},
                                 t / "slamd.log");
    const test::ReapOnExit reap{pid};
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 20000)) << TempDir::read(t / "slamd.log");

    // Frames flow: wait until some are processed.
    json st = test::waitStatus(sock, 5.0, [](const json& s) {
        return s["frames"]["processed"].get<int>() >= 10 && s["fps"].get<double>() > 0;
    }, 50);
    ASSERT_FALSE(st.empty()) << TempDir::read(t / "slamd.log");
    EXPECT_GE(st["frames"]["processed"].get<int>(), 10);
    EXPECT_GT(st["fps"].get<double>(), 5.0);
    EXPECT_EQ(st["tracking"], "no-slam");
    EXPECT_EQ(st["profile"]["active"], "A");
    EXPECT_EQ(st["policy"]["cpuset"]["version"], "v2");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy1/scaling_setspeed"), "1800000");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy0/scaling_setspeed"), "1000000");
    EXPECT_EQ(threadCpus(pid, "passthrough"), "0");

    const CtlRun human = slamctl(sock, "status");
    EXPECT_EQ(human.rc, 0);
    EXPECT_NE(human.out.find("tracking:   no-slam"), std::string::npos) << human.out;
    EXPECT_NE(human.out.find(" fps, latency "), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("profile:    A (auto)"), std::string::npos) << human.out;

    const CtlRun watch = slamctl(sock, "watch --rate 10 --count 3");
    EXPECT_EQ(watch.rc, 0) << watch.out;
    EXPECT_EQ(std::count(watch.out.begin(), watch.out.end(), '\n'), 3) << watch.out;
    EXPECT_NE(watch.out.find("profile A (auto)"), std::string::npos) << watch.out;

    const CtlRun set = slamctl(sock, "profile set C");
    EXPECT_EQ(set.rc, 0) << set.out;
    EXPECT_NE(set.out.find("active: C (manual)"), std::string::npos) << set.out;
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy1/scaling_setspeed"), "1600000");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy0/scaling_setspeed"), "800000");
    EXPECT_EQ(*readText(t / "cgroup/slam/cpuset.cpus"), "1");
    EXPECT_EQ(threadCpus(pid, "passthrough"), "1");
    st = json::parse(slamctl(sock, "--json status").out)["result"];
    EXPECT_EQ(st["processes"][0]["cpus"], json::array({1}));
    EXPECT_TRUE(st["bottleneck"].is_null()) << st.dump(1);  // no network to judge
    EXPECT_NE(st["governor"]["reason"].get<std::string>().find("manual override"), std::string::npos);

    const CtlRun bad = slamctl(sock, "profile set Z");
    EXPECT_EQ(bad.rc, 1);
    EXPECT_NE(bad.out.find("no profile named 'Z'"), std::string::npos) << bad.out;

    const CtlRun ft = slamctl(sock, "flight-time 900");
    EXPECT_EQ(ft.rc, 0) << ft.out;
    EXPECT_NE(ft.out.find("required flight time: 900 s"), std::string::npos);
    const CtlRun map = slamctl(sock, "map save maps/mid.json");
    EXPECT_EQ(map.rc, 0) << map.out;
    EXPECT_NE(TempDir::read(t / "state/maps/mid.json").find("\"backend\": \"passthrough\""), std::string::npos);
    const CtlRun escape = slamctl(sock, "map save ../../etc/x");
    EXPECT_EQ(escape.rc, 1);
    EXPECT_NE(escape.out.find("'..' is not allowed"), std::string::npos) << escape.out;
    const CtlRun localise = slamctl(sock, "map localise");
    EXPECT_EQ(localise.rc, 1);
    EXPECT_NE(localise.out.find("the passthrough backend keeps no map"), std::string::npos) << localise.out;

    EXPECT_TRUE(notify.waitFor("WATCHDOG=1", 3000));
    EXPECT_GE(notify.count("STATUS="), 1);

    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    EXPECT_EQ(waitExit(pid, 20000), 0) << TempDir::read(t / "slamd.log");
    EXPECT_TRUE(notify.waitFor("STOPPING=1", 1000));
    const std::string traj = TempDir::read(t / "state/trajectory.txt");
    EXPECT_NE(traj.find("# passthrough backend: no SLAM ran"), std::string::npos);
    const auto lines = std::count(traj.begin(), traj.end(), '\n');
    EXPECT_GE(lines, 2 + 10);
    EXPECT_LE(lines, 2 + kFrames);
    EXPECT_NE(traj.find("1403636579.763555"), std::string::npos) << traj.substr(0, 200);  // first frame's stamp
    EXPECT_TRUE(std::filesystem::exists(t / "state/map.kmap"));
    EXPECT_FALSE(std::filesystem::exists(sock));  // socket removed on exit
}

TEST(SlamdEndToEnd, ReplayToTheEndExitsCleanlyAndProcessesEveryFrameWhenFast) {
    TempDir t;
    writeAslSequence(t);
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    const pid_t pid = spawnSlamd({"--config", conf, "--rate", "0", "--set", "daemon.exit_at_end=true"}, {},
                                 t / "slamd.log");
    const test::ReapOnExit reap{pid};
    EXPECT_EQ(waitExit(pid, 30000), 0) << TempDir::read(t / "slamd.log");
    const std::string traj = TempDir::read(t / "state/trajectory.txt");
    EXPECT_EQ(std::count(traj.begin(), traj.end(), '\n'), 2 + kFrames);
}

// A camera that is not there when slamd starts (a loose cable, udev still
// naming the node) is waited for: slamd becomes ready and says why in its
// status, and still stops cleanly.
TEST(SlamdEndToEnd, ACameraNotThereAtStartIsWaitedForAndStatusSaysWhy) {
    TempDir t;
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    const std::string sock = t / "slamd.sock";
    const std::string node = t / "no-camera";
    struct Case {
        std::string source, expect;
    } cases[] = {
        {"v4l2", "disconnected: " + node + ": cannot open: No such file or directory"},
        {"libcamera", "disconnected: libcamera: no camera found"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.source);
        if (c.source == "libcamera") {
            LibcameraSource probe(LibcameraConfig{});
            auto st = probe.start();
            if (st || !probe.absent()) {
                std::printf("[ SKIPPED  ] libcamera case: %s\n",
                            st ? "a camera is attached" : st.error().message.c_str());
                continue;
            }
        }
        const std::string log = t / (c.source + ".log");
        NotifySocket notify(t / (c.source + "-notify.sock"));
        const pid_t pid = spawnSlamd({"--config", conf, "--set", "capture.source=" + c.source, "--set",
                                      "v4l2.device=" + node, "--set", "v4l2.reopen_ms=50", "--set",
                                      "libcamera.reopen_ms=50"},
                                     {"NOTIFY_SOCKET=" + (t / (c.source + "-notify.sock"))}, log);
        const test::ReapOnExit reap{pid};
        ASSERT_TRUE(notify.waitFor("READY=1", 20000)) << TempDir::read(log);
        json st = test::waitStatus(sock, 5.0, [&](const json& s) { return s["capture"]["state"] == c.expect; });
        EXPECT_EQ(st["capture"]["state"], c.expect) << st.dump(1);
        EXPECT_EQ(st["frames"]["captured"], 0);
        EXPECT_EQ(st["capture"]["disconnects"], 0);  // waited for, never lost
        const CtlRun human = slamctl(sock, "status");
        EXPECT_NE(human.out.find("[" + c.expect + "]"), std::string::npos) << human.out;
        ASSERT_EQ(::kill(pid, SIGTERM), 0);
        EXPECT_EQ(waitExit(pid, 20000), 0) << TempDir::read(log);
        EXPECT_NE(TempDir::read(log).find("waiting for the camera, trying every 50 ms"), std::string::npos)
            << TempDir::read(log);
    }
}

TEST(SlamdEndToEnd, BadConfigurationFailsNamingFileAndKey) {
    TempDir t;
    const std::string conf = t.write("slamd.conf", "[governor]\nmin_dwell = 3\n");
    const pid_t pid = spawnSlamd({"--config", conf}, {}, t / "slamd.log");
    const test::ReapOnExit reap{pid};
    EXPECT_EQ(waitExit(pid, 10000), 2);
    EXPECT_NE(TempDir::read(t / "slamd.log").find(conf + ":2: key 'governor.min_dwell': unknown key"), std::string::npos)
        << TempDir::read(t / "slamd.log");
}

TEST(SlamdEndToEnd, RefusedSysfsWriteKeepsRunningOnTheLastGoodProfile) {
    if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs two CPUs";
    TempDir t;
    writeAslSequence(t);
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    // C's big frequency goes to policy1: make that attribute unwritable for
    // anyone, root included, by turning it into a directory after start.
    const pid_t pid = spawnSlamd({"--config", conf}, {}, t / "slamd.log");
    const test::ReapOnExit reap{pid};
    const std::string sock = t / "slamd.sock";
    for (int i = 0; i < 200 && !std::filesystem::exists(sock); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
    const std::string f = t / "sys/devices/system/cpu/cpufreq/policy1/scaling_setspeed";
    std::filesystem::remove(f);
    std::filesystem::create_directory(f);
    const CtlRun set = slamctl(sock, "profile set C");
    EXPECT_EQ(set.rc, 1);
    EXPECT_NE(set.out.find("policy1/scaling_setspeed: cannot open for writing"), std::string::npos) << set.out;
    EXPECT_NE(set.out.find("still on profile A"), std::string::npos) << set.out;
    const json st = json::parse(slamctl(sock, "--json status").out)["result"];
    EXPECT_EQ(st["profile"]["active"], "A");
    EXPECT_EQ(st["state"], "running");
    EXPECT_NE(st["policy"]["last_error"].get<std::string>().find("cannot open for writing"), std::string::npos);
    EXPECT_EQ(threadCpus(pid, "passthrough"), "0");  // pins restored to A's mapping
    ::kill(pid, SIGTERM);
    EXPECT_EQ(waitExit(pid, 20000), 0);
}

TEST(SlamdEndToEnd, CpufreqRefusedAtStartRunsWithoutItAndSaysSo) {
    TempDir t;
    writeAslSequence(t);
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    // A board whose big cluster has no cpufreq policy at all.
    std::filesystem::remove_all(t / "sys/devices/system/cpu/cpufreq/policy1");
    const pid_t pid = spawnSlamd({"--config", conf}, {}, t / "slamd.log");
    const test::ReapOnExit reap{pid};
    const std::string sock = t / "slamd.sock";
    const json st = test::waitStatus(sock, 5.0, [](const json& s) { return s["state"] == "running"; }, 25);
    ASSERT_EQ(st["state"], "running") << st.dump();
    EXPECT_EQ(st["profile"]["active"], "A");
    const std::string why = st["policy"]["cpufreq"]["error"];
    EXPECT_NE(why.find("policy1: no such cpufreq policy"), std::string::npos) << why;
    EXPECT_NE(slamctl(sock, "status").out.find("(not set: "), std::string::npos);
    // Profiles still switch (the mapping), and no frequency is written.
    const CtlRun set = slamctl(sock, "profile set C");
    EXPECT_EQ(set.rc, 0) << set.out;
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy0/scaling_setspeed"), "<unsupported>");
    ::kill(pid, SIGTERM);
    EXPECT_EQ(waitExit(pid, 20000), 0);
    const auto log = readText(t / "slamd.log");
    ASSERT_TRUE(log);
    EXPECT_NE(log->find("starting without frequency control"), std::string::npos) << *log;
}

TEST(SlamdEndToEnd, WatchdogOnlyWhileThePipelineMakesProgress) {
    TempDir t;
    writeAslSequence(t);
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    NotifySocket notify(t / "notify.sock");
    // Each frame takes 3 s in the backend: between two results nothing
    // progresses although a frame is outstanding, so WATCHDOG=1 is withheld.
    // The window starts right after the first result, with the next frame
    // outstanding: before READY the start's timing is the machine's (under
    // ThreadSanitizer the first frame was submitted seconds before it, and
    // before the first submission nothing is outstanding, so pings are due).
    const pid_t pid = spawnSlamd({"--config", conf, "--rate", "0", "--set", "daemon.passthrough_work_ms=3000"},
                                 {"NOTIFY_SOCKET=" + (t / "notify.sock"), "WATCHDOG_USEC=200000"}, t / "slamd.log");
    const test::ReapOnExit reap{pid};
    ASSERT_TRUE(notify.waitFor("READY=1", 20000)) << TempDir::read(t / "slamd.log");
    const std::string sock = t / "slamd.sock";
    const json st = test::waitStatus(sock, 8.0, [](const json& s) {
        const int processed = s["frames"]["processed"].get<int>();
        return processed >= 1 && s["frames"]["submitted"].get<int>() > processed;
    }, 10);
    ASSERT_EQ(st["frames"]["processed"].get<int>(), 1) << st.dump();
    ASSERT_GT(st["frames"]["submitted"].get<int>(), 1) << st.dump();
    // The ping for that result may still be on its way.
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    const auto before = notify.count("WATCHDOG=1");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    EXPECT_EQ(notify.count("WATCHDOG=1"), before);
    // Then the first frame comes out, and the pings resume.
    bool resumed = false;
    for (int waited = 0; waited < 6000 && !resumed; waited += 20) {
        resumed = notify.count("WATCHDOG=1") > before;
        if (!resumed) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_TRUE(resumed);
    ::kill(pid, SIGTERM);
    EXPECT_EQ(waitExit(pid, 20000), 0);
}

TEST(SlamdEndToEnd, SighupReloadsTheGovernorSettingsAndTheAutosavePeriod) {
    TempDir t;
    writeAslSequence(t);
    writeFakeSysfs(t);
    const std::string conf = writeConfig(t);
    NotifySocket notify(t / "notify.sock");
    const pid_t pid = spawnSlamd({"--config", conf}, {"NOTIFY_SOCKET=" + (t / "notify.sock")}, t / "slamd.log");
    const test::ReapOnExit reap{pid};
    ASSERT_TRUE(notify.waitFor("READY=1", 20000)) << TempDir::read(t / "slamd.log");
    const std::string sock = t / "slamd.sock";
    EXPECT_EQ(json::parse(slamctl(sock, "--json flight-time").out)["result"]["required_flight_time_s"], 60.0);
    EXPECT_EQ(test::waitStatus(sock, 1.0, [](const json&) { return true; })["map"]["autosave"]["period_s"], 60.0);
    std::string text = TempDir::read(conf);
    text.replace(text.find("required_flight_time_s = 60"), 27, "required_flight_time_s = 300");
    text.replace(text.find("[daemon]\n"), 9, "[daemon]\nautosave_s = 5\n");
    t.write("slamd.conf", text);
    ASSERT_EQ(::kill(pid, SIGHUP), 0);
    EXPECT_TRUE(notify.waitFor("RELOADING=1", 5000));
    double ft = 0;
    for (int i = 0; i < 100 && ft != 300.0; ++i) {
        ft = json::parse(slamctl(sock, "--json flight-time").out)["result"]["required_flight_time_s"];
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_EQ(ft, 300.0);
    EXPECT_EQ(test::waitStatus(sock, 1.0, [](const json&) { return true; })["map"]["autosave"]["period_s"], 5.0);
    // A broken file on SIGHUP is refused; the daemon keeps running.
    t.write("slamd.conf", text + "[governor]\nbogus = 1\n");
    ASSERT_EQ(::kill(pid, SIGHUP), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(slamctl(sock, "status").rc, 0);
    ::kill(pid, SIGTERM);
    EXPECT_EQ(waitExit(pid, 20000), 0);
    EXPECT_NE(TempDir::read(t / "slamd.log").find("reload refused, keeping the running configuration"),
              std::string::npos);
}

}  // namespace
}  // namespace slamd
