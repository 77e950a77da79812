// slamctl's human-readable renderings: a full kpn-backend status (every
// process with its busy share, waits and serial placement), and replies of
// another shape, which must print "-" where a field is missing, never throw.
#include <gtest/gtest.h>

#include <string>

#include "ctl_format.h"

namespace slamd {
namespace {

using nlohmann::json;

json kpnStatus() {
    return json::parse(R"({
      "state": "running", "backend": "kpn-slam", "uptime_s": 12.4, "tracking": "tracking",
      "fps": 17.25, "latency_ms": 61.0,
      "frames": {"captured": 210, "processed": 208, "dropped": 2},
      "capture": {"source": "replay room_short", "state": "streaming"},
      "pose": {"frame": "Twc", "t": [1.0, -0.25, 0.5], "q_wxyz": [1, 0, 0, 0], "frame_id": 207,
               "timestamp": 1000010.35, "reset_counter": 1, "current": true},
      "profile": {"active": "A", "mode": "auto", "profiles": [
          {"name": "A", "mapping": "map3", "freq_khz": {"big": 1800000, "little": 1000000},
           "expected_fps": 17.24, "expected_power_w": 11.7},
          {"name": "C", "mapping": "map3", "freq_khz": {"big": 1600000, "little": 800000},
           "expected_fps": 15.6, "expected_power_w": 9.57}]},
      "governor": {"reason": "A covers the flight", "required_flight_time_s": 900, "endurance_s": 1157},
      "battery": {"valid": true, "remaining_wh": 26.5, "percent": 99.7, "source": "model"},
      "policy": {"clusters": [{"cluster": "big", "cur_khz": 1800000}, {"cluster": "little", "cur_khz": null}],
                 "dry_run": false, "cpufreq": {"error": ""}, "cpuset": {"error": ""}, "last_error": ""},
      "processes": [
          {"name": "LI", "replica": 0, "cpus": [4], "busy_s": 1.0, "blocked_s": 9.0, "waits": [],
           "serial_scopes": 0, "serial_moved": 0},
          {"name": "T#0", "replica": 0, "cpus": [5], "busy_s": 6.0, "blocked_s": 4.0,
           "waits": [{"what": "adjustments", "producer": "LM", "blocked_s": 2.5},
                     {"what": "global adjustments", "producer": "LC", "blocked_s": 0.04}],
           "serial_scopes": 0, "serial_moved": 0},
          {"name": "T#1", "replica": 1, "cpus": [0], "busy_s": 3.0, "blocked_s": 7.0, "waits": [],
           "serial_scopes": 70, "serial_moved": 69},
          {"name": "LM#2", "replica": 2, "cpus": [], "busy_s": 0, "blocked_s": 0, "waits": [],
           "serial_scopes": 0, "serial_moved": 0},
          {"name": "LC", "replica": 0, "cpus": [7], "busy_s": 0.5, "blocked_s": 9.5, "waits": [],
           "serial_scopes": 0, "serial_moved": 0, "workers": 1, "worker_s": 0.64}],
      "channels": [{"name": "LI.out->T#split.in.in", "fill": 1, "capacity": 4, "tokens": 208, "high_water": 4,
                    "writer_blocked_s": 0.25, "reader_blocked_s": 3.5},
                   {"name": "LM#merge.out.out->LC.in", "fill": 0, "capacity": 8, "tokens": 207, "high_water": 2,
                    "writer_blocked_s": 0, "reader_blocked_s": 0}],
      "bottleneck": {"name": "LM", "input_bound": false, "window_s": 5.0, "reason": "T waits for it"},
      "map": {"keyframes": 61, "points": 4210, "loaded_from": "/var/lib/slam/map.kmap", "loaded_keyframes": 40,
              "loaded_points": 3000}
    })");
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(CtlFormat, StatusListsEveryProcessWithBusyShareWaitsAndSerialPlacement) {
    const std::string out = formatStatus(kpnStatus());
    EXPECT_TRUE(has(out, "state:      running (backend kpn-slam, up 12 s)\n")) << out;
    EXPECT_TRUE(has(out, "frames:     210 captured, 208 processed, 2 dropped\n")) << out;
    EXPECT_TRUE(has(out, "pose Twc:   t = (1.000, -0.250, 0.500), frame 207 at 1000010.350 s, resets 1\n")) << out;
    json lost = kpnStatus();
    lost["tracking"] = "lost";
    lost["pose"]["current"] = false;
    EXPECT_TRUE(has(formatStatus(lost), ", resets 1 (last tracked frame, not the latest)\n")) << formatStatus(lost);
    EXPECT_TRUE(has(out, "profile:    A (auto), mapping map3, expected 17.24 fps / 11.70 W\n")) << out;
    EXPECT_TRUE(has(out, "map:        61 keyframes, 4210 points (started in /var/lib/slam/map.kmap: 40 keyframes, "
                         "3000 points)\n"))
        << out;
    json localise = kpnStatus();
    localise["map"]["mode"] = "localise";
    EXPECT_TRUE(has(formatStatus(localise), " 3000 points), localisation only\n")) << formatStatus(localise);
    json full = kpnStatus();
    full["map"]["full"] = true;
    full["map"]["max_keyframes"] = 61;
    EXPECT_TRUE(has(formatStatus(full), " 3000 points), full at its bound of 61 keyframes\n")) << formatStatus(full);
    json fresh = kpnStatus();
    fresh["map"]["loaded_from"] = nullptr;
    EXPECT_TRUE(has(formatStatus(fresh), "map:        61 keyframes, 4210 points\n")) << formatStatus(fresh);
    json passthrough = kpnStatus();
    passthrough["map"] = {{"keyframes", nullptr}, {"points", nullptr}, {"loaded_from", nullptr}};
    EXPECT_FALSE(has(formatStatus(passthrough), "map:")) << formatStatus(passthrough);
    EXPECT_TRUE(has(out, "cpufreq:    big=1800000 kHz little=?\n")) << out;
    EXPECT_FALSE(has(out, "policy err")) << out;
    EXPECT_FALSE(has(out, "not set")) << out;
    EXPECT_TRUE(has(out, "\nprocesses:\n  LI             cpus 4       busy 10 % of 10.0 s\n")) << out;
    // One line per process: CPUs, busy share of its time, waits as shares of
    // it (those under 1 % left out).
    EXPECT_TRUE(has(out, "  T#0            cpus 5       busy 60 % of 10.0 s, waiting for adjustments from LM 25 %\n"))
        << out;
    EXPECT_TRUE(has(out, "  T#1            cpus 0       busy 30 % of 10.0 s, serial work moved 69 of 70\n")) << out;
    EXPECT_TRUE(has(out, "  LM#2           cpus -       not started\n")) << out;
    // A worker thread (LC's global adjustment) is not part of the busy share.
    EXPECT_TRUE(has(out, "  LC             cpus 7       busy 5 % of 10.0 s, workers 0.6 s (1 running)\n")) << out;
    // One channel per line, names padded to the longest.
    EXPECT_TRUE(has(out, "channels:\n"
                         "  LI.out->T#split.in.in   1/4 (208 tokens, high water 4, blocked on full 0.2 s, on empty 3.5 s)\n"
                         "  LM#merge.out.out->LC.in 0/8 (207 tokens, high water 2)\n"))
        << out;
    EXPECT_TRUE(has(out, "bottleneck: LM over the last 5.0 s - T waits for it\n")) << out;
}

TEST(CtlFormat, ProfileMarksTheActiveOne) {
    const std::string out = formatProfile(kpnStatus()["profile"]);
    EXPECT_TRUE(has(out, "active: A (auto)\n")) << out;
    EXPECT_TRUE(has(out, "* A  map3  big=1800MHz little=1000MHz 17.24 fps  11.70 W\n")) << out;
    EXPECT_TRUE(has(out, "  C  map3  big=1600MHz little=800MHz 15.60 fps  9.57 W\n")) << out;
}

TEST(CtlFormat, WatchLine) {
    EXPECT_EQ(formatWatchLine(kpnStatus()),
              "tracking  17.25 fps  61.0 ms  frames 208  dropped 2  profile A (auto)  battery 99.7 %");
}

// A count that is not a whole number of any integer type (a float beyond
// long long, from a peer that is not slamd) prints as 0, not as whatever
// the undefined conversion gave (INT64_MIN on x86-64); one that fits is
// truncated. Seen reading the renderers for the ctl_reply fuzz target.
TEST(CtlFormat, CountsBeyondEveryIntegerTypePrintAsZero) {
    const json odd = json::parse(R"({"frames": {"captured": 1e300, "processed": 12.0, "dropped": -1e300},
        "profile": {"active": "A", "profiles": [{"name": "A", "freq_khz": {"big": 1e40, "little": 800000.0}}]}})");
    const std::string out = formatStatus(odd);
    EXPECT_TRUE(has(out, "frames:     0 captured, 12 processed, 0 dropped\n")) << out;
    const std::string profile = formatProfile(odd["profile"]);
    EXPECT_TRUE(has(profile, "big=?MHz little=800MHz")) << profile;
}

// `slamctl poses` writes a TUM trajectory of the live poses, with comment
// lines for frames without one and for map jumps.
TEST(CtlFormat, PoseEventsAsTumLines) {
    long long lastReset = -1;
    const json tracked = json::parse(R"({"frame_id": 40, "timestamp": 1000002.0, "tracking": "tracking",
        "reset_counter": 0, "pose": {"frame": "Twc", "t": [1.5, -2, 0.25], "q_wxyz": [0.5, 0.5, -0.5, 0.5]}})");
    EXPECT_EQ(formatPoseEvent(tracked, &lastReset),
              "1000002.000000 1.500000 -2.000000 0.250000 0.500000000 -0.500000000 0.500000000 0.500000000");
    EXPECT_EQ(lastReset, 0);
    const json lost = json::parse(R"({"frame_id": 41, "timestamp": 1000002.05, "tracking": "lost",
        "reset_counter": 0, "pose": null})");
    EXPECT_EQ(formatPoseEvent(lost, &lastReset), "# frame 41 at 1000002.050000 s: lost, no pose");
    json again = tracked;
    again["frame_id"] = 52;
    again["reset_counter"] = 1;
    EXPECT_EQ(formatPoseEvent(again, &lastReset).rfind("# reset_counter 1 from frame 52: the map was reset", 0), 0u);
    EXPECT_EQ(lastReset, 1);
    EXPECT_EQ(formatPoseEvent(json::object(), nullptr), "# frame 0 at 0.000000 s: -, no pose");
}

