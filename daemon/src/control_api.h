#pragma once
// What the control socket can ask of the daemon (implemented by Manager,
// by a fake in the tests). Replies are JSON objects; failures are errors
// with a message for the client. Called on the event-loop thread only.

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "kpn/result.h"

namespace slamd {

class ControlApi {
public:
    virtual ~ControlApi() = default;
    virtual nlohmann::json status() = 0;
    virtual nlohmann::json profile() = 0;
    virtual kpn::Result<nlohmann::json> setProfile(const std::string& name, const std::string& who) = 0;
    virtual kpn::Result<nlohmann::json> setAutomatic(const std::string& who) = 0;
    virtual nlohmann::json flightTime() = 0;
    virtual kpn::Result<nlohmann::json> setFlightTime(double seconds, const std::string& who) = 0;
    // Writing a map takes as long as the disk needs (seconds for a large
    // one on an SD card), so it does not hold up the caller, whose thread
    // serves every client, the governor and the watchdog: `done` is called
    // once, with the reply, from any thread (before saveMap returns when the
    // request is refused at once).
    using Done = std::function<void(kpn::Result<nlohmann::json>)>;
    virtual void saveMap(const std::string& path, const std::string& who, Done done) = 0;
    // "localise" (track without extending the map) or "build".
    virtual kpn::Result<nlohmann::json> setMapMode(const std::string& mode, const std::string& who) = 0;
};

}  // namespace slamd
