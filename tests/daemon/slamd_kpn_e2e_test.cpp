// slamd end to end with the real SLAM backend (backend = kpn): the binary on
// the built-in synthetic replay synthetic:room_short, unpaced (every frame
// tracked, none dropped), the paper's map3 placement folded onto this
// machine's CPUs, a fake sysfs/cgroup tree and a test NOTIFY_SOCKET.
// slamctl status / watch / profile set; the switch to C must move the SLAM
// network's threads (checked in /proc) and the fake cpufreq files; SIGTERM
// writes a trajectory of real poses whose ATE against the synthetic ground
// truth is a few millimetres.
//
// Then the refused cgroup cpuset at start: slamd keeps running without it,
// says so in status, and profile switches still work.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "slam/io/ate.h"
#include "slam/io/sequence.h"
#include "slam/io/tum_trajectory.h"
#include "slamd_process.h"
#include "sysfs_file.h"
#include "temp_dir.h"

namespace slamd {
namespace {

using nlohmann::json;
using test::CtlRun;
using test::NotifySocket;
using test::slamctl;
using test::spawnSlamd;
using test::taskCpus;
using test::TempDir;
using test::waitStatus;
using test::waitExit;

constexpr const char* kSequence = "synthetic:room_short";

// The paper's map3 (config/kpn/map3.yaml, cores of the 8-core XU4) and the
// same network with every core moved by one: on any machine with two or more
// CPUs, folding gives every process another CPU than in map3.
const std::map<std::string, std::vector<int>> kMap3 = {{"LI", {4}}, {"T#0", {5}}, {"T#1", {0}}, {"T#2", {2}},
                                                       {"LM#0", {6}}, {"LM#1", {1}}, {"LM#2", {3}}, {"LC", {7}}};
const std::map<std::string, std::vector<int>> kMap3Rotated = {{"LI", {5}},   {"T#0", {6}},  {"T#1", {1}},
                                                              {"T#2", {3}},  {"LM#0", {7}}, {"LM#1", {2}},
                                                              {"LM#2", {4}}, {"LC", {0}}};

std::string topologyYaml(const std::map<std::string, std::vector<int>>& m) {
    auto c = [&](const std::string& p) { return std::to_string(m.at(p).front()); };
    return "policy: strict\ndefaults: {capacity: 8, wait: blocking}\nprocesses:\n"
           "  - {name: LI, type: load_images, cores: [" + c("LI") + "]}\n"
           "  - {name: T, type: tracking, replicas: 3, cores: [[" + c("T#0") + "], [" + c("T#1") + "], [" + c("T#2") + "]]}\n"
           "  - {name: LM, type: local_mapping, replicas: 3, cores: [[" + c("LM#0") + "], [" + c("LM#1") + "], [" + c("LM#2") + "]]}\n"
           "  - {name: LC, type: loop_closing, cores: [" + c("LC") + "]}\n"
           "channels:\n  - {from: LI.out, to: T.in, capacity: 4}\n  - {from: T.out, to: LM.in}\n"
           "  - {from: LM.out, to: LC.in}\n";
}

std::vector<int> allowedCpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) == 0)
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

// profiles.fold_cpus: CPU c runs on allowed[c mod n] (slamd inherits our affinity).
std::map<std::string, int> folded(const std::map<std::string, std::vector<int>>& m) {
    const std::vector<int> allowed = allowedCpus();
    std::map<std::string, int> out;
    for (const auto& [p, cores] : m) out[p] = allowed[static_cast<std::size_t>(cores.front()) % allowed.size()];
    return out;
}

void writeFakeTree(const TempDir& t) {
    for (const char* p : {"policy0", "policy4"}) {
        const std::string d = std::string("sys/devices/system/cpu/cpufreq/") + p + "/";
        t.write(d + "scaling_available_governors", "ondemand userspace\n");
        t.write(d + "scaling_governor", "ondemand\n");
        t.write(d + "scaling_setspeed", "<unsupported>\n");
        t.write(d + "scaling_cur_freq", "1000000\n");
    }
    t.write("cgroup/slam/cpuset.cpus", formatCpuList(allowedCpus()) + "\n");
}

