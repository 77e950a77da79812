#include "manager.h"

#include <sched.h>

#include <filesystem>

#include "kpn/log.h"

namespace slamd {

namespace {

std::vector<int> allowedCpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) == 0)
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

}  // namespace

Manager::Manager(DaemonConfig config, ProfileSet profiles, std::unique_ptr<SlamBackend> backend,
                 std::unique_ptr<FrameSource> source, std::unique_ptr<BatterySource> battery, Clock clock)
    : config_(std::move(config)),
      profiles_(std::move(profiles)),
      backend_(std::move(backend)),
      source_(std::move(source)),
      battery_(std::move(battery)),
      clock_(std::move(clock)) {
    if (backend_) backend_->setPoseFeed(&poseFeed_);
}

std::vector<nlohmann::json> Manager::takePoseEvents() {
    std::vector<nlohmann::json> out;
    for (const PoseEvent& e : poseFeed_.drain()) out.push_back(toJson(e));
    return out;
}

Manager::~Manager() {
    if (!stopped_) (void)shutdown();
}

kpn::Status Manager::start() {
    startS_ = clock_();
    const std::vector<int> allowed = allowedCpus();
    for (const auto& p : profiles_.profiles) {
        if (mappings_.count(p.mapping)) continue;
        auto m = loadMapping(config_.profiles.kpnDir, p.mapping);
        if (!m) return kpn::Error(m.error()).context("profile " + p.name);
        mappings_[p.mapping] = config_.profiles.foldCpus ? foldMapping(*m, allowed) : *m;
    }
    int initial = profiles_.bySpeed().front();
    if (!config_.profiles.initial.empty()) {
        initial = profiles_.find(config_.profiles.initial);
        if (initial < 0)
            return kpn::Error("profiles.initial: no profile named '" + config_.profiles.initial + "' in " +
                              profiles_.source);
    }
    applier_ = std::make_unique<PolicyApplier>(config_.policy, profiles_.clusters);
    const Profile& p = profiles_.profiles[static_cast<std::size_t>(initial)];
    if (auto st = backend_->start(mappings_.at(p.mapping)); !st) return kpn::Error(st.error()).context("backend");
    // The threads exist now; pin them and set the clocks.
    const auto pin = [this](const Mapping& m) { return backend_->setAffinity(m); };
    auto applied = applier_->apply(p, mappings_.at(p.mapping), pin);
    if (!applied && applier_->failedStep() == PolicyApplier::Step::Cpuset) {
        // A cpuset the kernel refuses (not really delegated, a CPU outside
        // the parent's set) is no reason to stay on the ground: run without
        // it, threads pinned one by one, and say so in status.
        lastPolicyError_ = applied.error().message;
        applier_->disableCpuset(applied.error().message);
        KPN_LOG_ERROR("manager") << "starting without the cgroup cpuset: " << applied.error().message;
        applied = applier_->apply(p, mappings_.at(p.mapping), pin);
    }
    if (!applied && applier_->failedStep() == PolicyApplier::Step::Cpufreq) {
        // Likewise a cpufreq policy that is absent or refuses the profile's
        // frequency at start: SLAM runs at the clocks the kernel's governor
        // picks (so the profiles' power figures do not hold), status says why.
        lastPolicyError_ = applied.error().message;
        applier_->disableCpufreq(applied.error().message);
        KPN_LOG_ERROR("manager") << "starting without frequency control: " << applied.error().message;
        applied = applier_->apply(p, mappings_.at(p.mapping), pin);
    }
    if (!applied) return applied;
    applied_ = initial;
    battery_->setLoadPower(p.expectedPowerW, startS_);
    governor_ = std::make_unique<Governor>(profiles_, config_.governor, initial, startS_);
    if (config_.governorManual) (void)governor_->setManual(p.name, "configuration", startS_);
    pump_ = std::make_unique<FramePump>(*source_, *backend_);
    if (auto st = pump_->start(); !st) return kpn::Error(st.error()).context("capture");
    // A map loaded from map_file itself is on disk as it is: an autosave
    // need not write it before it changes (a large map in localisation only).
    if (const BackendStats bs = backend_->stats(); !bs.mapLoadedFrom.empty()) {
        auto mapPath = statePath(config_.daemon.mapFile);
        if (mapPath && *mapPath == bs.mapLoadedFrom) savedMapRevision_ = bs.mapRevision;
    }
    autosaver_ = std::make_unique<Autosaver>(config_.daemon.autosaveS, [this] { return writeStateFiles(false); });
    KPN_LOG_INFO("manager") << "running: " << source_->describe() << " -> " << backend_->name() << ", profile "
                            << p.name << ", battery " << battery_->describe()
                            << (config_.daemon.autosaveS > 0
                                    ? ", saving the map and trajectory every " + std::to_string(config_.daemon.autosaveS) + " s"
                                    : std::string(", no autosave"));
    return {};
}

