#include "ctl_format.h"

#include <cstdio>
#include <sstream>

namespace slamd {

using nlohmann::json;

namespace {

// Fixed-point with `decimals` digits, "-" for a missing value.
std::string num(const json& v, int decimals) {
    if (!v.is_number()) return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v.get<double>());
    return buf;
}

std::string str(const json& j, const char* key) {
    return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "-";
}

std::string cpus(const json& list) {
    std::string s;
    for (const auto& c : list) {
        if (!s.empty()) s += ',';
        s += std::to_string(c.get<int>());
    }
    return s.empty() ? "-" : s;
}

}  // namespace

std::string formatStatus(const json& s) {
    std::ostringstream os;
    const json& f = s["frames"];
    os << "state:      " << str(s, "state") << " (backend " << str(s, "backend") << ", up "
       << num(s["uptime_s"], 0) << " s)\n"
       << "tracking:   " << str(s, "tracking") << "\n"
       << "rate:       " << num(s["fps"], 2) << " fps, latency " << num(s["latency_ms"], 1) << " ms\n"
       << "frames:     " << f.value("captured", 0) << " captured, " << f.value("processed", 0) << " processed, "
       << f.value("dropped", 0) << " dropped\n"
       << "capture:    " << str(s["capture"], "source") << " [" << str(s["capture"], "state") << "]\n";
    if (s["pose"].is_object()) {
        const json& t = s["pose"]["t"];
        os << "pose Twc:   t = (" << num(t[0], 3) << ", " << num(t[1], 3) << ", " << num(t[2], 3)
           << ")\n";
    } else {
        os << "pose:       none\n";
    }
    const json& p = s["profile"];
    os << "profile:    " << (p["active"].is_string() ? p["active"].get<std::string>() : "-") << " ("
       << str(p, "mode") << ")";
    for (const auto& pr : p["profiles"])
        if (pr["name"] == p["active"])
            os << ", mapping " << str(pr, "mapping") << ", expected " << num(pr["expected_fps"], 2) << " fps / "
               << num(pr["expected_power_w"], 2) << " W";
    os << "\n";
    const json& g = s["governor"];
    os << "governor:   " << str(g, "reason") << "\n"
       << "flight:     required " << num(g["required_flight_time_s"], 0) << " s, endurance "
       << num(g["endurance_s"], 0) << " s\n";
    const json& b = s["battery"];
    os << "battery:    " << (b.value("valid", false) ? num(b["remaining_wh"], 2) + " Wh, " +
                                                           num(b["percent"], 1) + " %"
                                                     : "unknown (" + str(b, "problem") + ")")
       << " [" << str(b, "source") << "]\n";
    os << "cpufreq:   ";
    for (const auto& c : s["policy"]["clusters"])
        os << " " << str(c, "cluster") << "=" << (c["cur_khz"].is_number() ? num(c["cur_khz"], 0) + " kHz" : "?");
    if (s["policy"].value("dry_run", false)) os << " (dry run)";
    if (s["policy"]["cpufreq"].is_object() && !str(s["policy"]["cpufreq"], "error").empty() &&
        str(s["policy"]["cpufreq"], "error") != "-")
        os << " (not set: " << str(s["policy"]["cpufreq"], "error") << ")";
    os << "\n";
    if (s["policy"]["cpuset"].is_object() && !str(s["policy"]["cpuset"], "error").empty() &&
        str(s["policy"]["cpuset"], "error") != "-")
        os << "cpuset:     not used: " << str(s["policy"]["cpuset"], "error") << "\n";
    if (!s["policy"]["last_error"].get<std::string>().empty())
        os << "policy err: " << s["policy"]["last_error"].get<std::string>() << "\n";
    os << "processes: ";
    for (const auto& pr : s["processes"]) os << " " << str(pr, "name") << "#" << pr.value("replica", 0) << "@" << cpus(pr["cpus"]);
    os << "\nchannels:  ";
    for (const auto& c : s["channels"])
        os << " " << str(c, "name") << " " << c.value("fill", 0) << "/" << c.value("capacity", 0) << " ("
           << c.value("tokens", 0) << " tokens)";
    os << "\n";
    if (s.contains("bottleneck") && s["bottleneck"].is_object())
        os << "bottleneck: "
           << (s["bottleneck"].value("input_bound", false) ? "none, keeping up with the input (busiest: " +
                                                                  str(s["bottleneck"], "name") + ")"
                                                            : str(s["bottleneck"], "name"))
           << " over the last " << num(s["bottleneck"]["window_s"], 1)
           << " s - " << str(s["bottleneck"], "reason") << "\n";
    return os.str();
}

std::string formatWatchLine(const json& s) {
    std::ostringstream os;
    os << str(s, "tracking") << "  " << num(s["fps"], 2) << " fps  " << num(s["latency_ms"], 1)
       << " ms  frames " << s["frames"].value("processed", 0) << "  dropped " << s["frames"].value("dropped", 0)
       << "  profile " << (s["profile"]["active"].is_string() ? s["profile"]["active"].get<std::string>() : "-")
       << " (" << str(s["profile"], "mode") << ")  battery "
       << (s["battery"].value("valid", false) ? num(s["battery"]["percent"], 1) + " %" : "?");
    return os.str();
}

std::string formatProfile(const json& p) {
    std::ostringstream os;
    os << "active: " << (p["active"].is_string() ? p["active"].get<std::string>() : "-") << " (" << str(p, "mode")
       << ")\n";
    for (const auto& pr : p["profiles"]) {
        os << (pr["name"] == p["active"] ? "* " : "  ") << str(pr, "name") << "  " << str(pr, "mapping") << "  ";
        for (const auto& [cl, khz] : pr["freq_khz"].items()) os << cl << "=" << khz.get<long>() / 1000 << "MHz ";
        os << num(pr["expected_fps"], 2) << " fps  " << num(pr["expected_power_w"], 2) << " W\n";
    }
    return os.str();
}

}  // namespace slamd