// The XU4 profiles (config/profiles/xu4.yaml) with C on the rotated placement.
std::string writeConfig(const TempDir& t) {
    t.write("profiles.yaml",
            "version: 1\nplatform:\n  name: odroid-xu4\n  clusters:\n"
            "    big: {cpus: [4, 5, 6, 7], cpufreq_policy: policy4}\n"
            "    little: {cpus: [0, 1, 2, 3], cpufreq_policy: policy0}\n"
            "profiles:\n"
            "  - {name: A, mapping: map3, freq_khz: {big: 1800000, little: 1000000}, expected_fps: 17.24, expected_power_w: 11.70}\n"
            "  - {name: C, mapping: map3r, freq_khz: {big: 1600000, little: 800000}, expected_fps: 15.60, expected_power_w: 9.57}\n");
    t.write("kpn/map3.yaml", topologyYaml(kMap3));
    t.write("kpn/map3r.yaml", topologyYaml(kMap3Rotated));
    return t.write("slamd.conf",
                   "[daemon]\nbackend = kpn\nstate_dir = " + (t / "state") +
                       "\ntick_ms = 100\nexit_at_end = false\n"
                       "[capture]\nsource = replay\n[replay]\npath = " + kSequence + "\nrate = 0\n"
                       "[profiles]\nfile = " + (t / "profiles.yaml") + "\nkpn_dir = " + (t / "kpn") +
                       "\ninitial = A\nfold_cpus = true\n"
                       "[governor]\nmode = manual\nrequired_flight_time_s = 60\n"
                       "[policy]\nsysfs_root = " + (t / "sys") + "\ncgroup_root = " + (t / "cgroup") +
                       "\ncgroup_path = /slam\n"
                       "[control]\nsocket = " + (t / "slamd.sock") + "\n");
}

json status(const std::string& sock) {
    const CtlRun r = slamctl(sock, "--json status");
    EXPECT_EQ(r.rc, 0) << r.out;
    return r.rc == 0 ? json::parse(r.out)["result"] : json::object();
}

// The network's processes as status reports them, name -> CPUs.
std::map<std::string, std::vector<int>> statusPins(const json& st) {
    std::map<std::string, std::vector<int>> out;
    for (const auto& p : st["processes"]) out[p["name"].get<std::string>()] = p["cpus"].get<std::vector<int>>();
    return out;
}

// Threads of slamd restricted to fewer than all allowed CPUs: the pinned
// ones (the main, capture and OpenCV threads keep the whole set).
std::map<int, std::string> pinnedTasks(pid_t pid) {
    const std::string all = formatCpuList(allowedCpus());
    std::map<int, std::string> out;
    for (const auto& [tid, cpus] : taskCpus(pid))
        if (cpus != all) out[tid] = cpus;
    return out;
}

std::multiset<std::string> values(const std::map<int, std::string>& m) {
    std::multiset<std::string> s;
    for (const auto& [k, v] : m) s.insert(v);
    return s;
}

// The kernel's pinned threads hold every expected affinity. OpenCV's TBB
// worker threads inherit the affinity of the thread that made TBB start
// them: when that was a pinned SLAM thread, a worker shows up pinned too
// (and is not re-pinned by a profile switch), so a few extra are allowed.
::testing::AssertionResult pinnedAsExpected(const std::multiset<std::string>& kernel,
                                            const std::multiset<std::string>& expected) {
    auto show = [](const std::multiset<std::string>& m) {
        std::string s;
        for (const auto& v : m) s += (s.empty() ? "" : " ") + v;
        return "{" + s + "}";
    };
    if (!std::includes(kernel.begin(), kernel.end(), expected.begin(), expected.end()) ||
        kernel.size() > expected.size() + 2)
        return ::testing::AssertionFailure() << "kernel " << show(kernel) << ", expected " << show(expected)
                                             << " (plus at most 2 OpenCV workers)";
    return ::testing::AssertionSuccess();
}

// The CPU lists the kernel should show for the processes status reports as
// pinned to fewer than all allowed CPUs (the named processes and, on more
// than two CPUs, the replicated groups' split/merge helpers).
std::multiset<std::string> expectedPinned(const std::map<std::string, std::vector<int>>& pins) {
    const std::string all = formatCpuList(allowedCpus());
    std::multiset<std::string> s;
    for (const auto& [p, cpus] : pins)
        if (!cpus.empty() && formatCpuList(cpus) != all) s.insert(formatCpuList(cpus));
    return s;
}

