// Fuzz target: one request line on slamd's control socket,
// CommandDispatcher::dispatch() (docs/protocol.md). The first byte picks
// whether the peer may use control commands. Oracle: dispatch() never throws
// and every reply is an object with a boolean "ok" that serialises.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "command_dispatcher.h"
#include "fuzz_check.h"

namespace {

using nlohmann::json;

// Answers like slamd's Manager in shape; refuses what a real one would.
class FakeApi : public slamd::ControlApi {
public:
    json status() override { return {{"state", "running"}, {"fps", 12.5}}; }
    json profile() override { return {{"active", active_}, {"mode", "auto"}}; }
    kpn::Result<json> setProfile(const std::string& name, const std::string&) override {
        if (name != "A" && name != "B" && name != "C") return kpn::Error("no profile named '" + name + "'");
        active_ = name;
        return profile();
    }
    kpn::Result<json> setAutomatic(const std::string&) override { return profile(); }
    json flightTime() override { return {{"required_flight_time_s", flight_}}; }
    kpn::Result<json> setFlightTime(double s, const std::string&) override {
        flight_ = s;
        return flightTime();
    }
    void saveMap(const std::string& path, const std::string&, Done done) override {
        if (path.find("..") != std::string::npos) return done(kpn::Error("path leaves the state folder"));
        done(json{{"path", "/state/" + path}});
    }
    kpn::Result<json> setMapMode(const std::string& mode, const std::string&) override {
        FUZZ_CHECK(mode == "localise" || mode == "build", "a map mode the dispatcher should have refused");
        return json{{"mode", mode}};
    }

private:
    std::string active_ = "A";
    double flight_ = 1140;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static FakeApi api;
    static slamd::CommandDispatcher dispatcher(api, slamd::AccessPolicy{{1000}, {}});
    const bool control = size > 0 && (data[0] & 1);
    const std::string line(reinterpret_cast<const char*>(data) + (size > 0 ? 1 : 0), size > 0 ? size - 1 : 0);
    slamd::PeerCredentials peer;
    peer.uid = control ? 1000 : 4242;
    peer.gid = 4243;
    peer.pid = 77;
    slamd::DispatchResult r;
    try {
        r = dispatcher.dispatch(line, peer);
    } catch (...) {
        FUZZ_CHECK(false, "dispatch() threw");
    }
    if (r.later) {  // a reply that comes later (map save): this fake answers at once
        int sent = 0;
        r.later([&](json reply) {
            r.reply = std::move(reply);
            ++sent;
        });
        FUZZ_CHECK(sent == 1, "a later reply sent other than once");
    }
    FUZZ_CHECK(r.reply.is_object() && r.reply.contains("ok") && r.reply["ok"].is_boolean(),
               "a reply without a boolean 'ok'");
    // As ControlServer sends it.
    (void)r.reply.dump(-1, ' ', false, json::error_handler_t::replace);
    if (r.watchRateHz) FUZZ_CHECK(*r.watchRateHz > 0 && *r.watchRateHz < 1e6, "a watch at an unusable rate");
    return 0;
}
