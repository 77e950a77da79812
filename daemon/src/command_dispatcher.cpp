#include "command_dispatcher.h"

namespace slamd {

using nlohmann::json;

namespace {

json ok(json result, const json& id) {
    json r = {{"ok", true}, {"result", std::move(result)}};
    if (!id.is_null()) r["id"] = id;
    return r;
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
    } catch (const json::parse_error& e) {
        return {error("bad_json", std::string("request is not valid JSON: ") + e.what()), {}, false, {}};
    }
    if (!req.is_object()) return {error("bad_request", "request must be a JSON object"), {}, false, {}};
    try {
        return run(req, peer);
    } catch (const json::exception& e) {
        // type_error and friends from a field of the wrong type
        return {error("bad_request", std::string("bad argument: ") + e.what(), req.value("id", json())), {}, false, {}};
    }
}

DispatchResult CommandDispatcher::run(const json& req, const PeerCredentials& peer) {
    const json id = req.contains("id") ? req["id"] : json();
    if (!req.contains("cmd") || !req["cmd"].is_string())
        return {error("bad_request", "missing string field 'cmd'", id), {}, false, {}};
    const std::string cmd = req["cmd"];
    const std::string action = req.contains("action") && req["action"].is_string() ? req["action"].get<std::string>() : "";
    auto denied = [&]() {
        return DispatchResult{error("permission_denied", "'" + cmd + (action.empty() ? "" : " " + action) +
                                                             "' needs root, the daemon's user or the slam group; peer is " +
                                                             who(peer) + " gid " + std::to_string(peer.gid),
                                    id),
                              {}, false, {}};
    };
    auto fromResult = [&](kpn::Result<json> r) {
        if (!r) return DispatchResult{error("failed", r.error().message, id), {}, false, {}};
        return DispatchResult{ok(std::move(r.value()), id), {}, false, {}};
    };
    const bool control = policy_.permitsControl(peer);

    if (cmd == "status") return {ok(api_.status(), id), {}, false, {}};
    if (cmd == "watch") {
        double rate = 1.0;
        if (req.contains("rate_hz")) {
            if (!req["rate_hz"].is_number()) return {error("bad_request", "'rate_hz' must be a number", id), {}, false, {}};
            rate = req["rate_hz"];
        }
        if (!(rate >= 0.1 && rate <= 50.0))
            return {error("bad_request", "'rate_hz' must be within 0.1..50", id), {}, false, {}};
        return {ok({{"watching", true}, {"rate_hz", rate}}, id), rate, false, {}};
    }
    if (cmd == "unwatch") return {ok({{"watching", false}}, id), {}, true, {}};
    if (cmd == "poses") {
        if (action.empty() || action == "start") return {ok({{"streaming", true}}, id), {}, false, true};
        if (action == "stop") return {ok({{"streaming", false}}, id), {}, false, false};
        return {error("bad_request", "poses action must be start or stop, got '" + action + "'", id), {}, false, {}};
    }
    if (cmd == "profile") {
        if (action.empty() || action == "get") return {ok(api_.profile(), id), {}, false, {}};
        if (action == "set") {
            if (!control) return denied();
            if (!req.contains("name") || !req["name"].is_string())
                return {error("bad_request", "'profile set' needs a string field 'name'", id), {}, false, {}};
            return fromResult(api_.setProfile(req["name"], who(peer)));
        }
        if (action == "auto") {
            if (!control) return denied();
            return fromResult(api_.setAutomatic(who(peer)));
        }
        return {error("bad_request", "profile action must be get, set or auto, got '" + action + "'", id), {}, false, {}};
    }
    if (cmd == "flight_time") {
        if (action.empty() || action == "get") return {ok(api_.flightTime(), id), {}, false, {}};
        if (action == "set") {
            if (!control) return denied();
            if (!req.contains("seconds") || !req["seconds"].is_number())
                return {error("bad_request", "'flight_time set' needs a number field 'seconds'", id), {}, false, {}};
            return fromResult(api_.setFlightTime(req["seconds"], who(peer)));
        }
        return {error("bad_request", "flight_time action must be get or set, got '" + action + "'", id), {}, false, {}};
    }
    if (cmd == "map") {
        if (action != "save")
            return {error("bad_request", "map action must be save, got '" + action + "'", id), {}, false, {}};
        if (!control) return denied();
        if (!req.contains("path") || !req["path"].is_string())
            return {error("bad_request", "'map save' needs a string field 'path'", id), {}, false, {}};
        return fromResult(api_.saveMap(req["path"], who(peer)));
    }
    return {error("unknown_command", "unknown command '" + cmd + "' (status, watch, unwatch, poses, profile, flight_time, map)", id),
            {}, false, {}};
}

}  // namespace slamd