TEST(SlamdKpnEndToEnd, SyntheticReplayTracksSwitchesProfileRepinsThreadsAndWritesAnAccurateTrajectory) {
    if (allowedCpus().size() < 2) GTEST_SKIP() << "needs two CPUs to see an affinity change";
    const auto t0 = std::chrono::steady_clock::now();
    TempDir t;
    writeFakeTree(t);
    const std::string conf = writeConfig(t);
    NotifySocket notify(t / "notify.sock");
    const std::string sock = t / "slamd.sock";
    const pid_t pid = spawnSlamd({"--config", conf}, {"NOTIFY_SOCKET=" + (t / "notify.sock"), "WATCHDOG_USEC=2000000"},
                                 t / "slamd.log");
    const test::ReapOnExit reap{pid};
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 30000)) << TempDir::read(t / "slamd.log");

    // Initialised (frame ~21 of room_short) and tracking.
    json st = waitStatus(sock, 40.0, [](const json& s) {
        return s["tracking"] == "tracking" && s["frames"]["processed"].get<int>() >= 30 && s["fps"].get<double>() > 0;
    });
    ASSERT_EQ(st["tracking"], "tracking") << st.dump(1) << TempDir::read(t / "slamd.log");
    EXPECT_EQ(st["backend"], "kpn-slam");
    EXPECT_EQ(st["state"], "running");
    EXPECT_GT(st["fps"].get<double>(), 0.0);
    EXPECT_GT(st["latency_ms"].get<double>(), 0.0);
    EXPECT_EQ(st["frames"]["dropped"], 0);  // unpaced replay: nothing dropped
    ASSERT_TRUE(st["pose"].is_object()) << st.dump(1);
    EXPECT_EQ(st["pose"]["frame"], "Twc");
    // The pose says which frame it is and when that frame was captured (the
    // replay's 20 Hz clock), for an estimator that fuses it.
    const auto poseFrame = st["pose"]["frame_id"].get<int64_t>();
    EXPECT_LT(poseFrame, st["frames"]["processed"].get<int64_t>());
    EXPECT_GE(poseFrame, 20);
    EXPECT_NEAR(st["pose"]["timestamp"].get<double>() - 0.05 * static_cast<double>(poseFrame),
                st["capture"]["last_timestamp"].get<double>() -
                    0.05 * static_cast<double>(st["frames"]["captured"].get<int64_t>() - 1),
                1e-6)
        << st.dump(1);
    EXPECT_EQ(st["pose"]["reset_counter"], 0);
    EXPECT_EQ(st["pose"]["current"], true);  // tracking: the latest frame's pose
    EXPECT_EQ(st["profile"]["active"], "A");
    EXPECT_EQ(st["mapping"], "map3");
    // The map as of the last processed frame; this run started with none.
    EXPECT_GE(st["map"]["keyframes"].get<int>(), 2) << st["map"].dump();
    EXPECT_GT(st["map"]["points"].get<int>(), 100) << st["map"].dump();
    EXPECT_TRUE(st["map"]["loaded_from"].is_null()) << st["map"].dump();
    ASSERT_TRUE(st["bottleneck"].is_object()) << st.dump(1);
    EXPECT_FALSE(st["bottleneck"]["reason"].get<std::string>().empty());
    EXPECT_GT(st["bottleneck"]["window_s"].get<double>(), 0.0);
    EXPECT_LE(st["bottleneck"]["window_s"].get<double>(), 11.0);
    for (const auto& p : st["processes"]) {
        if (p["name"] == "T#0") {
            ASSERT_EQ(p["waits"].size(), 2u) << p.dump();
            EXPECT_EQ(p["waits"][0]["producer"], "LM");
        }
        // This topology leaves serial work on each replica's own cores.
        EXPECT_EQ(p["serial_scopes"], 0) << p.dump();
        EXPECT_EQ(p["serial_moved"], 0) << p.dump();
    }
    EXPECT_EQ(st["policy"]["cpuset"]["version"], "v2");
    EXPECT_EQ(st["policy"]["cpuset"]["error"], "");
    EXPECT_EQ(st["policy"]["last_error"], "");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "1800000");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy0/scaling_setspeed"), "1000000");
    // The fake cgroup holds the union of map3's folded CPUs.
    std::set<int> unionA;
    for (const auto& [p, c] : folded(kMap3)) unionA.insert(c);
    EXPECT_EQ(*readText(t / "cgroup/slam/cpuset.cpus"), formatCpuList({unionA.begin(), unionA.end()}));

    // Placement: status names each process with its folded map3 CPU, and the
    // kernel shows exactly those affinities on slamd's pinned threads.
    const auto foldA = folded(kMap3), foldC = folded(kMap3Rotated);
    auto pins = statusPins(st);
    for (const auto& [p, cpu] : foldA) EXPECT_EQ(pins[p], std::vector<int>{cpu}) << p;
    const std::map<int, std::string> beforeSwitch = pinnedTasks(pid);
    EXPECT_TRUE(pinnedAsExpected(values(beforeSwitch), expectedPinned(pins)));

    const CtlRun human = slamctl(sock, "status");
    EXPECT_EQ(human.rc, 0) << human.out;
    EXPECT_NE(human.out.find("(backend kpn-slam,"), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("tracking:   tracking"), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("\nmap:        "), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("pose Twc:   t = ("), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("profile:    A (manual), mapping map3"), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("\nprocesses:\n  LI "), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("\n  LM#2 "), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("% of "), std::string::npos) << human.out;
    EXPECT_NE(human.out.find("\nbottleneck: "), std::string::npos) << human.out;
    EXPECT_NE(human.out.find(" s - "), std::string::npos) << human.out;

    // Frames keep coming while we watch.
    const int before = status(sock)["frames"]["processed"].get<int>();
    const CtlRun watch = slamctl(sock, "watch --rate 2 --count 3");
    EXPECT_EQ(watch.rc, 0) << watch.out;
    std::istringstream lines(watch.out);
    std::string line;
    std::vector<int> watched;
    while (std::getline(lines, line)) {
        EXPECT_EQ(line.rfind("tracking  ", 0), 0u) << line;
        EXPECT_NE(line.find(" fps  "), std::string::npos) << line;
        EXPECT_NE(line.find("profile A (manual)"), std::string::npos) << line;
        const auto f = line.find("frames ");
        if (f != std::string::npos) watched.push_back(std::stoi(line.substr(f + 7)));
    }
    ASSERT_EQ(watched.size(), 3u) << watch.out;
    EXPECT_TRUE(std::is_sorted(watched.begin(), watched.end())) << watch.out;
    EXPECT_GE(watched.front(), before);
    EXPECT_GT(status(sock)["frames"]["processed"].get<int>(), before);

    // The pose stream: every frame from now on, in order, each once, with
    // its capture time (the replay's 20 Hz clock), as a TUM trajectory.
    const CtlRun poses = slamctl(sock, "--json poses --count 12");
    ASSERT_EQ(poses.rc, 0) << poses.out;
    std::istringstream events(poses.out);
    std::vector<json> stream;
    while (std::getline(events, line)) stream.push_back(json::parse(line));
    ASSERT_EQ(stream.size(), 12u) << poses.out;
    for (size_t i = 0; i < stream.size(); ++i) {
        const json& e = stream[i];
        EXPECT_EQ(e["event"], "pose");
        EXPECT_EQ(e["seq"], i + 1);
        EXPECT_EQ(e["result"]["tracking"], "tracking") << e.dump();
        EXPECT_TRUE(e["result"]["pose"].is_object()) << e.dump();
        if (i > 0) {
            const json& prev = stream[i - 1]["result"];
            EXPECT_EQ(e["result"]["frame_id"].get<int64_t>(), prev["frame_id"].get<int64_t>() + 1) << e.dump();
            EXPECT_NEAR(e["result"]["timestamp"].get<double>() - prev["timestamp"].get<double>(), 0.05, 1e-6);
        }
    }
    const CtlRun tum = slamctl(sock, "poses --count 3");
    ASSERT_EQ(tum.rc, 0) << tum.out;
    std::istringstream tumLines(tum.out);
    int tumCount = 0;
    while (std::getline(tumLines, line)) {
        std::istringstream fields(line);
        double v[8];
        for (double& x : v) fields >> x;
        EXPECT_TRUE(fields && fields.eof()) << "not a TUM line: " << line;
        ++tumCount;
    }
    EXPECT_EQ(tumCount, 3) << tum.out;

    // Profile C: other frequencies, and every network thread moves.
    const CtlRun set = slamctl(sock, "profile set C");
    EXPECT_EQ(set.rc, 0) << set.out;
    EXPECT_NE(set.out.find("active: C (manual)"), std::string::npos) << set.out;
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "1600000");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy0/scaling_setspeed"), "800000");
    st = status(sock);
    EXPECT_EQ(st["profile"]["active"], "C");
    EXPECT_EQ(st["mapping"], "map3r");
    EXPECT_EQ(st["tracking"], "tracking");
    EXPECT_EQ(st["policy"]["last_error"], "");
    pins = statusPins(st);
    for (const auto& [p, cpu] : foldC) EXPECT_EQ(pins[p], std::vector<int>{cpu}) << p;
    const std::map<int, std::string> afterSwitch = pinnedTasks(pid);
    EXPECT_TRUE(pinnedAsExpected(values(afterSwitch), expectedPinned(pins)));
    // Same topology: the live threads were re-pinned, not replaced.
    int moved = 0;
    for (const auto& [tid, cpus] : beforeSwitch) {
        auto it = afterSwitch.find(tid);
        if (it != afterSwitch.end() && it->second != cpus) ++moved;
    }
    EXPECT_GE(moved, static_cast<int>(foldA.size()));  // at least the eight named processes

    EXPECT_TRUE(notify.waitFor("WATCHDOG=1", 5000));

    // Track on C for a while, then stop: every accepted frame is drained.
    st = waitStatus(sock, 40.0, [](const json& s) { return s["frames"]["processed"].get<int>() >= 90; });
    EXPECT_GE(st["frames"]["processed"].get<int>(), 90) << st.dump(1);
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    EXPECT_EQ(waitExit(pid, 60000), 0) << TempDir::read(t / "slamd.log");
    EXPECT_TRUE(notify.waitFor("STOPPING=1", 1000));
    EXPECT_FALSE(std::filesystem::exists(sock));

    const std::string text = TempDir::read(t / "state/trajectory.txt");
    EXPECT_EQ(text.find("passthrough"), std::string::npos) << text.substr(0, 200);
    auto est = slam::readTumTrajectory(t / "state/trajectory.txt");
    ASSERT_TRUE(est) << est.error().message;
    EXPECT_GE(est->size(), 60u);  // >= 90 processed, initialised at frame ~21
    auto seq = slam::openSequence(kSequence);
    ASSERT_TRUE(seq);
    ASSERT_TRUE((*seq)->groundTruth());
    auto ate = slam::computeAte(*est, *(*seq)->groundTruth(), slam::AteOptions{});
    ASSERT_TRUE(ate) << ate.error().message;
    EXPECT_EQ(ate->matched, est->size());  // stamps are the sequence's
    // Measured: RMSE 4-5 mm over the first 90-200 frames (6-7 m of path).
    EXPECT_LT(ate->rmse, 0.03) << "ATE RMSE " << ate->rmse << " m over " << ate->matched << " poses";
    std::printf("[ measured ] %zu poses, ATE RMSE %.4f m (max %.4f m), %.1f s\n", ate->matched, ate->rmse, ate->max,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_TRUE(std::filesystem::exists(t / "state/map.kmap"));
}

