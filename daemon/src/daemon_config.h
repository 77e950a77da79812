#pragma once
// slamd's configuration, parsed once into plain structs with defaults
// (config/slamd.conf lists every default as a commented line). Each module
// gets only its own section. Unknown keys and out-of-range values are errors
// naming the file, line and key.

#include <string>
#include <vector>

#include "battery_model.h"
#include "governor.h"
#include "ini_file.h"
#include "kpn/result.h"
#include "libcamera_source.h"
#include "policy_applier.h"
#include "replay_source.h"
#include "v4l2_source.h"

namespace slamd {

struct DaemonSection {
    // "kpn": the KPN SLAM network; "null": PassthroughBackend (no SLAM: it
    // only counts frames, for tests and for bringing up a camera).
    std::string backend = "kpn";
    double passthroughWorkMs = 0.0;
    // ORB-SLAM2-format camera settings for backend = kpn; empty: a replay
    // source's own calibration (live cameras need one).
    std::string calibration;
    // BoW vocabulary for relocalisation and loop closing (backend = kpn);
    // empty: the shipped one (slam::defaultVocabularyPath()); "none": run
    // without (no loop closing).
    std::string vocabulary;
    // backend = kpn: a keyframe when tracking keeps fewer than this share of
    // the reference keyframe's points (slam::TrackingParams::refRatio,
    // ORB-SLAM2's thRefRatio; not the DSE's keyframe_ratio, keyframes per frame).
    // 0.9 is ORB-SLAM2's; 0.75 measured 2.4x less CPU on EuRoC MH05 for a
    // similar ATE, but twice the error on slow close-range scenes.
    double refRatio = 0.9;
    std::string stateDir = "/var/lib/slam";
    std::string mapFile = "map.kmap";
    // A map saved by an earlier run (map_file at its stop, or slamctl map
    // save) to start in, relative paths under stateDir; empty: an empty map.
    // loadMapMissing says what an absent file means: "error" (refuse to
    // start) or "empty" (start with an empty map: load_map = map.kmap then
    // resumes the last run's map, and the first run has none).
    std::string loadMap;
    std::string loadMapMissing = "error";
    // "build": tracking extends the map; "localise": it only tracks and
    // relocalises in the loaded map (needs load_map to load one). slamctl
    // map localise | build switches at runtime.
    std::string mapMode = "build";
    // The map's bound in keyframes (0: none): at it, tracking goes on in
    // the map without extending it any more (status map.full).
    // About 0.11 MB a keyframe at 1000 features, 0.21 MB at 2000 on armhf
    // (0.20 and 0.45 MB on x86-64): 4000 keeps an XU4's 2 GB clear of the map.
    int maxKeyFrames = 4000;
    std::string trajectoryFile = "trajectory.txt";
    // Seconds between saves of map_file and trajectory_file while running
    // (0: only at the stop), so that a power cut loses at most that much.
    // A save is skipped while no frame was processed since the last one.
    int autosaveS = 60;
    int tickMs = 1000;
    std::string logLevel = "info";
    bool exitAtEnd = true;  // a replay that ends stops the daemon (as SIGTERM)
};

struct ProfilesSection {
    std::string file = "/etc/kpnslam/profiles/xu4.yaml";
    std::string kpnDir = "/etc/kpnslam/kpn";
    std::string initial;  // empty: the fastest
    bool foldCpus = false;
};

struct BatterySection {
    std::string source = "model";  // "model" or "sysfs"
    std::string sysfsRoot = "/sys";
    std::string supply = "BAT0";
    BatteryModelConfig model;
};

struct ControlSection {
    std::string socket = "/run/slam/slamd.sock";
    std::string group = "slam";
    int maxClients = 128;
    int socketMode = 0666;
};

struct DaemonConfig {
    std::string source = "v4l2";  // "v4l2", "libcamera", "replay"
    DaemonSection daemon;
    V4l2Config v4l2;
    LibcameraConfig libcamera;
    ReplayConfig replay;
    std::string replayPath;
    ProfilesSection profiles;
    GovernorConfig governor;
    bool governorManual = false;
    BatterySection battery;
    PolicyConfig policy;
    ControlSection control;
};

// Reads every section of `ini` (overrides already applied) into a config.
kpn::Result<DaemonConfig> parseDaemonConfig(IniFile& ini);

}  // namespace slamd
