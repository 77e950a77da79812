// Manager's answers to the control socket (ControlApi).
#include <cmath>
#include <filesystem>

#include "kpn/log.h"
#include "manager.h"

namespace slamd {

using nlohmann::json;

namespace {

json optNum(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json profileJson(const Profile& p) {
    return {{"name", p.name},
            {"mapping", p.mapping},
            {"freq_khz", p.freqKhz},
            {"expected_fps", p.expectedFps},
            {"expected_power_w", p.expectedPowerW}};
}

}  // namespace

json Manager::autosaveJson() const {
    Autosaver::State a;
    if (autosaver_)
        a = autosaver_->state();
    else
        a.periodS = config_.daemon.autosaveS;
    return {{"period_s", a.periodS},
            {"saves", a.saves},
            {"failures", a.failures},
            {"last_s_ago", a.lastOkS ? json(clock_() - *a.lastOkS) : json(nullptr)},
            {"last_ms", a.saves ? json(a.lastDurationS * 1e3) : json(nullptr)},
            {"error", a.lastError.empty() ? json(nullptr) : json(a.lastError)},
            {"writing", a.writing},
            {"map_unchanged", unchangedMapSkips_.load()}};
}

json Manager::batteryJson() const {
    return {{"source", battery_->describe()},
            {"valid", lastBattery_.valid},
            {"remaining_wh", lastBattery_.valid ? json(lastBattery_.remainingWh) : json(nullptr)},
            {"percent", optNum(lastBattery_.capacityPercent)},
            {"voltage_v", optNum(lastBattery_.voltageV)},
            {"current_a", optNum(lastBattery_.currentA)},
            {"status", lastBattery_.status},
            {"problem", lastBattery_.problem}};
}

json Manager::status() {
    const BackendStats s = backend_->stats();
    const PumpStats ps = pump_ ? pump_->stats() : PumpStats{};
    json pose = nullptr;
    if (s.pose && s.pose->Twc) {
        pose = toJson(*s.pose->Twc);
        pose["frame_id"] = s.pose->frameId;
        pose["timestamp"] = s.pose->timestamp;
        pose["reset_counter"] = s.pose->resetCounter;
        // false: tracking has not placed the frames since (lost).
        pose["current"] = s.lastFrameId && *s.lastFrameId == s.pose->frameId;
    }
    json channels = json::array(), processes = json::array();
    for (const auto& c : s.channels)
        channels.push_back({{"name", c.name}, {"tokens", c.tokens}, {"fill", c.fill}, {"high_water", c.highWater},
                            {"capacity", c.capacity}, {"writer_blocked_s", c.writerBlockedS},
                            {"reader_blocked_s", c.readerBlockedS}});
    for (const auto& p : s.processes) {
        json waits = json::array();
        for (const auto& w : p.waits)
            waits.push_back({{"what", w.what}, {"producer", w.producer}, {"blocked_s", w.blockedS}});
        processes.push_back({{"name", p.name}, {"replica", p.replica}, {"cpus", p.cpus}, {"busy_s", p.busyS},
                             {"blocked_s", p.blockedS}, {"waits", waits}, {"serial_scopes", p.serialScopes},
                             {"serial_moved", p.serialMoved}, {"workers", p.workers}, {"worker_s", p.workerS}});
    }
    json bottleneck = nullptr;
    if (s.bottleneck)
        bottleneck = {{"name", s.bottleneck->name},
                      {"process", s.bottleneck->process},
                      {"busy_share", s.bottleneck->busyShare},
                      {"fifo_evidence", s.bottleneck->fifoEvidence},
                      {"input_bound", s.bottleneck->inputBound},
                      {"reason", s.bottleneck->reason},
                      {"window_s", s.bottleneck->windowS}};
    json clusters = json::array();
    if (applier_)
        for (const auto& c : applier_->readClusters())
            clusters.push_back({{"cluster", c.cluster}, {"method", c.method},
                                {"cur_khz", c.curKhz >= 0 ? json(c.curKhz) : json(nullptr)}});
    const GovernorDecision& d = governor_ ? governor_->last() : GovernorDecision{};
    return {{"state", stopped_ ? "stopped" : (governor_ ? "running" : "starting")},
            {"uptime_s", clock_() - startS_},
            {"backend", backend_->name()},
            {"tracking", s.trackingState},
            {"fps", s.fps},
            {"latency_ms", s.latencyS * 1e3},
            {"frames", {{"captured", ps.captured}, {"submitted", ps.submitted}, {"processed", s.framesProcessed},
                        {"dropped", ps.dropped}}},
            {"capture", {{"source", source_->describe()}, {"state", ps.state}, {"disconnects", ps.disconnects},
                         {"last_timestamp", ps.lastTimestamp}}},
            {"pose", pose},
            {"profile", profile()},
            {"governor", {{"mode", governor_ && governor_->manual() ? "manual" : "auto"},
                          {"reason", d.reason},
                          {"endurance_s", optNum(d.enduranceS)},
                          {"required_flight_time_s", governor_ ? governor_->requiredFlightTime() : 0.0}}},
            {"battery", batteryJson()},
            {"policy", {{"dry_run", applier_ && applier_->dryRun()},
                        {"clusters", clusters},
                        {"cpuset", applier_ ? json{{"version", applier_->cpuset().version()},
                                                   {"file", applier_->cpuset().file()},
                                                   {"error", applier_->cpusetError()}}
                                            : json(nullptr)},
                        {"cpufreq", applier_ ? json{{"error", applier_->cpufreqError()}} : json(nullptr)},
                        {"last_error", lastPolicyError_}}},
            {"mapping", s.mapping},
            {"map", {{"keyframes", s.mapKeyFrames ? json(*s.mapKeyFrames) : json(nullptr)},
                     {"points", s.mapPoints ? json(*s.mapPoints) : json(nullptr)},
                     {"loaded_from", s.mapLoadedFrom.empty() ? json(nullptr) : json(s.mapLoadedFrom)},
                     {"loaded_keyframes", s.mapLoadedKeyFrames},
                     {"loaded_points", s.mapLoadedPoints},
                     {"mode", s.localisationOnly ? json(*s.localisationOnly ? "localise" : "build") : json(nullptr)},
                     {"max_keyframes", s.mapMaxKeyFrames},
                     {"full", s.mapFull},
                     {"autosave", autosaveJson()}}},
            {"channels", channels},
            {"processes", processes},
            {"bottleneck", bottleneck}};
}

json Manager::profile() {
    json all = json::array();
    for (const auto& p : profiles_.profiles) all.push_back(profileJson(p));
    json r = {{"mode", governor_ && governor_->manual() ? "manual" : "auto"}, {"profiles", all}};
    r["active"] = applied_ >= 0 ? json(profiles_.profiles[static_cast<std::size_t>(applied_)].name) : json(nullptr);
    return r;
}

kpn::Result<json> Manager::setProfile(const std::string& name, const std::string& who) {
    if (!governor_) return kpn::Error("not running");
    const double now = clock_();
    auto d = governor_->setManual(name, who, now);
    if (!d) return d.error();
    KPN_LOG_INFO("control") << d->reason;
    if (d->changed) {
        if (auto st = applyProfile(d->profile); !st) {
            governor_->revert(applied_, st.error().message, now);
            return kpn::Error(st.error().message + "; still on profile " +
                              profiles_.profiles[static_cast<std::size_t>(applied_)].name);
        }
    }
    return profile();
}

kpn::Result<json> Manager::setAutomatic(const std::string& who) {
    if (!governor_) return kpn::Error("not running");
    governor_->setAutomatic(clock_());
    KPN_LOG_INFO("control") << "automatic profile selection resumed by " << who;
    tick();  // decide now rather than at the next timer tick
    return profile();
}

json Manager::flightTime() {
    return {{"required_flight_time_s", governor_ ? governor_->requiredFlightTime() : config_.governor.requiredFlightTimeS}};
}

kpn::Result<json> Manager::setFlightTime(double seconds, const std::string& who) {
    if (!governor_) return kpn::Error("not running");
    if (auto st = governor_->setRequiredFlightTime(seconds); !st) return st.error();
    config_.governor.requiredFlightTimeS = seconds;
    KPN_LOG_INFO("control") << "required flight time set to " << seconds << " s by " << who;
    tick();
    return flightTime();
}

kpn::Result<json> Manager::setMapMode(const std::string& mode, const std::string& who) {
    if (auto st = backend_->setLocalisationOnly(mode == "localise"); !st) return st.error();
    KPN_LOG_INFO("control") << (mode == "localise" ? "localisation only (the map is not extended)" : "building the map")
                            << " from the next frame, for " << who;
    return json{{"mode", mode}};
}

void Manager::saveMap(const std::string& path, const std::string& who, Done done) {
    auto full = statePath(path);
    if (!full) return done(full.error());
    if (mapSaving_) return done(kpn::Error("a map save is in progress already; ask again once it has replied"));
    // Sub-folders of the state directory are created on demand ("maps/m1.kmap").
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(*full).parent_path(), ec);
    if (mapSaveThread_.joinable()) mapSaveThread_.join();  // the previous save, done
    mapSaving_ = true;
    // The disk's time is spent here, off the event loop: clients, the
    // governor and the watchdog go on meanwhile.
    mapSaveThread_ = std::thread([this, full = *full, who, done = std::move(done)] {
        kpn::Status st;
        {
            std::lock_guard<std::mutex> lock(saveMutex_);  // not beside an autosave of the same file
            st = backend_->saveMap(full);
        }
        if (st)
            KPN_LOG_INFO("control") << "map saved to " << full << " for " << who;
        else
            KPN_LOG_WARN("control") << "map save for " << who << " failed: " << st.error().message;
        mapSaving_ = false;
        if (st)
            done(json{{"path", full}});
        else
            done(st.error());
    });
}

}  // namespace slamd