TEST(SlamdKpnEndToEnd, RefusedCgroupCpusetAtStartKeepsRunningWithoutItAndSaysSo) {
    if (allowedCpus().size() < 2) GTEST_SKIP() << "needs two CPUs to see an affinity change";
    TempDir t;
    writeFakeTree(t);
    const std::string conf = writeConfig(t);
    // A directory where cpuset.cpus should be: the open for writing fails for
    // everyone, root included (a 0444 file would not stop root).
    std::filesystem::remove(t / "cgroup/slam/cpuset.cpus");
    std::filesystem::create_directory(t / "cgroup/slam/cpuset.cpus");
    NotifySocket notify(t / "notify.sock");
    const std::string sock = t / "slamd.sock";
    const pid_t pid = spawnSlamd({"--config", conf, "--set", "profiles.initial=C"},
                                 {"NOTIFY_SOCKET=" + (t / "notify.sock")}, t / "slamd.log");
    const test::ReapOnExit reap{pid};
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 30000)) << TempDir::read(t / "slamd.log");

    json st = waitStatus(sock, 40.0, [](const json& s) { return s["frames"]["processed"].get<int>() >= 1; });
    EXPECT_EQ(st["state"], "running");
    EXPECT_EQ(st["profile"]["active"], "C");
    EXPECT_GE(st["frames"]["processed"].get<int>(), 1);
    EXPECT_NE(st["policy"]["cpuset"]["error"].get<std::string>().find("cpuset.cpus: cannot open for writing"),
              std::string::npos)
        << st["policy"].dump(1);
    EXPECT_NE(st["policy"]["last_error"].get<std::string>().find("cannot open for writing"), std::string::npos);
    // Everything after the cpuset was applied: frequencies and pins.
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "1600000");
    for (const auto& [p, cpu] : folded(kMap3Rotated)) EXPECT_EQ(statusPins(st)[p], std::vector<int>{cpu}) << p;
    EXPECT_TRUE(pinnedAsExpected(values(pinnedTasks(pid)), expectedPinned(statusPins(st))));
    const CtlRun human = slamctl(sock, "status");
    EXPECT_NE(human.out.find("cpuset:     not used: "), std::string::npos) << human.out;

    // Switching works without the cpuset, and the reason stays visible.
    const CtlRun set = slamctl(sock, "profile set A");
    EXPECT_EQ(set.rc, 0) << set.out;
    st = status(sock);
    EXPECT_EQ(st["profile"]["active"], "A");
    EXPECT_EQ(st["policy"]["last_error"], "");
    EXPECT_NE(st["policy"]["cpuset"]["error"].get<std::string>(), "");
    EXPECT_EQ(*readText(t / "sys/devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "1800000");
    for (const auto& [p, cpu] : folded(kMap3)) EXPECT_EQ(statusPins(st)[p], std::vector<int>{cpu}) << p;
    EXPECT_TRUE(pinnedAsExpected(values(pinnedTasks(pid)), expectedPinned(statusPins(st))));

    ::kill(pid, SIGTERM);
    EXPECT_EQ(waitExit(pid, 60000), 0) << TempDir::read(t / "slamd.log");
    EXPECT_NE(TempDir::read(t / "slamd.log").find("starting without the cgroup cpuset"), std::string::npos);
}

// A first flight: the whole replay as fast as possible, then its stop, which
// leaves the map in t/state/map.kmap.
// The frames that reached SLAM, from the stop's summary ("run: ... N processed").
int processedInRun(const std::string& log) {
    const size_t at = log.find(" processed, ");
    if (at == std::string::npos) return -1;
    const size_t from = log.rfind(", ", at);
    return from == std::string::npos ? -1 : std::stoi(log.substr(from + 2, at - from - 2));
}

void mapTheRoom(const TempDir& t, const std::string& conf) {
    const pid_t pid = spawnSlamd({"--config", conf, "--set", "daemon.exit_at_end=true"}, {}, t / "first.log");
    ASSERT_GT(pid, 0);
    ASSERT_EQ(waitExit(pid, 120000), 0) << TempDir::read(t / "first.log");
    ASSERT_TRUE(std::filesystem::exists(t / "state/map.kmap")) << TempDir::read(t / "first.log");
}

// daemon.load_map: a second flight over the room starts in the map the first
// one saved at its stop. It tracks from its first frames (an empty map needs
// about 20 to initialise), status names the map it loaded, and its poses are
// in the first run's coordinates: the two trajectories agree without any
// alignment. Its own stop saves the map again, with what it added.
TEST(SlamdKpnEndToEnd, ASecondRunStartsInTheSavedMapAndContinuesItsCoordinates) {
    TempDir t;
    writeFakeTree(t);
    const std::string conf = writeConfig(t);
    const std::string sock = t / "slamd.sock";
    ASSERT_NO_FATAL_FAILURE(mapTheRoom(t, conf));
    auto first = slam::readTumTrajectory(t / "state/trajectory.txt");
    ASSERT_TRUE(first) << first.error().message;
    const auto savedSize = std::filesystem::file_size(t / "state/map.kmap");

    // The second, paced at the camera's rate, so that status sees its first frames.
    NotifySocket notify(t / "notify.sock");
    const pid_t pid = spawnSlamd({"--config", conf, "--set", "daemon.load_map=map.kmap", "--set", "replay.rate=1", "--set",
                      "daemon.exit_at_end=true"},
                     {"NOTIFY_SOCKET=" + (t / "notify.sock")}, t / "second.log");
    const test::ReapOnExit reap{pid};
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 30000)) << TempDir::read(t / "second.log");
    const json st = waitStatus(sock, 20.0, [](const json& s) { return s["frames"]["processed"].get<int>() >= 3; });
    ASSERT_FALSE(st.empty()) << TempDir::read(t / "second.log");
    EXPECT_LT(st["frames"]["processed"].get<int>(), 15) << st.dump(1);
    EXPECT_EQ(st["tracking"], "tracking") << st.dump(1) << TempDir::read(t / "second.log");
    EXPECT_EQ(st["map"]["loaded_from"], t / "state/map.kmap") << st["map"].dump();
    EXPECT_GT(st["map"]["loaded_keyframes"].get<int>(), 10) << st["map"].dump();
    EXPECT_GT(st["map"]["loaded_points"].get<int>(), 500) << st["map"].dump();
    EXPECT_GE(st["map"]["keyframes"].get<int>(), st["map"]["loaded_keyframes"].get<int>()) << st["map"].dump();
    const CtlRun human = slamctl(sock, "status");
    EXPECT_NE(human.out.find(" points (started in " + (t / "state/map.kmap") + ": "), std::string::npos) << human.out;
    ASSERT_EQ(waitExit(pid, 120000), 0) << TempDir::read(t / "second.log");
    EXPECT_NE(TempDir::read(t / "second.log").find("tracking relocalises in it"), std::string::npos);

    auto second = slam::readTumTrajectory(t / "state/trajectory.txt");
    ASSERT_TRUE(second) << second.error().message;
    std::map<long long, Eigen::Vector3d> before;
    for (const auto& p : *first) before[std::llround(p.timestamp * 1e3)] = p.Twc.translation();
    double worst = 0, span = 0;
    size_t common = 0;
    for (const auto& p : *second) {
        span = std::max(span, (p.Twc.translation() - second->front().Twc.translation()).norm());
        auto it = before.find(std::llround(p.timestamp * 1e3));
        if (it == before.end()) continue;
        worst = std::max(worst, (p.Twc.translation() - it->second).norm());
        ++common;
    }
    EXPECT_GT(common, 100u) << first->size() << " and " << second->size() << " poses";
    EXPECT_GT(span, 0.0);
    EXPECT_LT(worst, 0.02 * span) << "largest difference " << worst << " over a path span of " << span;
    auto seq = slam::openSequence(kSequence);
    ASSERT_TRUE(seq);
    auto ate = slam::computeAte(*second, *(*seq)->groundTruth(), slam::AteOptions{});
    ASSERT_TRUE(ate) << ate.error().message;
    EXPECT_LT(ate->rmse, 0.03);
    std::printf("[ measured ] first run %zu poses, second %zu (%zu common, largest difference %.4f over a span of "
                "%.3f, map units), second's ATE RMSE %.4f m; map %ju -> %ju bytes\n",
                first->size(), second->size(), common, worst, span, ate->rmse, static_cast<uintmax_t>(savedSize),
                static_cast<uintmax_t>(std::filesystem::file_size(t / "state/map.kmap")));
}

