// slamd.conf parsing, the profile format v1 loader and topology placements.
#include <gtest/gtest.h>

#include <sstream>

#include "daemon_config.h"
#include "mapping.h"
#include "profile_set.h"
#include "temp_dir.h"

namespace slamd {
namespace {

using test::TempDir;

std::string sourceDir() {
    const char* s = std::getenv("KPNSLAM_SOURCE_DIR");
    return s ? s : KPNSLAM_SOURCE_DIR;
}

TEST(DaemonConfig, ShippedFileParsesToTheDefaults) {
    auto ini = IniFile::load(sourceDir() + "/config/slamd.conf");
    ASSERT_TRUE(ini) << ini.error().message;
    auto c = parseDaemonConfig(*ini);
    ASSERT_TRUE(c) << c.error().message;
    const DaemonConfig d;
    // Every line of the shipped file is a commented default, so it must give
    // exactly the built-in defaults.
    EXPECT_EQ(c->source, d.source);
    EXPECT_EQ(c->daemon.stateDir, d.daemon.stateDir);
    EXPECT_EQ(c->control.socket, d.control.socket);
    EXPECT_EQ(c->v4l2.formats, d.v4l2.formats);
    EXPECT_DOUBLE_EQ(c->governor.requiredFlightTimeS, d.governor.requiredFlightTimeS);
    EXPECT_DOUBLE_EQ(c->battery.model.motorPowerW, 71.0);
}

TEST(DaemonConfig, ShippedDefaultsAreTheCommentedValues) {
    // Uncomment every "# key = value" line: the result must parse and equal the defaults.
    std::string text = TempDir::read(sourceDir() + "/config/slamd.conf"), out;
    std::istringstream in(text);
    std::string line;
    int keys = 0;
    while (std::getline(in, line)) {
        if (line.rfind("# ", 0) == 0 && line.find(" = ") != std::string::npos && line.find(' ', 2) > line.find(" = ") - 1) {
            line = line.substr(2);
            ++keys;
        }
        out += line + "\n";
    }
    EXPECT_GT(keys, 40);
    auto ini = IniFile::parse(out, "uncommented slamd.conf");
    ASSERT_TRUE(ini) << ini.error().message;
    auto c = parseDaemonConfig(*ini);
    ASSERT_TRUE(c) << c.error().message;
    const DaemonConfig d;
    EXPECT_EQ(c->daemon.backend, d.daemon.backend);
    EXPECT_EQ(c->daemon.tickMs, d.daemon.tickMs);
    EXPECT_DOUBLE_EQ(c->daemon.refRatio, d.daemon.refRatio);
    EXPECT_EQ(c->daemon.loadMap, "");
    EXPECT_EQ(c->daemon.loadMapMissing, d.daemon.loadMapMissing);
    EXPECT_EQ(c->daemon.mapMode, "build");
    EXPECT_EQ(c->daemon.maxKeyFrames, d.daemon.maxKeyFrames);
    EXPECT_EQ(c->v4l2.device, d.v4l2.device);
    EXPECT_EQ(c->v4l2.width, d.v4l2.width);
    EXPECT_EQ(c->libcamera.formats, d.libcamera.formats);
    EXPECT_EQ(c->profiles.file, d.profiles.file);
    EXPECT_DOUBLE_EQ(c->governor.minDwellS, d.governor.minDwellS);
    EXPECT_DOUBLE_EQ(c->governor.upgradeMarginS, d.governor.upgradeMarginS);
    EXPECT_EQ(c->battery.source, d.battery.source);
    EXPECT_DOUBLE_EQ(c->battery.model.capacityMah, d.battery.model.capacityMah);
    EXPECT_EQ(c->policy.cgroupRoot, d.policy.cgroupRoot);
    EXPECT_EQ(c->control.socketMode, d.control.socketMode);
    EXPECT_EQ(c->control.group, d.control.group);
}

TEST(DaemonConfig, UnknownKeyNamesFileLineAndKey) {
    auto ini = IniFile::parse("[governor]\nmin_dwell_s = 5\nmin_dwel_s = 3\n", "slamd.conf");
    ASSERT_TRUE(ini);
    auto c = parseDaemonConfig(*ini);
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().message, "slamd.conf:3: key 'governor.min_dwel_s': unknown key");
}

TEST(DaemonConfig, OutOfRangeAndBadValuesNameTheKey) {
    struct Case {
        std::string text, expect;
    } cases[] = {
        {"[daemon]\ntick_ms = 0\n", "slamd.conf:2: key 'daemon.tick_ms': expected an integer in [10, 60000], got '0'"},
        {"[governor]\nrequired_flight_time_s = -5\n", "key 'governor.required_flight_time_s': expected a number"},
        {"[capture]\nsource = webcam\n", "key 'capture.source': expected one of v4l2, libcamera, replay, got 'webcam'"},
        {"[policy]\ncpufreq = maybe\n", "key 'policy.cpufreq': expected true or false"},
        {"[v4l2]\nformats = GREY, RGB3\n", "key 'v4l2.formats': 'RGB3' is not one of GREY, YUYV, MJPG"},
        {"[capture]\nsource = replay\n", "key 'replay.path': required when capture.source = replay"},
        {"[battery]\nvoltage_v = 0\n", "key 'battery.voltage_v'"},
        {"[daemon]\nref_ratio = 1.5\n", "key 'daemon.ref_ratio': expected a number in [0.05, 1], got '1.5'"},
        {"[daemon]\nload_map_missing = ignore\n",
         "key 'daemon.load_map_missing': expected one of error, empty, got 'ignore'"},
        {"[libcamera]\nreopen_ms = 5\n", "key 'libcamera.reopen_ms': expected an integer in [10, 60000], got '5'"},
        {"[daemon]\nmap_mode = frozen\n", "key 'daemon.map_mode': expected one of build, localise, got 'frozen'"},
        {"[daemon]\nmax_keyframes = 5\n",
         "slamd.conf: key 'daemon.max_keyframes': expected 0 (no bound) or at least 10, got 5"},
        {"[daemon]\nmax_keyframes = -1\n", "key 'daemon.max_keyframes': expected an integer in [0, 1000000]"},
    };
    for (const auto& c : cases) {
        auto ini = IniFile::parse(c.text, "slamd.conf");
        ASSERT_TRUE(ini) << c.text;
        auto r = parseDaemonConfig(*ini);
        ASSERT_FALSE(r) << c.text;
        EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << r.error().message;
    }
}

TEST(DaemonConfig, SyntaxErrorsNameTheLine) {
    auto a = IniFile::parse("[daemon\n", "f.conf");
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error().message, "f.conf:1: expected '[section]', got '[daemon'");
    auto b = IniFile::parse("backend = null\n", "f.conf");
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().message.find("f.conf:1: key 'backend' outside of any [section]"), std::string::npos);
    auto c = IniFile::parse("[daemon]\nbackend\n", "f.conf");
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("f.conf:2: expected 'key = value'"), std::string::npos);
    auto d = IniFile::parse("[daemon]\nbackend = null\nbackend = kpn\n", "f.conf");
    ASSERT_FALSE(d);
    EXPECT_NE(d.error().message.find("given twice"), std::string::npos);
}