// A reply from another daemon version, or a truncated one, shows what it has.
TEST(CtlFormat, RepliesOfAnotherShapePrintDashesInsteadOfThrowing) {
    for (const json& reply : {json::object(), json(nullptr), json::array(), json("text"),
                              json::parse(R"({"frames": 3, "profile": [], "processes": {"x": 1},
                                              "pose": {"t": [1]}, "policy": {"clusters": "big"},
                                              "battery": {"valid": "yes"},
                                              "bottleneck": {"name": 7}})")}) {
        std::string status, watch, profile;
        EXPECT_NO_THROW(status = formatStatus(reply)) << reply.dump();
        EXPECT_NO_THROW(watch = formatWatchLine(reply)) << reply.dump();
        EXPECT_NO_THROW(profile = formatProfile(reply)) << reply.dump();
        EXPECT_TRUE(has(status, "state:      - (backend -, up - s)\n")) << status;
        EXPECT_TRUE(has(status, "frames:     0 captured, 0 processed, 0 dropped\n")) << status;
        EXPECT_TRUE(has(status, "processes:  -\n")) << status;
        EXPECT_TRUE(has(status, "channels:   -\n")) << status;
        EXPECT_TRUE(has(watch, "-  - fps")) << watch;
        EXPECT_TRUE(has(profile, "active: - (-)")) << profile;
    }
    const json partial = json::parse(R"({"pose": {"t": [1]}, "processes": [{"name": "T#0"}]})");
    const std::string out = formatStatus(partial);
    EXPECT_TRUE(has(out, "pose Twc:   t = (1.000, -, -)\n")) << out;
    EXPECT_TRUE(has(out, "  T#0            cpus -       not started\n")) << out;
}

}  // namespace
}  // namespace slamd