// daemon.autosave_s: a power cut (here SIGKILL, which gives slamd no chance
// to write anything) in the middle of a flight keeps the map and the
// trajectory of the last save, and the map is one a new run starts in.
TEST(SlamdKpnEndToEnd, APowerCutMidFlightKeepsTheLastAutosavedMapAndTrajectory) {
    TempDir t;
    writeFakeTree(t);
    const std::string conf = writeConfig(t);
    const std::string sock = t / "slamd.sock";
    NotifySocket notify(t / "notify.sock");
    const pid_t pid = spawnSlamd({"--config", conf, "--set", "daemon.autosave_s=1", "--set", "replay.rate=1"},
                                 {"NOTIFY_SOCKET=" + (t / "notify.sock")}, t / "cut.log");
    test::ReapOnExit reap{pid};
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 30000)) << TempDir::read(t / "cut.log");
    // Two good saves after the map has keyframes, while frames still arrive.
    const json st = waitStatus(sock, 60.0, [](const json& s) {
        return s["map"]["keyframes"].is_number() && s["map"]["keyframes"].get<int>() >= 5 &&
               s["map"]["autosave"]["saves"].get<int>() >= 2 && s["map"]["autosave"]["last_s_ago"].is_number();
    });
    ASSERT_FALSE(st.empty());
    const json a = st["map"]["autosave"];
    EXPECT_EQ(a["period_s"], 1.0) << a.dump();
    EXPECT_EQ(a["failures"], 0) << a.dump();
    EXPECT_TRUE(a["error"].is_null()) << a.dump();
    EXPECT_LT(st["frames"]["processed"].get<int>(), 190) << "the replay nearly ended before the cut";
    const CtlRun human = slamctl(sock, "status");
    EXPECT_NE(human.out.find("autosave:   every 1 s, last "), std::string::npos) << human.out;
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    EXPECT_EQ(waitExit(pid, 10000), 128 + SIGKILL);

    auto traj = slam::readTumTrajectory(t / "state/trajectory.txt");
    ASSERT_TRUE(traj) << traj.error().message;
    EXPECT_GT(traj->size(), 20u);
    EXPECT_LT(traj->size(), 200u);
    ASSERT_TRUE(std::filesystem::exists(t / "state/map.kmap"));
    // The saved map is whole: a new run starts in it and tracks from the start.
    const pid_t again = spawnSlamd({"--config", conf, "--set", "daemon.load_map=map.kmap", "--set",
                                    "daemon.exit_at_end=true"},
                                   {}, t / "again.log");
    const test::ReapOnExit reapAgain{again};
    ASSERT_EQ(waitExit(again, 120000), 0) << TempDir::read(t / "again.log");
    EXPECT_NE(TempDir::read(t / "again.log").find("tracking relocalises in it"), std::string::npos)
        << TempDir::read(t / "again.log");
    auto resumed = slam::readTumTrajectory(t / "state/trajectory.txt");
    ASSERT_TRUE(resumed) << resumed.error().message;
    EXPECT_GT(resumed->size(), 150u) << TempDir::read(t / "again.log");
    std::printf("[ measured ] cut after %d frames and %d autosaves (last took %.0f ms): trajectory of %zu poses "
                "and a map of %d+ keyframes kept; the run started in it tracked %zu of 200 frames\n",
                st["frames"]["processed"].get<int>(), a["saves"].get<int>(), a["last_ms"].get<double>(), traj->size(),
                st["map"]["keyframes"].get<int>(), resumed->size());
}

