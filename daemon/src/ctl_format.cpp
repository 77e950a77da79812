#include "ctl_format.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

namespace slamd {

using nlohmann::json;

namespace {

// A reply's fields are read without trusting its shape: a missing key, or
// a value of another type, prints as "-" (or 0 for a count) instead of
// throwing (nlohmann's const operator[] on a missing key is undefined).
const json& null() {
    static const json kNull;
    return kNull;
}

const json& field(const json& j, const char* key) {
    if (!j.is_object()) return null();
    const auto it = j.find(key);
    return it == j.end() ? null() : *it;
}

// The elements of an array, none for anything else.
const json& items(const json& j) {
    static const json kEmpty = json::array();
    return j.is_array() ? j : kEmpty;
}

bool flag(const json& j, const char* key) {
    const json& v = field(j, key);
    return v.is_boolean() && v.get<bool>();
}

double number(const json& v) { return v.is_number() ? v.get<double>() : 0.0; }

// A whole number: an integer as it is, a float truncated when it fits
// (converting one that does not is undefined behaviour); none otherwise.
std::optional<long long> whole(const json& v) {
    if (v.is_number_integer()) return v.get<long long>();
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (d > -9.2e18 && d < 9.2e18) return static_cast<long long>(d);
    }
    return std::nullopt;
}

long long count(const json& j, const char* key) { return whole(field(j, key)).value_or(0); }

// Fixed-point with `decimals` digits, "-" for a missing value.
std::string num(const json& v, int decimals) {
    if (!v.is_number()) return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v.get<double>());
    return buf;
}

std::string num(double v, int decimals) { return num(json(v), decimals); }

std::string percent(double part, double whole) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f %%", whole > 0 ? 100.0 * part / whole : 0.0);
    return buf;
}

std::string str(const json& j, const char* key) {
    const json& v = field(j, key);
    return v.is_string() ? v.get<std::string>() : "-";
}

std::string cpus(const json& list) {
    std::string s;
    for (const auto& c : items(list)) {
        if (!c.is_number_integer()) continue;
        if (!s.empty()) s += ',';
        s += std::to_string(c.get<int>());
    }
    return s.empty() ? "-" : s;
}

// What `status` lists under "processes": one line per process with its
// CPUs, busy share and what its blocked time waited for.
void formatProcesses(std::ostream& os, const json& list) {
    os << "processes:";
    if (!list.is_array() || list.empty()) {
        os << "  -\n";
        return;
    }
    os << "\n";
    for (const auto& pr : list) {
        const double busy = number(field(pr, "busy_s")), blocked = number(field(pr, "blocked_s"));
        char head[96];
        // A replica's name already says which one it is ("T#1").
        std::snprintf(head, sizeof head, "  %-14s cpus %-8s", str(pr, "name").c_str(), cpus(field(pr, "cpus")).c_str());
        os << head;
        if (busy + blocked > 0) {
            os << "busy " << percent(busy, busy + blocked) << " of " << num(busy + blocked, 1) << " s";
            std::string waits;
            for (const auto& w : items(field(pr, "waits")))
                if (100.0 * number(field(w, "blocked_s")) >= 0.5 * (busy + blocked))  // shown as >= 1 %
                    waits += (waits.empty() ? "" : ", ") + str(w, "what") + " from " + str(w, "producer") + " " +
                         percent(number(field(w, "blocked_s")), busy + blocked);
            if (!waits.empty()) os << ", waiting for " << waits;
        } else {
            os << "not started";
        }
        if (count(pr, "workers") > 0 || number(field(pr, "worker_s")) > 0)
            os << ", workers " << num(field(pr, "worker_s"), 1) << " s (" << count(pr, "workers") << " running)";
        // Only replicas that may move (serial_on: first / faster) count.
        if (count(pr, "serial_scopes") > 0)
            os << ", serial work moved " << count(pr, "serial_moved") << " of " << count(pr, "serial_scopes");
        os << "\n";
    }
}

