#pragma once
// Turns one request line into one reply object (docs/protocol.md): parses
// the JSON, checks the command and its arguments, enforces that control
// commands come from a permitted peer, and calls the ControlApi. Never
// throws: anything malformed becomes an error reply. A watch request is
// validated here and returned to the server, which owns the streaming, and
// so is a reply that comes later (`map save`).
// Thread-compatible.

#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "control_api.h"
#include "peer_auth.h"

namespace slamd {

struct DispatchResult {
    nlohmann::json reply;
    std::optional<double> watchRateHz;  // set: start (or re-rate) a watch
    bool unwatch = false;
    std::optional<bool> poses;  // set: start (true) or stop (false) the pose stream
    // Set: `reply` is not the answer; the caller calls later(send) once, and
    // send(answer) comes once, from any thread, when the work is done.
    using Send = std::function<void(nlohmann::json)>;
    std::function<void(Send)> later;
};

class CommandDispatcher {
public:
    CommandDispatcher(ControlApi& api, AccessPolicy policy) : api_(api), policy_(std::move(policy)) {}

    DispatchResult dispatch(const std::string& line, const PeerCredentials& peer);

    static nlohmann::json error(const std::string& code, const std::string& message,
                                const nlohmann::json& id = nullptr);

private:
    DispatchResult run(const nlohmann::json& req, const PeerCredentials& peer);

    ControlApi& api_;
    AccessPolicy policy_;
};

}  // namespace slamd