// daemon.map_mode = localise: a flight over a mapped site tracks in the map
// without extending it, status says so, autosaves leave the map file alone,
// and slamctl map build switches mapping back on while frames arrive.
TEST(SlamdKpnEndToEnd, LocaliseModeTracksInTheLoadedMapWithoutExtendingItUntilSwitchedToBuild) {
    TempDir t;
    writeFakeTree(t);
    const std::string conf = writeConfig(t);
    const std::string sock = t / "slamd.sock";
    ASSERT_NO_FATAL_FAILURE(mapTheRoom(t, conf));

    NotifySocket notify(t / "notify.sock");
    const std::string mapFile = t / "state/map.kmap";
    const auto mapBefore = std::filesystem::last_write_time(mapFile);
    const std::string mapBytes = TempDir::read(mapFile);
    const pid_t pid = spawnSlamd({"--config", conf, "--set", "daemon.load_map=map.kmap", "--set", "daemon.map_mode=localise",
                      "--set", "replay.rate=1", "--set", "daemon.exit_at_end=true", "--set", "daemon.autosave_s=1"},
                     {"NOTIFY_SOCKET=" + (t / "notify.sock")}, t / "second.log");
    const test::ReapOnExit reap{pid};
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 30000)) << TempDir::read(t / "second.log");
    // 3 s of the replay's 10 at the camera's rate.
    json st = waitStatus(sock, 20.0, [](const json& s) { return s["frames"]["processed"].get<int>() >= 60; });
    ASSERT_FALSE(st.empty()) << TempDir::read(t / "second.log");
    EXPECT_EQ(st["tracking"], "tracking") << st.dump(1);
    EXPECT_EQ(st["map"]["mode"], "localise") << st["map"].dump();
    EXPECT_EQ(st["map"]["keyframes"], st["map"]["loaded_keyframes"]) << st["map"].dump();
    EXPECT_EQ(st["map"]["points"], st["map"]["loaded_points"]) << st["map"].dump();
    EXPECT_EQ(st["map"]["max_keyframes"], 4000) << st["map"].dump();
    EXPECT_EQ(st["map"]["full"], false) << st["map"].dump();
    EXPECT_NE(slamctl(sock, "status").out.find(" points), localisation only"), std::string::npos);
    // Autosaves meanwhile wrote the trajectory but left the unchanged map,
    // which is the file it was loaded from, as it was.
    st = waitStatus(sock, 5.0, [](const json& s) { return s["map"]["autosave"]["map_unchanged"].get<int>() >= 1; });
    EXPECT_GE(st["map"]["autosave"]["map_unchanged"].get<int>(), 1) << st["map"].dump();
    EXPECT_GE(st["map"]["autosave"]["saves"].get<int>(), 1) << st["map"].dump();
    EXPECT_EQ(st["map"]["mode"], "localise") << st["map"].dump();
    EXPECT_GT(std::filesystem::last_write_time(t / "state/trajectory.txt"), mapBefore);  // rewritten
    EXPECT_EQ(std::filesystem::last_write_time(mapFile), mapBefore);
    EXPECT_EQ(TempDir::read(mapFile), mapBytes);

    const CtlRun build = slamctl(sock, "map build");
    EXPECT_EQ(build.rc, 0) << build.out;
    EXPECT_EQ(build.out, "building the map from the next frame\n");
    st = waitStatus(sock, 5.0, [](const json& s) { return s["map"]["mode"] == "build"; });
    ASSERT_FALSE(st.empty()) << TempDir::read(t / "second.log");
    EXPECT_LT(st["frames"]["processed"].get<int>(), 190) << "switched while frames still arrive";
    ASSERT_EQ(waitExit(pid, 60000), 0) << TempDir::read(t / "second.log");
    const std::string log = TempDir::read(t / "second.log");
    EXPECT_NE(log.find("building the map from the next frame, for "), std::string::npos) << log;

    auto traj = slam::readTumTrajectory(t / "state/trajectory.txt");
    ASSERT_TRUE(traj) << traj.error().message;
    // Paced at the camera's rate, a backend that falls behind on a loaded
    // machine drops frames before SLAM (185 poses of 200 were seen once
    // with two SLAM runs beside it): every frame that reached it counts.
    const int processed = processedInRun(log);
    ASSERT_GT(processed, 150) << log;
    const size_t run = log.find("run: ");
    std::printf("[ measured ] %s; %zu poses\n", log.substr(run, log.find('\n', run) - run).c_str(), traj->size());
    EXPECT_GT(traj->size() + 10, static_cast<size_t>(processed))
        << "tracked from the first frames, in the loaded map (" << processed << " processed)";
}