// One line per channel: fill now, the most it held, tokens through it and
// the time its writer waited on full and its reader on empty. One channel
// (the passthrough backend's input) stays on the heading's line.
void formatChannels(std::ostream& os, const json& list) {
    os << "channels:";
    const json& channels = items(list);
    if (channels.empty()) {
        os << "   -\n";
        return;
    }
    size_t width = 0;
    for (const auto& c : channels) width = std::max(width, str(c, "name").size());
    for (const auto& c : channels) {
        os << (channels.size() == 1 ? "   " : "\n  ");
        std::string name = str(c, "name");
        if (channels.size() > 1) name.resize(width, ' ');
        os << name << " " << count(c, "fill") << "/" << count(c, "capacity") << " (" << count(c, "tokens")
           << " tokens";
        if (field(c, "high_water").is_number()) os << ", high water " << count(c, "high_water");
        const double full = number(field(c, "writer_blocked_s")), empty = number(field(c, "reader_blocked_s"));
        if (full > 0 || empty > 0) os << ", blocked on full " << num(full, 1) << " s, on empty " << num(empty, 1) << " s";
        os << ")";
    }
    os << "\n";
}

}  // namespace

std::string formatStatus(const json& s) {
    std::ostringstream os;
    const json& f = field(s, "frames");
    const json& capture = field(s, "capture");
    os << "state:      " << str(s, "state") << " (backend " << str(s, "backend") << ", up "
       << num(field(s, "uptime_s"), 0) << " s)\n"
       << "tracking:   " << str(s, "tracking") << "\n"
       << "rate:       " << num(field(s, "fps"), 2) << " fps, latency " << num(field(s, "latency_ms"), 1) << " ms\n"
       << "frames:     " << count(f, "captured") << " captured, " << count(f, "processed") << " processed, "
       << count(f, "dropped") << " dropped\n"
       << "capture:    " << str(capture, "source") << " [" << str(capture, "state") << "]\n";
    const json& pose = field(s, "pose");
    if (pose.is_object()) {
        const json& t = field(pose, "t");
        auto at = [&t](std::size_t i) -> const json& { return t.is_array() && i < t.size() ? t[i] : null(); };
        os << "pose Twc:   t = (" << num(at(0), 3) << ", " << num(at(1), 3) << ", " << num(at(2), 3) << ")";
        if (field(pose, "frame_id").is_number())
            os << ", frame " << count(pose, "frame_id") << " at " << num(field(pose, "timestamp"), 3) << " s, resets "
               << count(pose, "reset_counter");
        if (field(pose, "current").is_boolean() && !flag(pose, "current")) os << " (last tracked frame, not the latest)";
        os << "\n";
    } else {
        os << "pose:       none\n";
    }
    const json& m = field(s, "map");
    if (field(m, "keyframes").is_number() || field(m, "loaded_from").is_string()) {
        os << "map:        " << count(m, "keyframes") << " keyframes, " << count(m, "points") << " points";
        if (field(m, "loaded_from").is_string())
            os << " (started in " << str(m, "loaded_from") << ": " << count(m, "loaded_keyframes") << " keyframes, "
               << count(m, "loaded_points") << " points)";
        if (field(m, "mode") == "localise") os << ", localisation only";
        if (flag(m, "full")) os << ", full at its bound of " << count(m, "max_keyframes") << " keyframes";
        os << "\n";
    }
    const json& a = field(m, "autosave");
    if (field(a, "period_s").is_number()) {
        os << "autosave:   ";
        if (field(a, "period_s").get<double>() <= 0)
            os << "off (map and trajectory written at the stop)";
        else
            os << "every " << num(field(a, "period_s"), 0) << " s, "
               << (field(a, "last_s_ago").is_number() ? "last " + num(field(a, "last_s_ago"), 0) + " s ago in " +
                                                              num(field(a, "last_ms"), 0) + " ms"
                                                        : std::string("none yet"));
        if (field(a, "error").is_string()) os << ", last one failed: " << str(a, "error");
        os << "\n";
    }
    const json& p = field(s, "profile");
    os << "profile:    " << str(p, "active") << " (" << str(p, "mode") << ")";
    for (const auto& pr : items(field(p, "profiles")))
        if (field(p, "active").is_string() && field(pr, "name") == field(p, "active"))
            os << ", mapping " << str(pr, "mapping") << ", expected " << num(field(pr, "expected_fps"), 2)
               << " fps / " << num(field(pr, "expected_power_w"), 2) << " W";
    os << "\n";
    const json& g = field(s, "governor");
    os << "governor:   " << str(g, "reason") << "\n"
       << "flight:     required " << num(field(g, "required_flight_time_s"), 0) << " s, endurance "
       << num(field(g, "endurance_s"), 0) << " s\n";
    const json& b = field(s, "battery");
    os << "battery:    "
       << (flag(b, "valid") ? num(field(b, "remaining_wh"), 2) + " Wh, " + num(field(b, "percent"), 1) + " %"
                 : "unknown (" + str(b, "problem") + ")")
       << " [" << str(b, "source") << "]\n";
    const json& policy = field(s, "policy");
    os << "cpufreq:   ";
    for (const auto& c : items(field(policy, "clusters")))
        os << " " << str(c, "cluster") << "="
           << (field(c, "cur_khz").is_number() ? num(field(c, "cur_khz"), 0) + " kHz" : "?");
    if (flag(policy, "dry_run")) os << " (dry run)";
    if (const std::string e = str(field(policy, "cpufreq"), "error"); e != "-" && !e.empty())
        os << " (not set: " << e << ")";
    os << "\n";
    if (const std::string e = str(field(policy, "cpuset"), "error"); e != "-" && !e.empty())
        os << "cpuset:     not used: " << e << "\n";
    if (const std::string e = str(policy, "last_error"); e != "-" && !e.empty()) os << "policy err: " << e << "\n";
    formatProcesses(os, field(s, "processes"));
    formatChannels(os, field(s, "channels"));
    const json& bn = field(s, "bottleneck");
    if (bn.is_object()) {
        os << "bottleneck: "
           << (flag(bn, "input_bound") ? "none, keeping up with the input (busiest: " + str(bn, "name") + ")" : str(bn, "name"))
           << " over the last " << num(field(bn, "window_s"), 1) << " s - " << str(bn, "reason") << "\n";
    }
    return os.str();
}

