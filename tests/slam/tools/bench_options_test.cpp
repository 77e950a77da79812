// slam-bench's command line: every option reaches its field, and a bad value
// is refused with a message naming the option.
#include "bench_options.h"

#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "argv.h"

namespace slambench {
namespace {

kpn::Result<BenchOptions> parse(std::initializer_list<const char*> args) {
    slam::test::Argv a("slam-bench", args);
    return parseBenchOptions(a.argc(), a.argv(), "/etc/kpnslam");
}

std::string errorOf(std::initializer_list<const char*> args) {
    auto r = parse(args);
    return r ? std::string("(accepted)") : r.error().message;
}

TEST(BenchOptions, DefaultsRunEveryModeOnTheBuiltInScene) {
    auto o = parse({});
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->sequence, "synthetic:room_loop");
    EXPECT_EQ(o->configDir, "/etc/kpnslam");
    EXPECT_TRUE(o->configs.empty());
    EXPECT_TRUE(o->fold);
    EXPECT_FALSE(o->paced);
    EXPECT_FALSE(o->sequentialOnly);
    EXPECT_FALSE(o->keepCoresAwake);
    EXPECT_TRUE(o->loopClosing);
    EXPECT_FALSE(o->refRatio);
    EXPECT_TRUE(o->localiseIn.empty());
}

TEST(BenchOptions, EveryOptionReachesItsField) {
    auto o = parse({"/data/kitti", "--config", "a.yaml", "--config", "b.yaml", "--config-dir", "/cfg", "--features",
                    "2000", "--paced", "--strict", "--max-frames", "300", "--vocabulary", "v.kvoc",
                    "--no-loop-closing", "--service-times", "st.yaml", "--reference-capacity", "1024",
                    "--sequential-only", "--ba-lag", "3", "--keyframe-gap", "0", "--ref-ratio", "0.75",
                    "--keep-cores-awake", "--localise-in", "site.kmap"});
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->sequence, "/data/kitti");
    EXPECT_EQ(o->configs, (std::vector<std::string>{"a.yaml", "b.yaml"}));
    EXPECT_EQ(o->configDir, "/cfg");
    EXPECT_EQ(o->features, 2000);
    EXPECT_TRUE(o->paced);
    EXPECT_FALSE(o->fold);
    EXPECT_EQ(o->maxFrames, 300u);
    EXPECT_EQ(o->vocabularyPath, "v.kvoc");
    EXPECT_FALSE(o->loopClosing);
    EXPECT_EQ(o->serviceTimes, "st.yaml");
    EXPECT_DOUBLE_EQ(o->referenceCapacity, 1024);
    EXPECT_TRUE(o->sequentialOnly);
    EXPECT_EQ(o->baLagFrames.value_or(-1), 3);
    EXPECT_EQ(o->keyframeGap.value_or(-1), 0);
    EXPECT_FLOAT_EQ(o->refRatio.value_or(0), 0.75f);
    EXPECT_TRUE(o->keepCoresAwake);
    EXPECT_EQ(o->localiseIn, "site.kmap");
}

TEST(BenchOptions, BadValuesAreRefusedNamingTheOption) {
    EXPECT_EQ(errorOf({"--config"}), "--config needs a file");
    EXPECT_EQ(errorOf({"--features", "99"}), "--features needs a number >= 100");
    EXPECT_EQ(errorOf({"--max-frames", "0"}), "--max-frames needs a positive number");
    EXPECT_EQ(errorOf({"--ba-lag", "2x"}), "--ba-lag needs a number of frames from 0 to 1000");
    EXPECT_EQ(errorOf({"--keyframe-gap", "1001"}), "--keyframe-gap needs a number of frames from 0 to 1000");
    for (const char* bad : {"0", "1.01", "x", ""})
        EXPECT_EQ(errorOf({"--ref-ratio", bad}), "--ref-ratio needs a number in [0.05, 1]") << bad;
    EXPECT_EQ(errorOf({"--service-times", "st.yaml"}),
              "--service-times needs --reference-capacity: this core's capacity on the platform's scale");
    EXPECT_EQ(errorOf({"--localise-in"}), "--localise-in needs a map file");
    EXPECT_EQ(errorOf({"--bogus"}), "unknown option --bogus");
    auto h = parse({"--help"});
    ASSERT_TRUE(h);
    EXPECT_TRUE(h->help);
    const std::string usage = benchUsage();
    for (const char* opt : {"--config", "--config-dir", "--features", "--paced", "--strict", "--max-frames",
                            "--vocabulary", "--no-loop-closing", "--service-times", "--reference-capacity",
                            "--sequential-only", "--ba-lag", "--keyframe-gap", "--ref-ratio", "--keep-cores-awake",
                            "--localise-in"})
        EXPECT_NE(usage.find(opt), std::string::npos) << opt;
}

}  // namespace
}  // namespace slambench
