// slam-run's command line: every option reaches its field, and a bad value
// is refused with a message naming the option and what it got.
#include "run_options.h"

#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "argv.h"

namespace slam::run {
namespace {

kpn::Result<RunOptions> parse(std::initializer_list<const char*> args) {
    test::Argv a("slam-run", args);
    return parseRunOptions(a.argc(), a.argv());
}

std::string errorOf(std::initializer_list<const char*> args) {
    auto r = parse(args);
    return r ? std::string("(accepted)") : r.error().message;
}

TEST(RunOptions, DefaultsRunTheBuiltInSceneUnpaced) {
    auto o = parse({});
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->sequence, "synthetic:room_loop");
    EXPECT_FALSE(o->paced);
    EXPECT_FALSE(o->settings);
    EXPECT_FALSE(o->refRatio);
    EXPECT_FALSE(o->baLagFrames);
    EXPECT_EQ(o->baEveryKeyFrames, 1);
    EXPECT_EQ(o->seed, 0u);
    EXPECT_TRUE(o->loopClosing);
    EXPECT_TRUE(o->plot);
    EXPECT_EQ(o->firstFrame, 0);
    EXPECT_FALSE(o->loadMap);
    EXPECT_FALSE(o->saveMap);
    EXPECT_FALSE(o->localiseOnly);
    EXPECT_EQ(o->maxKeyFrames, 0);
}

TEST(RunOptions, EveryOptionReachesItsField) {
    auto o = parse({"/data/MH05", "--settings", "euroc.yaml", "--features", "2000", "--paced", "--out", "/tmp/o",
                    "--max-frames", "50", "--keyframe-gap", "3", "--ref-ratio", "0.75", "--ba-lag", "4",
                    "--ba-every", "2", "--bow-triangulation", "--seed", "7", "--vocabulary", "v.kvoc",
                    "--no-global-ba", "--no-plot", "--quiet", "--verbose", "--first-frame", "300",
                    "--load-map", "a.kmap", "--save-map", "b.kmap", "--localise-only", "--max-keyframes", "500"});
    ASSERT_TRUE(o) << o.error().message;
    EXPECT_EQ(o->sequence, "/data/MH05");
    EXPECT_EQ(o->settings.value_or(""), "euroc.yaml");
    EXPECT_EQ(o->features.value_or(0), 2000);
    EXPECT_TRUE(o->paced);
    EXPECT_EQ(o->outDir, "/tmp/o");
    EXPECT_EQ(o->maxFrames, 50);
    EXPECT_EQ(o->firstFrame, 300);
    EXPECT_EQ(o->loadMap.value_or(""), "a.kmap");
    EXPECT_EQ(o->saveMap.value_or(""), "b.kmap");
    EXPECT_TRUE(o->localiseOnly);
    EXPECT_EQ(o->maxKeyFrames, 500);
    EXPECT_EQ(o->keyframeGap.value_or(-1), 3);
    EXPECT_FLOAT_EQ(o->refRatio.value_or(0), 0.75f);
    EXPECT_EQ(o->baLagFrames.value_or(-1), 4);
    EXPECT_EQ(o->baEveryKeyFrames, 2);
    EXPECT_TRUE(o->bowTriangulation);
    EXPECT_EQ(o->seed, 7u);
    EXPECT_EQ(o->vocabulary.value_or(""), "v.kvoc");
    EXPECT_FALSE(o->globalBa);
    EXPECT_FALSE(o->plot);
    EXPECT_FALSE(o->progress);
    EXPECT_TRUE(o->verbose);
    auto n = parse({"--no-loop-closing", "--paced", "--unpaced"});
    ASSERT_TRUE(n);
    EXPECT_FALSE(n->loopClosing);
    EXPECT_FALSE(n->paced);  // the last one wins
}

TEST(RunOptions, BadValuesAreRefusedNamingTheOption) {
    EXPECT_EQ(errorOf({"--settings"}), "option --settings needs a value");
    EXPECT_EQ(errorOf({"--features", "50"}), "option --features: expected at least 100");
    EXPECT_EQ(errorOf({"--max-frames", "ten"}), "option --max-frames: expected a non-negative integer, got 'ten'");
    EXPECT_EQ(errorOf({"--seed", "-1"}), "option --seed: expected a non-negative integer, got '-1'");
    EXPECT_EQ(errorOf({"--ba-lag", "5000"}), "option --ba-lag: expected at most 1000 frames");
    EXPECT_EQ(errorOf({"--ba-every", "0"}), "--ba-every needs a count of at least 1");
    EXPECT_EQ(errorOf({"--load-map"}), "option --load-map needs a value");
    EXPECT_EQ(errorOf({"--max-keyframes", "5"}), "option --max-keyframes: expected 0 (no bound) or at least 10");
    EXPECT_EQ(errorOf({"--max-keyframes", "0"}), "(accepted)");
    EXPECT_EQ(errorOf({"--localise-only"}), "option --localise-only needs --load-map: a map to localise in");
    EXPECT_EQ(errorOf({"--first-frame", "-3"}), "option --first-frame: expected a non-negative integer, got '-3'");
    for (const char* bad : {"0", "0.01", "1.5", "abc", "0.8x", ""})
        EXPECT_NE(errorOf({"--ref-ratio", bad}).find("option --ref-ratio: expected a number in [0.05, 1]"),
                  std::string::npos)
            << bad;
    EXPECT_EQ(errorOf({"--ref-ratio", "0.05"}), "(accepted)");
    EXPECT_EQ(errorOf({"--ref-ratio", "1"}), "(accepted)");
    EXPECT_EQ(errorOf({"--frobnicate"}), "unknown option '--frobnicate'");
    EXPECT_EQ(errorOf({"seq1", "seq2"}), "unexpected argument 'seq2'");
}

TEST(RunOptions, HelpIsAskedForAndTheUsageNamesEveryOption) {
    auto o = parse({"--help"});
    ASSERT_TRUE(o);
    EXPECT_TRUE(o->help);
    const std::string usage = runUsage();
    for (const char* opt : {"--settings", "--features", "--paced", "--out", "--max-frames", "--keyframe-gap",
                            "--ref-ratio", "--ba-lag", "--ba-every", "--bow-triangulation", "--seed", "--vocabulary",
                            "--no-loop-closing", "--no-global-ba", "--no-plot", "--quiet", "--verbose", "--first-frame",
                            "--load-map", "--save-map", "--localise-only", "--max-keyframes"})
        EXPECT_NE(usage.find(opt), std::string::npos) << opt;
}

}  // namespace
}  // namespace slam::run