std::string formatWatchLine(const json& s) {
    std::ostringstream os;
    const json& f = field(s, "frames");
    os << str(s, "tracking") << "  " << num(field(s, "fps"), 2) << " fps  " << num(field(s, "latency_ms"), 1)
       << " ms  frames " << count(f, "processed") << "  dropped " << count(f, "dropped") << "  profile "
       << str(field(s, "profile"), "active") << " (" << str(field(s, "profile"), "mode") << ")  battery "
       << (flag(field(s, "battery"), "valid") ? num(field(field(s, "battery"), "percent"), 1) + " %" : "?");
    return os.str();
}

std::string formatProfile(const json& p) {
    std::ostringstream os;
    os << "active: " << str(p, "active") << " (" << str(p, "mode") << ")\n";
    for (const auto& pr : items(field(p, "profiles"))) {
        const bool active = field(p, "active").is_string() && field(pr, "name") == field(p, "active");
        os << (active ? "* " : "  ") << str(pr, "name") << "  " << str(pr, "mapping") << "  ";
        const json& freq = field(pr, "freq_khz");
        if (freq.is_object())
            for (const auto& [cl, khz] : freq.items()) {
                const auto n = whole(khz);
                os << cl << "=" << (n ? std::to_string(*n / 1000) : "?") << "MHz ";
            }
        os << num(field(pr, "expected_fps"), 2) << " fps  " << num(field(pr, "expected_power_w"), 2) << " W\n";
    }
    return os.str();
}

std::string formatPoseEvent(const json& e, long long* lastReset) {
    std::ostringstream os;
    const long long reset = count(e, "reset_counter");
    if (lastReset && *lastReset >= 0 && reset != *lastReset)
        os << "# reset_counter " << reset << " from frame " << count(e, "frame_id")
           << ": the map was reset or moved (loop, global adjustment)\n";
    if (lastReset) *lastReset = reset;
    const json& pose = field(e, "pose");
    const json& t = field(pose, "t");
    const json& q = field(pose, "q_wxyz");
    char ts[32];
    std::snprintf(ts, sizeof ts, "%.6f", number(field(e, "timestamp")));
    if (!pose.is_object() || !t.is_array() || t.size() != 3 || !q.is_array() || q.size() != 4) {
        os << "# frame " << count(e, "frame_id") << " at " << ts << " s: " << str(e, "tracking") << ", no pose";
        return os.str();
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s %.6f %.6f %.6f %.9f %.9f %.9f %.9f", ts, number(t[0]), number(t[1]),
                  number(t[2]), number(q[1]), number(q[2]), number(q[3]), number(q[0]));
    os << line;
    return os.str();
}

}  // namespace slamd
