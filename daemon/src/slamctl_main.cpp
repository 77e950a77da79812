// slamctl: the client of slamd's control socket. Human-readable by default,
// --json prints the daemon's reply objects as they are.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "ctl_client.h"
#include "ctl_format.h"

namespace {

const char* kUsage =
    "usage: slamctl [--socket PATH] [--json] COMMAND\n"
    "  status                     state, fps, frames, pose, profile, battery, governor\n"
    "  watch [--rate HZ] [--count N]  stream status (default 1 Hz, until interrupted)\n"
    "  poses [--count N]          every frame's pose as it is tracked: TUM lines\n"
    "                             (t tx ty tz qx qy qz qw), '#' lines for frames without\n"
    "                             one and for map resets; until interrupted\n"
    "  profile get | set NAME | auto\n"
    "  flight-time [SECONDS]      get or set the flight time still required\n"
    "  map save PATH              PATH relative to (or inside) slamd's state directory\n"
    "  map localise | build       track in the map without extending it (no new\n"
    "                             keyframes), or build it again; from the next frame\n"
    "socket: $SLAMD_SOCKET or /run/slam/slamd.sock\n";

int fail(const std::string& msg) {
    std::fprintf(stderr, "slamctl: %s\n", msg.c_str());
    return 1;
}

// Prints a reply; exit code 0 for ok, 1 for an error reply.
int show(const nlohmann::json& reply, bool json, std::string (*human)(const nlohmann::json&)) {
    if (json) {
        std::cout << reply.dump() << std::endl;
        return reply.value("ok", false) ? 0 : 1;
    }
    if (!reply.value("ok", false)) {
        const auto& e = reply["error"];
        std::fprintf(stderr, "slamctl: %s: %s\n", e.value("code", "error").c_str(), e.value("message", "").c_str());
        return 1;
    }
    if (human)
        std::cout << human(reply["result"]);
    else
        std::cout << reply["result"].dump(2) << std::endl;
    return 0;
}

std::string formatFlightTime(const nlohmann::json& r) {
    return "required flight time: " + std::to_string(static_cast<long>(r.value("required_flight_time_s", 0.0))) + " s\n";
}

std::string formatMap(const nlohmann::json& r) { return "map saved to " + r.value("path", std::string("?")) + "\n"; }
std::string formatMapMode(const nlohmann::json& r) {
    return r.value("mode", std::string()) == "localise" ? "localisation only from the next frame: the map is not extended\n"
                                                         : "building the map from the next frame\n";
}

}  // namespace

int main(int argc, char** argv) {
    std::string socket = std::getenv("SLAMD_SOCKET") ? std::getenv("SLAMD_SOCKET") : "/run/slam/slamd.sock";
    bool json = false;
    double rate = 1.0;
    long count = -1;
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--json") {
            json = true;
        } else if (a == "--socket" && i + 1 < argc) {
            socket = argv[++i];
        } else if (a == "--rate" && i + 1 < argc) {
            rate = std::atof(argv[++i]);
        } else if (a == "--count" && i + 1 < argc) {
            count = std::atol(argv[++i]);
        } else if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a.rfind("--", 0) == 0) {
            return fail("unknown option '" + a + "'\n" + kUsage);
        } else {
            args.push_back(a);
        }
    }
    if (args.empty()) return fail(std::string("no command\n") + kUsage);

    nlohmann::json req;
    std::string (*human)(const nlohmann::json&) = nullptr;
    int replyTimeoutMs = 10000;
    const std::string& cmd = args[0];
    if (cmd == "status" && args.size() == 1) {
        req = {{"cmd", "status"}};
        human = slamd::formatStatus;
    } else if (cmd == "watch" && args.size() == 1) {
        req = {{"cmd", "watch"}, {"rate_hz", rate}};
    } else if (cmd == "poses" && args.size() == 1) {
        req = {{"cmd", "poses"}};
    } else if (cmd == "profile" && args.size() >= 2 && args[1] == "get" && args.size() == 2) {
        req = {{"cmd", "profile"}, {"action", "get"}};
        human = slamd::formatProfile;
    } else if (cmd == "profile" && args.size() == 3 && args[1] == "set") {
        req = {{"cmd", "profile"}, {"action", "set"}, {"name", args[2]}};
        human = slamd::formatProfile;
    } else if (cmd == "profile" && args.size() == 2 && args[1] == "auto") {
        req = {{"cmd", "profile"}, {"action", "auto"}};
        human = slamd::formatProfile;
    } else if (cmd == "flight-time" && args.size() <= 2) {
        if (args.size() == 2) {
            char* end = nullptr;
            const double s = std::strtod(args[1].c_str(), &end);
            if (*end != '\0' || args[1].empty()) return fail("flight-time: '" + args[1] + "' is not a number of seconds");
            req = {{"cmd", "flight_time"}, {"action", "set"}, {"seconds", s}};
        } else {
            req = {{"cmd", "flight_time"}, {"action", "get"}};
        }
        human = formatFlightTime;
    } else if (cmd == "map" && args.size() == 3 && args[1] == "save") {
        req = {{"cmd", "map"}, {"action", "save"}, {"path", args[2]}};
        human = formatMap;
        // It replies once the file is on storage: at the map's bound (about
        // 260 MB) that can take minutes on a slow SD card.
        replyTimeoutMs = 600000;
    } else if (cmd == "map" && args.size() == 2 && (args[1] == "localise" || args[1] == "build")) {
        req = {{"cmd", "map"}, {"action", args[1]}};
        human = formatMapMode;
    } else {
        return fail("bad command line\n" + std::string(kUsage));
    }

    slamd::CtlClient client;
    if (auto st = client.connect(socket); !st) return fail(st.error().message);
    if (auto st = client.send(req); !st) return fail(st.error().message);
    auto reply = client.readReply(replyTimeoutMs);
    if (!reply) return fail(reply.error().message);
    if (cmd != "watch" && cmd != "poses") return show(*reply, json, human);

    if (!reply->value("ok", false)) return show(*reply, json, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    long long lastReset = -1;
    for (long n = 0; count < 0 || n < count; ++n) {
        auto ev = client.readReply(-1);
        if (!ev) return fail(ev.error().message);
        if (json)
            std::cout << ev->dump() << std::endl;
        else if (cmd == "poses")
            std::cout << slamd::formatPoseEvent((*ev)["result"], &lastReset) << std::endl;
        else
            std::cout << slamd::formatWatchLine((*ev)["result"]) << std::endl;
    }
    return 0;
}