// The stop, too, leaves a map file alone that holds the map as it is (a
// large map flown in localisation only: its rewrite is wasted flash wear
// and can outlast TimeoutStopSec), but writes it again when it went away
// meanwhile (copied off the board and removed).
TEST(SlamdKpnEndToEnd, TheStopLeavesAnUnchangedMapFileAloneButWritesOneThatWentAway) {
    TempDir t;
    writeFakeTree(t);
    const std::string conf = writeConfig(t);
    ASSERT_NO_FATAL_FAILURE(mapTheRoom(t, conf));
    const std::string mapFile = t / "state/map.kmap";
    const auto mapBefore = std::filesystem::last_write_time(mapFile);
    const std::string mapBytes = TempDir::read(mapFile);

    const pid_t pid = spawnSlamd({"--config", conf, "--set", "daemon.load_map=map.kmap", "--set", "daemon.map_mode=localise",
                                  "--set", "daemon.exit_at_end=true"},
                                 {}, t / "second.log");
    ASSERT_GT(pid, 0);
    ASSERT_EQ(waitExit(pid, 120000), 0) << TempDir::read(t / "second.log");
    const std::string log = TempDir::read(t / "second.log");
    EXPECT_NE(log.find("map unchanged since it was written: left " + mapFile + " as it is"), std::string::npos) << log;
    EXPECT_EQ(std::filesystem::last_write_time(mapFile), mapBefore);
    EXPECT_EQ(TempDir::read(mapFile), mapBytes);
    EXPECT_GT(std::filesystem::last_write_time(t / "state/trajectory.txt"), mapBefore);  // written as always

    // Removed while the third flight (paced, 10 s) runs: the stop writes it.
    NotifySocket notify(t / "notify.sock");
    const pid_t third = spawnSlamd({"--config", conf, "--set", "daemon.load_map=map.kmap", "--set",
                                    "daemon.map_mode=localise", "--set", "replay.rate=1", "--set", "daemon.exit_at_end=true"},
                                   {"NOTIFY_SOCKET=" + (t / "notify.sock")}, t / "third.log");
    const test::ReapOnExit reap{third};
    ASSERT_GT(third, 0);
    ASSERT_TRUE(notify.waitFor("READY=1", 30000)) << TempDir::read(t / "third.log");
    ASSERT_TRUE(std::filesystem::remove(mapFile));
    ASSERT_EQ(waitExit(third, 60000), 0) << TempDir::read(t / "third.log");
    EXPECT_NE(TempDir::read(t / "third.log").find("wrote " + mapFile), std::string::npos) << TempDir::read(t / "third.log");
    ASSERT_TRUE(std::filesystem::exists(mapFile));
    EXPECT_EQ(std::filesystem::file_size(mapFile), mapBytes.size());  // the same map, its counters aside
}

}  // namespace
}  // namespace slamd
