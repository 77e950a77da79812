#pragma once
// What the control socket can ask of the daemon (implemented by Manager,
// by a fake in the tests). Replies are JSON objects; failures are errors
// with a message for the client. Called on the event-loop thread only.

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
    virtual kpn::Result<nlohmann::json> saveMap(const std::string& path, const std::string& who) = 0;
    // "localise" (track without extending the map) or "build".
    virtual kpn::Result<nlohmann::json> setMapMode(const std::string& mode, const std::string& who) = 0;
};

}  // namespace slamd
