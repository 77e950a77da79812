#include "daemon_config.h"

#include "slam/module/tracking.h"

namespace slamd {

namespace {

// Runs the getters in order and stops at the first error.
#define TRY(expr)                     \
    do {                              \
        if (auto st_ = (expr); !st_) \
            return st_.error();       \
    } while (0)

kpn::Status readDaemon(IniFile& ini, DaemonConfig& c) {
    auto& d = c.daemon;
    TRY(ini.getChoice("daemon", "backend", d.backend, {"null", "kpn"}));
    TRY(ini.getDouble("daemon", "passthrough_work_ms", d.passthroughWorkMs, 0.0, 10000.0));
    TRY(ini.getString("daemon", "calibration", d.calibration));
    TRY(ini.getString("daemon", "vocabulary", d.vocabulary));
    TRY(ini.getDouble("daemon", "ref_ratio", d.refRatio, slam::kMinRefRatio, slam::kMaxRefRatio));
    TRY(ini.getString("daemon", "state_dir", d.stateDir));
    TRY(ini.getString("daemon", "map_file", d.mapFile));
    TRY(ini.getString("daemon", "load_map", d.loadMap));
    TRY(ini.getChoice("daemon", "load_map_missing", d.loadMapMissing, {"error", "empty"}));
    TRY(ini.getChoice("daemon", "map_mode", d.mapMode, {"build", "localise"}));
    TRY(ini.getInt("daemon", "max_keyframes", d.maxKeyFrames, 0, 1000000));
    if (d.maxKeyFrames > 0 && d.maxKeyFrames < slam::kMinMapKeyFrames)
        return kpn::Error(ini.name() + ": key 'daemon.max_keyframes': expected 0 (no bound) or at least " +
                          std::to_string(slam::kMinMapKeyFrames) + ", got " + std::to_string(d.maxKeyFrames));
    TRY(ini.getString("daemon", "trajectory_file", d.trajectoryFile));
    TRY(ini.getInt("daemon", "autosave_s", d.autosaveS, 0, 86400));
    TRY(ini.getInt("daemon", "tick_ms", d.tickMs, 10, 60000));
    TRY(ini.getChoice("daemon", "log_level", d.logLevel, {"debug", "info", "warning", "error"}));
    TRY(ini.getBool("daemon", "exit_at_end", d.exitAtEnd));
    return {};
}

kpn::Status readCapture(IniFile& ini, DaemonConfig& c) {
    TRY(ini.getChoice("capture", "source", c.source, {"v4l2", "libcamera", "replay"}));
    auto& v = c.v4l2;
    TRY(ini.getString("v4l2", "device", v.device));
    TRY(ini.getInt("v4l2", "width", v.width, 16, 8192));
    TRY(ini.getInt("v4l2", "height", v.height, 16, 8192));
    TRY(ini.getDouble("v4l2", "fps", v.fps, 1.0, 1000.0));
    TRY(ini.getList("v4l2", "formats", v.formats));
    for (const auto& f : v.formats)
        if (f != "GREY" && f != "YUYV" && f != "MJPG")
            return kpn::Error(ini.name() + ": key 'v4l2.formats': '" + f + "' is not one of GREY, YUYV, MJPG");
    TRY(ini.getInt("v4l2", "buffers", v.buffers, 2, 32));
    TRY(ini.getInt("v4l2", "reopen_ms", v.reopenIntervalMs, 10, 60000));
    auto& l = c.libcamera;
    TRY(ini.getString("libcamera", "camera_id", l.cameraId));
    TRY(ini.getInt("libcamera", "width", l.width, 16, 8192));
    TRY(ini.getInt("libcamera", "height", l.height, 16, 8192));
    TRY(ini.getList("libcamera", "formats", l.formats));
    for (const auto& f : l.formats)
        if (f != "R8" && f != "YUV420" && f != "NV12")
            return kpn::Error(ini.name() + ": key 'libcamera.formats': '" + f + "' is not one of R8, YUV420, NV12");
    TRY(ini.getInt("libcamera", "buffers", l.buffers, 2, 32));
    TRY(ini.getInt("libcamera", "reopen_ms", l.reopenIntervalMs, 10, 60000));
    TRY(ini.getString("replay", "path", c.replayPath));
    TRY(ini.getDouble("replay", "rate", c.replay.rate, 0.0, 100.0));
    if (c.source == "replay" && c.replayPath.empty())
        return kpn::Error(ini.name() + ": key 'replay.path': required when capture.source = replay");
    return {};
}

kpn::Status readPolicy(IniFile& ini, DaemonConfig& c) {
    auto& p = c.profiles;
    TRY(ini.getString("profiles", "file", p.file));
    TRY(ini.getString("profiles", "kpn_dir", p.kpnDir));
    TRY(ini.getString("profiles", "initial", p.initial));
    TRY(ini.getBool("profiles", "fold_cpus", p.foldCpus));
    auto& g = c.governor;
    std::string mode = "auto";
    TRY(ini.getChoice("governor", "mode", mode, {"auto", "manual"}));
    c.governorManual = mode == "manual";
    TRY(ini.getDouble("governor", "required_flight_time_s", g.requiredFlightTimeS, 0.0, 86400.0));
    TRY(ini.getDouble("governor", "upgrade_margin_s", g.upgradeMarginS, 0.0, 86400.0));
    TRY(ini.getDouble("governor", "upgrade_delay_s", g.upgradeDelayS, 0.0, 3600.0));
    TRY(ini.getDouble("governor", "downgrade_delay_s", g.downgradeDelayS, 0.0, 3600.0));
    TRY(ini.getDouble("governor", "min_dwell_s", g.minDwellS, 0.0, 3600.0));
    TRY(ini.getDouble("governor", "invalid_delay_s", g.invalidDelayS, 0.0, 3600.0));
    auto& b = c.battery;
    TRY(ini.getChoice("battery", "source", b.source, {"model", "sysfs"}));
    TRY(ini.getString("battery", "sysfs_root", b.sysfsRoot));
    TRY(ini.getString("battery", "supply", b.supply));
    TRY(ini.getDouble("battery", "capacity_mah", b.model.capacityMah, 1.0, 1e6));
    TRY(ini.getDouble("battery", "voltage_v", b.model.voltageV, 0.1, 1000.0));
    TRY(ini.getDouble("battery", "motor_power_w", b.model.motorPowerW, 0.0, 100000.0));
    TRY(ini.getDouble("battery", "initial_percent", b.model.initialPercent, 0.0, 100.0));
    g.motorPowerW = b.model.motorPowerW;
    auto& a = c.policy;
    TRY(ini.getString("policy", "sysfs_root", a.sysfsRoot));
    TRY(ini.getString("policy", "cgroup_root", a.cgroupRoot));
    TRY(ini.getString("policy", "cgroup_path", a.cgroupPath));
    TRY(ini.getBool("policy", "cpufreq", a.cpufreq));
    TRY(ini.getBool("policy", "cpuset", a.cpuset));
    TRY(ini.getBool("policy", "dry_run", a.dryRun));
    return {};
}

kpn::Status readControl(IniFile& ini, DaemonConfig& c) {
    auto& k = c.control;
    TRY(ini.getString("control", "socket", k.socket));
    TRY(ini.getString("control", "group", k.group));
    TRY(ini.getInt("control", "max_clients", k.maxClients, 1, 4096));
    TRY(ini.getInt("control", "socket_mode", k.socketMode, 0, 0777));
    if (k.socket.empty() || k.socket.size() >= 108)
        return kpn::Error(ini.name() + ": key 'control.socket': expected a path shorter than 108 bytes");
    return {};
}

}  // namespace

kpn::Result<DaemonConfig> parseDaemonConfig(IniFile& ini) {
    DaemonConfig c;
    TRY(readDaemon(ini, c));
    TRY(readCapture(ini, c));
    TRY(readPolicy(ini, c));
    TRY(readControl(ini, c));
    TRY(ini.checkAllUsed());
    return c;
}

#undef TRY

}  // namespace slamd