TEST(DaemonConfig, CommandLineOverridesWin) {
    auto ini = IniFile::parse("[replay]\nrate = 2\n", "f.conf");
    ASSERT_TRUE(ini);
    ASSERT_TRUE(ini->set("replay.rate=0"));
    ASSERT_TRUE(ini->set("capture.source=replay"));
    ASSERT_TRUE(ini->set("replay.path=synthetic:room_short"));
    auto c = parseDaemonConfig(*ini);
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_DOUBLE_EQ(c->replay.rate, 0.0);
    EXPECT_EQ(c->replayPath, "synthetic:room_short");
    EXPECT_FALSE(ini->set("no-dot=1"));
    ASSERT_TRUE(ini->set("bogus.key=1"));
    auto bad = parseDaemonConfig(*ini);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message, "command line: key 'bogus.key': unknown key");
}

// The shipped file is slam-dse predict's choice on the XU4 model (test_dse_shipped
// reruns the command in its header); these are the values it wrote.
TEST(Profiles, ShippedXu4FileHasTheDseChoice) {
    auto p = loadProfiles(sourceDir() + "/config/profiles/xu4.yaml");
    ASSERT_TRUE(p) << p.error().message;
    EXPECT_EQ(p->platform, "odroid-xu4");
    ASSERT_EQ(p->clusters.size(), 2u);
    ASSERT_EQ(p->profiles.size(), 3u);
    const Profile& a = p->profiles[static_cast<std::size_t>(p->find("A"))];
    EXPECT_EQ(a.mapping, "map3");
    EXPECT_EQ(a.freqKhz.at("big"), 2000000);
    EXPECT_EQ(a.freqKhz.at("little"), 1000000);
    EXPECT_DOUBLE_EQ(a.expectedFps, 18.36);
    EXPECT_DOUBLE_EQ(a.expectedPowerW, 11.03);
    EXPECT_EQ(p->bySpeed(), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(p->mostFrugal(), p->find("C"));
    EXPECT_EQ(p->allCpus(), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(Profiles, ErrorsNameFileAndKey) {
    TempDir t;
    const std::string head =
        "version: 1\nplatform:\n  name: x\n  clusters:\n    big: {cpus: [1], cpufreq_policy: policy1}\nprofiles:\n";
    struct Case {
        std::string body, expect;
    } cases[] = {
        {"  - {name: A, mapping: m, freq_khz: {big: 100000}, expected_fps: 0, expected_power_w: 1}\n",
         "key 'profiles[0].expected_fps' (line 7): expected a number in (0, 1000]"},
        {"  - {name: A, mapping: m, freq_khz: {}, expected_fps: 1, expected_power_w: 1}\n",
         "key 'profiles[0].freq_khz.big'"},
        {"  - {name: A, mapping: m, freq_khz: {big: 1, little: 5}, expected_fps: 1, expected_power_w: 1}\n",
         "key 'profiles[0].freq_khz.big'"},
        {"  - {name: A, mapping: m, freq_khz: {big: 100000, huge: 100000}, expected_fps: 1, expected_power_w: 1}\n",
         "key 'profiles[0].freq_khz.huge' (line 7): no such cluster"},
        {"  - {name: A, mapping: m, freq_khz: {big: 100000}, expected_fps: 1, expected_power_w: 1, colour: red}\n",
         "key 'profiles[0].colour' (line 7): unknown key"},
        {"  - {name: A, mapping: m, freq_khz: {big: 100000}, expected_fps: 1, expected_power_w: 1}\n"
         "  - {name: A, mapping: m, freq_khz: {big: 100000}, expected_fps: 2, expected_power_w: 1}\n",
         "key 'profiles[1].name' (line 8): duplicate profile name 'A'"},
        // Keys that are not names (tests/fuzz/fuzz_camera_input found the
        // first: the conversion's exception escaped loadProfiles()).
        {"  - {name: A, mapping: m, freq_khz: {[big]: 100000}, expected_fps: 1, expected_power_w: 1}\n",
         "key 'profiles[0].freq_khz' (line 7): expected cluster names as keys"},
        {"  - {[name]: A, mapping: m, freq_khz: {big: 100000}, expected_fps: 1, expected_power_w: 1}\n",
         "key 'profiles[0]' (line 7): expected key names"},
    };
    for (const auto& c : cases) {
        const std::string path = t.write("p.yaml", head + c.body);
        auto p = loadProfiles(path);
        ASSERT_FALSE(p) << c.body;
        EXPECT_NE(p.error().message.find(path + ": " + c.expect), std::string::npos) << p.error().message;
    }
    const std::string clusterKey = t.write(
        "k.yaml", "version: 1\nplatform:\n  name: x\n  clusters:\n    [big]: {cpus: [1], cpufreq_policy: policy1}\n");
    auto k = loadProfiles(clusterKey);
    ASSERT_FALSE(k);
    EXPECT_NE(k.error().message.find(clusterKey + ": key 'platform.clusters' (line 5): expected cluster names as keys"),
              std::string::npos)
        << k.error().message;
    const std::string v2 = t.write("v2.yaml", "version: 2\n");
    auto p = loadProfiles(v2);
    ASSERT_FALSE(p);
    EXPECT_NE(p.error().message.find("key 'version' (line 1): expected 1 (profile format v1)"), std::string::npos)
        << p.error().message;
    EXPECT_NE(loadProfiles(t / "absent.yaml").error().message.find("cannot open profile file"), std::string::npos);
}

TEST(Mapping, ReadsPlacementPerReplicaAndFolds) {
    TempDir t;
    t.write("map3.yaml",
            "processes:\n"
            "  - {name: LI, type: load_images, cores: [4]}\n"
            "  - {name: T, type: tracking, replicas: 3, cores: [[5],[0],[2]]}\n"
            "  - {name: LM, type: local_mapping, replicas: 2, cores: [6, 7]}\n"
            "channels: [{from: LI.out, to: T.in, capacity: 8}]\n");
    auto m = loadMapping(t.path(), "map3");
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->replicas("T"), 3);
    EXPECT_EQ(m->replicas("LM"), 2);
    ASSERT_EQ(m->pins.size(), 6u);
    EXPECT_EQ(m->pins[2].cpus, std::vector<int>{0});
    EXPECT_EQ(m->pins[4].cpus, (std::vector<int>{6, 7}));
    EXPECT_EQ(m->allCpus(), (std::vector<int>{0, 2, 4, 5, 6, 7}));
    const Mapping f = foldMapping(*m, {0, 1});
    EXPECT_EQ(f.pins[0].cpus, std::vector<int>{0});  // 4 mod 2 = 0
    EXPECT_EQ(f.pins[1].cpus, std::vector<int>{1});  // 5 mod 2 = 1
    EXPECT_TRUE(f.sameTopology(*m));

    t.write("bad.yaml", "processes:\n  - {name: T, replicas: 2, cores: [[1]]}\n");
    auto bad = loadMapping(t.path(), "bad");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("key 'processes[0].cores' (line 2): expected 2 CPU lists, one per replica"),
              std::string::npos)
        << bad.error().message;
    auto absent = loadMapping(t.path(), "map9");
    ASSERT_FALSE(absent);
    EXPECT_NE(absent.error().message.find("map9.yaml: cannot open topology file for mapping 'map9'"), std::string::npos);
}

}  // namespace
}  // namespace slamd
