#pragma once
// slamctl's side of the control socket: connect, send one request line,
// read reply lines. Blocking, with a timeout per read. Thread-compatible.

#include <string>

#include <nlohmann/json.hpp>

#include "kpn/result.h"

namespace slamd {

class CtlClient {
public:
    CtlClient() = default;
    ~CtlClient();
    CtlClient(const CtlClient&) = delete;
    CtlClient& operator=(const CtlClient&) = delete;

    kpn::Status connect(const std::string& path);
    kpn::Status send(const nlohmann::json& request);
    kpn::Status sendRaw(const std::string& bytes);
    // Next line parsed as JSON; timeoutMs < 0 waits forever.
    kpn::Result<nlohmann::json> readReply(int timeoutMs);

private:
    int fd_ = -1;
    std::string path_;
    std::string buf_;
};

}  // namespace slamd
