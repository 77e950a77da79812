#include "dse/profile_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "dse/analysis.h"
#include "dse/report.h"
#include "profile_set.h"  // slamd's parser of v1

namespace dse {
namespace {

PlatformModel xu4Clusters() {
    PlatformModel pm;
    pm.name = "odroid-xu4";
    pm.clusters = {{"big", "a15", {4, 5, 6, 7}, "policy4"}, {"little", "a7", {0, 1, 2, 3}, "policy0"}};
    return pm;
}

// slamd's set as the writer's input: the shipped file, re-written.
ProfileSet fromSlamd(const slamd::ProfileSet& in) {
    ProfileSet out;
    out.platform = in.platform;
    for (const auto& c : in.clusters) out.clusters[c.name] = {c.cpus, c.cpufreqPolicy};
    for (const auto& p : in.profiles) {
        Profile q{p.name, p.mapping, {}, p.expectedFps, p.expectedPowerW};
        for (const auto& [k, v] : p.freqKhz) q.freqKhz[k] = v;
        out.profiles.push_back(q);
    }
    return out;
}

TEST(ProfileFile, WrittenProfilesLoadBackAsTheyWere) {
    const std::vector<DesignPoint> pts = {
        {{"map3", {{"big", 1800}, {"little", 1000}}}, 17.2449, 11.7012},
        {{"map3", {{"big", 1600}, {"little", 800}}}, 15.6, 9.57},
        {{"map1", {{"big", 800}, {"little", 800}}}, 6.0, 5.0}};
    const Analysis a = analyse(pts, {10, 20, 9, 12}, {1.8, 14.8, 71}, {3, 5.0}, {"A", "B", "C"});
    ASSERT_EQ(a.chosen.size(), 2u);
    const std::string path = ::testing::TempDir() + "/profiles_out.yaml";
    ASSERT_TRUE(writeProfiles(path, chosenProfiles(a, xu4Clusters()), "test\nsecond line").ok());
    auto back = slamd::loadProfiles(path);
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_EQ(back->profiles.size(), 2u);
    EXPECT_EQ(back->profiles[0].name, "A");
    EXPECT_EQ(back->profiles[0].mapping, "map3");
    EXPECT_EQ(back->profiles[0].freqKhz.at("big"), 1800000);
    EXPECT_EQ(back->profiles[0].freqKhz.at("little"), 1000000);
    EXPECT_DOUBLE_EQ(back->profiles[0].expectedFps, 17.24);
    EXPECT_DOUBLE_EQ(back->profiles[0].expectedPowerW, 11.70);
    EXPECT_EQ(back->profiles[1].name, "B");
    ASSERT_EQ(back->clusters.size(), 2u);
    EXPECT_EQ(back->clusters[0].name, "big");
    EXPECT_EQ(back->clusters[0].cpus, (std::vector<int>{4, 5, 6, 7}));
    EXPECT_EQ(back->clusters[1].cpufreqPolicy, "policy0");
}

TEST(ProfileFile, SameShapeAsTheShippedFile) {
    // Writing the shipped file's content must reproduce its body byte for byte.
    const std::string shipped = std::string(KPNSLAM_SOURCE_DIR) + "/config/profiles/xu4.yaml";
    auto set = slamd::loadProfiles(shipped);
    ASSERT_TRUE(set.ok()) << set.error().message;
    std::ifstream in(shipped);
    std::string line, body;
    while (std::getline(in, line))
        if (line.rfind("#", 0) != 0) body += line + "\n";
    EXPECT_EQ(formatProfiles(fromSlamd(*set), ""), body);
}

}  // namespace
}  // namespace dse
