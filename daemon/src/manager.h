#pragma once
// slamd's manager: owns the backend, the capture, the battery source, the
// governor and the policy applier, and answers the control socket. The
// event loop calls tick() periodically; everything here runs on the loop's
// thread (the capture thread only talks to the backend; saves run on
// threads of their own). Dependencies come in through the constructor, so
// tests assemble it from fakes.

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "autosaver.h"
#include "battery_source.h"
#include "control_api.h"
#include "daemon_config.h"
#include "frame_pump.h"
#include "frame_source.h"
#include "governor.h"
#include "mapping.h"
#include "policy_applier.h"
#include "pose_feed.h"
#include "profile_set.h"
#include "slam_backend.h"

namespace slamd {

class Manager : public ControlApi {
public:
    using Clock = std::function<double()>;  // monotonic seconds

    Manager(DaemonConfig config, ProfileSet profiles, std::unique_ptr<SlamBackend> backend,
            std::unique_ptr<FrameSource> source, std::unique_ptr<BatterySource> battery, Clock clock);
    ~Manager() override;

    // Loads every profile's mapping, applies the initial profile, starts the
    // backend and the capture thread.
    kpn::Status start();
    // Governor step: sample the battery, decide, apply a changed profile.
    void tick();
    // For WATCHDOG=1: the pipeline processed something since the last call,
    // or has nothing outstanding (a camera that is unplugged is not a hang).
    bool progressing();
    std::string summary() const;
    // Stops capture, drains the backend, writes the trajectory and the map.
    kpn::Status shutdown();
    // SIGHUP: governor settings and log level from a re-read configuration.
    void reload(const DaemonConfig& fresh);

    int captureEventFd() const { return pump_ ? pump_->eventFd() : -1; }
    void clearCaptureEvent() {
        if (pump_) pump_->clearEvent();
    }
    bool captureEnded() const { return pump_ && pump_->stats().ended; }
    // Every processed frame's pose event since the last call (the `poses`
    // stream); poseEventFd() polls readable when there are some.
    int poseEventFd() const { return poseFeed_.eventFd(); }
    std::vector<nlohmann::json> takePoseEvents();
    const DaemonConfig& config() const { return config_; }

    // ControlApi
    nlohmann::json status() override;
    nlohmann::json profile() override;
    kpn::Result<nlohmann::json> setProfile(const std::string& name, const std::string& who) override;
    kpn::Result<nlohmann::json> setAutomatic(const std::string& who) override;
    nlohmann::json flightTime() override;
    kpn::Result<nlohmann::json> setFlightTime(double seconds, const std::string& who) override;
    // On a thread of its own, one at a time (a second request meanwhile is
    // refused); the stop waits for it.
    void saveMap(const std::string& path, const std::string& who, Done done) override;
    kpn::Result<nlohmann::json> setMapMode(const std::string& mode, const std::string& who) override;

private:
    kpn::Status applyProfile(int index);
    void applyDecision(const GovernorDecision& d);
    kpn::Result<std::string> statePath(const std::string& path) const;
    // The trajectory and the map to their files in the state directory (at
    // the stop and by the autosaver), each attempted; the first error. A map
    // whose revision is the one last written, and whose file is still there,
    // is not written again (a map at its bound, localisation only: at 4000
    // keyframes a 260 MB file, whose rewrite at the stop could outlast the
    // unit's TimeoutStopSec on slow storage).
    kpn::Status writeStateFiles(bool logEach);
    nlohmann::json batteryJson() const;
    nlohmann::json autosaveJson() const;

    DaemonConfig config_;
    ProfileSet profiles_;
    PoseFeed poseFeed_;  // outlives the backend, which pushes into it
    std::unique_ptr<SlamBackend> backend_;
    std::unique_ptr<FrameSource> source_;
    std::unique_ptr<BatterySource> battery_;
    Clock clock_;
    std::unique_ptr<PolicyApplier> applier_;
    std::unique_ptr<Governor> governor_;
    std::unique_ptr<FramePump> pump_;
    std::mutex saveMutex_;  // one writer of the state files at a time (autosave, slamctl map save, stop)
    std::unique_ptr<Autosaver> autosaver_;
    std::thread mapSaveThread_;  // slamctl map save
    std::atomic<bool> mapSaving_{false};
    std::optional<uint64_t> savedMapRevision_;  // of the last map written (saveMutex_)
    std::atomic<uint64_t> unchangedMapSkips_{0};  // autosaves that left the map file as it was
    std::map<std::string, Mapping> mappings_;
    int applied_ = -1;  // profile the machine runs now
    std::string lastPolicyError_;
    BatterySample lastBattery_;
    double startS_ = 0.0;
    uint64_t lastProcessed_ = 0;
    bool stopped_ = false;
};

}  // namespace slamd