kpn::Status Manager::applyProfile(int index) {
    const Profile& p = profiles_.profiles[static_cast<std::size_t>(index)];
    const Mapping& target = mappings_.at(p.mapping);
    const Mapping& current = mappings_.at(profiles_.profiles[static_cast<std::size_t>(applied_)].mapping);
    const bool repin = target.sameTopology(current);
    auto pin = [this, repin](const Mapping& m) { return repin ? backend_->setAffinity(m) : backend_->reconfigure(m); };
    auto st = applier_->apply(p, target, pin);
    if (st) {
        applied_ = index;
        lastPolicyError_.clear();
        battery_->setLoadPower(p.expectedPowerW, clock_());
        return st;
    }
    lastPolicyError_ = st.error().message;
    // Put the last good profile back, so a half-applied one does not linger.
    const Profile& good = profiles_.profiles[static_cast<std::size_t>(applied_)];
    if (auto back = applier_->apply(good, current, [this, repin](const Mapping& m) {
            return repin ? backend_->setAffinity(m) : backend_->reconfigure(m);
        });
        !back)
        KPN_LOG_ERROR("manager") << "restoring profile " << good.name << " failed too: " << back.error().message;
    return st;
}

void Manager::applyDecision(const GovernorDecision& d) {
    if (!d.changed) return;
    KPN_LOG_INFO("governor") << d.reason;
    if (auto st = applyProfile(d.profile); !st) governor_->revert(applied_, st.error().message, clock_());
}

void Manager::tick() {
    if (!governor_ || stopped_) return;
    const double now = clock_();
    lastBattery_ = battery_->sample(now);
    applyDecision(governor_->update(lastBattery_, now));
    if (autosaver_) autosaver_->tick(now, backend_->stats().framesProcessed);
}

bool Manager::progressing() {
    const BackendStats s = backend_->stats();
    const bool advanced = s.framesProcessed != lastProcessed_;
    lastProcessed_ = s.framesProcessed;
    return advanced || s.framesSubmitted == s.framesProcessed;
}

std::string Manager::summary() const {
    if (!governor_) return "starting";
    const BackendStats s = backend_->stats();
    const PumpStats ps = pump_->stats();
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s, %.1f fps, %llu frames, %llu dropped, profile %s (%s), capture %s",
                  s.trackingState.c_str(), s.fps, static_cast<unsigned long long>(s.framesProcessed),
                  static_cast<unsigned long long>(ps.dropped),
                  profiles_.profiles[static_cast<std::size_t>(applied_)].name.c_str(),
                  governor_->manual() ? "manual" : "auto", ps.state.c_str());
    return buf;
}

