#include "command_dispatcher.h"

#include <exception>
#include <utility>

#include "kpn/log.h"

namespace slamd {

using nlohmann::json;

namespace {

json ok(json result, const json& id) {
    json r = {{"ok", true}, {"result", std::move(result)}};
    if (!id.is_null()) r["id"] = id;
    return r;
}

// A plain reply: no watch or stream to start or stop.
DispatchResult reply(json r) {
    DispatchResult d;
    d.reply = std::move(r);
    return d;
}

std::string who(const PeerCredentials& p) {
    return "uid " + std::to_string(p.uid) + " (pid " + std::to_string(p.pid) + ")";
}

}  // namespace

json CommandDispatcher::error(const std::string& code, const std::string& message, const json& id) {
    json r = {{"ok", false}, {"error", {{"code", code}, {"message", message}}}};
    if (!id.is_null()) r["id"] = id;
    return r;
}

DispatchResult CommandDispatcher::dispatch(const std::string& line, const PeerCredentials& peer) {
    json req;
    try {
        req = json::parse(line);
    } catch (const json::exception& e) {
        // parse_error, and out_of_range for a number beyond double's range
        return reply(error("bad_json", std::string("request is not valid JSON: ") + e.what()));
    }
    if (!req.is_object()) return reply(error("bad_request", "request must be a JSON object"));
    const json id = req.contains("id") ? req["id"] : json();
    try {
        return run(req, peer);
    } catch (const json::exception& e) {
        // type_error and friends from a field of the wrong type
        return reply(error("bad_request", std::string("bad argument: ") + e.what(), id));
    } catch (const std::exception& e) {
        // A bug, not the client's fault; the daemon and this connection go on.
        KPN_LOG_ERROR("control") << "request " << line.substr(0, 200) << " failed: " << e.what();
        return reply(error("internal_error", std::string("the request failed inside slamd: ") + e.what(), id));
    }
}

DispatchResult CommandDispatcher::run(const json& req, const PeerCredentials& peer) {
    const json id = req.contains("id") ? req["id"] : json();
    if (!req.contains("cmd") || !req["cmd"].is_string())
        return reply(error("bad_request", "missing string field 'cmd'", id));
    const std::string cmd = req["cmd"];
    const std::string action = req.contains("action") && req["action"].is_string() ? req["action"].get<std::string>() : "";
    auto denied = [&]() {
        return reply(error("permission_denied",
                           "'" + cmd + (action.empty() ? "" : " " + action) +
                               "' needs root, the daemon's user or the slam group; peer is " + who(peer) + " gid " +
                               std::to_string(peer.gid),
                           id));
    };
    auto fromResult = [&](kpn::Result<json> r) {
        if (!r) return reply(error("failed", r.error().message, id));
        return reply(ok(std::move(r.value()), id));
    };
    const bool control = policy_.permitsControl(peer);

    if (cmd == "status") return reply(ok(api_.status(), id));
    if (cmd == "watch") {
        double rate = 1.0;
        if (req.contains("rate_hz")) {
            if (!req["rate_hz"].is_number()) return reply(error("bad_request", "'rate_hz' must be a number", id));
            rate = req["rate_hz"];
        }
        if (!(rate >= 0.1 && rate <= 50.0))
            return reply(error("bad_request", "'rate_hz' must be within 0.1..50", id));
        DispatchResult d = reply(ok({{"watching", true}, {"rate_hz", rate}}, id));
        d.watchRateHz = rate;
        return d;
    }
    if (cmd == "unwatch") {
        DispatchResult d = reply(ok({{"watching", false}}, id));
        d.unwatch = true;
        return d;
    }
    if (cmd == "poses") {
        if (!action.empty() && action != "start" && action != "stop")
            return reply(error("bad_request", "poses action must be start or stop, got '" + action + "'", id));
        const bool start = action != "stop";
        DispatchResult d = reply(ok({{"streaming", start}}, id));
        d.poses = start;
        return d;
    }
    if (cmd == "profile") {
        if (action.empty() || action == "get") return reply(ok(api_.profile(), id));
        if (action == "set") {
            if (!control) return denied();
            if (!req.contains("name") || !req["name"].is_string())
                return reply(error("bad_request", "'profile set' needs a string field 'name'", id));
            return fromResult(api_.setProfile(req["name"], who(peer)));
        }
        if (action == "auto") {
            if (!control) return denied();
            return fromResult(api_.setAutomatic(who(peer)));
        }
        return reply(error("bad_request", "profile action must be get, set or auto, got '" + action + "'", id));
    }
    if (cmd == "flight_time") {
        if (action.empty() || action == "get") return reply(ok(api_.flightTime(), id));
        if (action == "set") {
            if (!control) return denied();
            if (!req.contains("seconds") || !req["seconds"].is_number())
                return reply(error("bad_request", "'flight_time set' needs a number field 'seconds'", id));
            return fromResult(api_.setFlightTime(req["seconds"], who(peer)));
        }
        return reply(error("bad_request", "flight_time action must be get or set, got '" + action + "'", id));
    }
    if (cmd == "map") {
        if (action != "save" && action != "localise" && action != "build")
            return reply(error("bad_request", "map action must be save, localise or build, got '" + action + "'", id));
        if (!control) return denied();
        if (action != "save") return fromResult(api_.setMapMode(action, who(peer)));
        if (!req.contains("path") || !req["path"].is_string())
            return reply(error("bad_request", "'map save' needs a string field 'path'", id));
        DispatchResult d;
        d.later = [this, path = req["path"].get<std::string>(), by = who(peer), id](DispatchResult::Send send) {
            api_.saveMap(path, by, [send = std::move(send), id](kpn::Result<json> r) {
                send(r ? ok(std::move(r.value()), id) : error("failed", r.error().message, id));
            });
        };
        return d;
    }
    return reply(error("unknown_command",
                       "unknown command '" + cmd + "' (status, watch, unwatch, poses, profile, flight_time, map)", id));
}

}  // namespace slamd