kpn::Status Manager::shutdown() {
    if (stopped_) return {};
    stopped_ = true;
    if (autosaver_) autosaver_->stop();
    if (mapSaveThread_.joinable()) mapSaveThread_.join();  // a slamctl map save in flight ends first
    if (pump_) pump_->stop();
    kpn::Status first;
    if (auto st = backend_->drainAndStop(); !st) first = st;
    if (!pump_) return first;  // never started: nothing to write
    // The run in one line, for the journal (and for the end-to-end tests,
    // which hold a trajectory against the frames that reached SLAM).
    {
        const BackendStats s = backend_->stats();
        const PumpStats ps = pump_->stats();
        auto line = KPN_LOG_INFO("manager");
        line << "run: " << ps.captured << " frames captured, " << ps.dropped << " dropped while the backend was busy, "
             << s.framesProcessed << " processed, " << ps.disconnects << " camera losses";
        if (s.mapKeyFrames) line << "; map of " << *s.mapKeyFrames << " keyframes, " << s.mapPoints.value_or(0) << " points";
    }
    if (auto st = writeStateFiles(true); !st && first) first = st;
    return first;
}

kpn::Status Manager::writeStateFiles(bool logEach) {
    std::lock_guard<std::mutex> lock(saveMutex_);
    // Read before the map is encoded: an edit in between is written now and
    // again next time, never lost.
    const std::optional<uint64_t> revision = backend_->stats().mapRevision;
    const bool mapWritten = revision && savedMapRevision_ == revision;
    struct File {
        const std::string& name;
        bool isMap;
    };
    kpn::Status first;
    for (const File& f : {File{config_.daemon.trajectoryFile, false}, File{config_.daemon.mapFile, true}}) {
        auto path = statePath(f.name);
        // A map written at this revision is left alone while its file is
        // there; one removed or moved away (copied off the board) is written
        // again.
        std::error_code ec;
        if (f.isMap && mapWritten && path && std::filesystem::is_regular_file(*path, ec)) {
            ++unchangedMapSkips_;
            if (logEach) KPN_LOG_INFO("manager") << "map unchanged since it was written: left " << *path << " as it is";
            continue;
        }
        kpn::Status st = !path       ? kpn::Status(path.error())
                         : f.isMap   ? backend_->saveMap(*path)
                                     : backend_->writeTrajectory(*path);
        if (!st) {
            if (logEach) KPN_LOG_ERROR("manager") << st.error().message;
            if (first) first = st;
        } else {
            if (f.isMap) savedMapRevision_ = revision;
            if (logEach) KPN_LOG_INFO("manager") << "wrote " << *path;
        }
    }
    return first;
}

void Manager::reload(const DaemonConfig& fresh) {
    if (!governor_) return;
    const double now = clock_();
    const bool manual = governor_->manual();
    const int current = governor_->current();
    governor_ = std::make_unique<Governor>(profiles_, fresh.governor, current, now);
    if (manual) (void)governor_->setManual(profiles_.profiles[static_cast<std::size_t>(current)].name, "reload", now);
    config_.governor = fresh.governor;
    if (autosaver_ && fresh.daemon.autosaveS != config_.daemon.autosaveS) {
        autosaver_->setPeriod(fresh.daemon.autosaveS);
        config_.daemon.autosaveS = fresh.daemon.autosaveS;
        KPN_LOG_INFO("manager") << "reload: "
                                << (fresh.daemon.autosaveS > 0
                                        ? "saving the map and trajectory every " + std::to_string(fresh.daemon.autosaveS) + " s"
                                        : std::string("autosave off"));
    }
    if (fresh.source != config_.source || fresh.control.socket != config_.control.socket ||
        fresh.daemon.backend != config_.daemon.backend || fresh.profiles.file != config_.profiles.file)
        KPN_LOG_WARN("manager") << "reload: capture, backend, socket and profile file changes need a restart";
    KPN_LOG_INFO("manager") << "configuration reloaded; required flight time "
                            << fresh.governor.requiredFlightTimeS << " s";
}

kpn::Result<std::string> Manager::statePath(const std::string& path) const {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(config_.daemon.stateDir).lexically_normal();
    fs::path p(path);
    for (const auto& part : p)
        if (part == "..") return kpn::Error("path '" + path + "': '..' is not allowed");
    if (p.is_relative()) p = dir / p;
    p = p.lexically_normal();
    const auto rel = p.lexically_relative(dir);
    if (rel.empty() || *rel.begin() == "..")
        return kpn::Error("path '" + path + "': must lie under the state directory " + dir.string());
    return p.string();
}

}  // namespace slamd
