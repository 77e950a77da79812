// The shipped config/profiles/xu4.yaml is slam-dse's output: the command its
// header names, rerun from a scratch directory, writes the same file byte for
// byte; slamd accepts it (its parser, its mapping loader and `slamd --check`);
// and the placements the tool predicted for are the ones slamd will pin.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../temp_dir.h"
#include "dse/mapping_set.h"
#include "dse/platform_model.h"
#include "mapping.h"      // slamd's loader of config/kpn/<mapping>.yaml
#include "profile_set.h"  // slamd's parser of v1

namespace dse {
namespace {

using slamd::test::TempDir;

const std::string kSource = KPNSLAM_SOURCE_DIR;
const std::string kShipped = kSource + "/config/profiles/xu4.yaml";

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The command under "# Regenerate this file with" in the shipped header.
std::string regenerateCommand() {
    std::ifstream in(kShipped);
    std::string line;
    while (std::getline(in, line))
        if (line == "# Regenerate this file with" && std::getline(in, line) &&
            line.rfind("#   slam-dse ", 0) == 0)
            return line.substr(4);
    return "";
}

TEST(ShippedProfiles, AreWhatTheCommandInTheirHeaderWrites) {
    const std::string command = regenerateCommand();
    ASSERT_FALSE(command.empty()) << kShipped << ": no '# Regenerate this file with' command";
    EXPECT_NE(command.find(" --out config/profiles/xu4.yaml"), std::string::npos) << command;
    // A scratch tree laid out like the repository, with the model files of the
    // source tree: the command runs exactly as written, from its root.
    TempDir t;
    std::filesystem::create_directories(t / "config/profiles");
    std::filesystem::create_directory_symlink(kSource + "/config/platforms", t / "config/platforms");
    const std::string run = "cd " + quoted(t.path()) + " && " + quoted(SLAM_DSE_BIN) +
                            command.substr(std::string("slam-dse").size()) + " >" +
                            quoted(t / "report.md") + " 2>" + quoted(t / "stderr.txt");
    ASSERT_EQ(std::system(run.c_str()), 0) << run << "\n" << TempDir::read(t / "stderr.txt");
    const std::string written = TempDir::read(t / "config/profiles/xu4.yaml");
    const std::string shipped = TempDir::read(kShipped);
    EXPECT_EQ(written, shipped)
        << "config/profiles/xu4.yaml is not what its header's command writes; rerun, from the "
           "source root:\n  "
        << command;
    // The report says the same about the chosen points.
    const std::string report = TempDir::read(t / "report.md");
    EXPECT_NE(report.find("## All 84 points"), std::string::npos);
    EXPECT_NE(report.find("## Pareto front"), std::string::npos);
}

TEST(ShippedProfiles, LoadInSlamdWithThePlacementsTheyWerePredictedFor) {
    auto set = slamd::loadProfiles(kShipped);
    ASSERT_TRUE(set.ok()) << set.error().message;
    ASSERT_EQ(set->profiles.size(), 3u);
    EXPECT_EQ(set->profiles[0].name, "A");
    EXPECT_EQ(set->profiles[1].name, "B");
    EXPECT_EQ(set->profiles[2].name, "C");
    // File order is the governor's speed order, C the most frugal.
    EXPECT_EQ(set->bySpeed(), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(set->mostFrugal(), set->find("C"));

    auto platform = loadPlatformModel(kSource + "/config/platforms/odroid-xu4.yaml");
    ASSERT_TRUE(platform.ok()) << platform.error().message;
    auto explored = loadMappings(kSource + "/config/platforms/odroid-xu4-mappings.yaml", *platform);
    ASSERT_TRUE(explored.ok()) << explored.error().message;
    for (const auto& p : set->profiles) {
        SCOPED_TRACE("profile " + p.name + ", mapping " + p.mapping);
        auto pinned = slamd::loadMapping(kSource + "/config/kpn", p.mapping);
        ASSERT_TRUE(pinned.ok()) << pinned.error().message;
        const Mapping* predicted = explored->find(p.mapping);
        ASSERT_NE(predicted, nullptr);
        // process -> one CPU list per replica, in replica order, both ways.
        std::map<std::string, std::vector<std::vector<int>>> want, got;
        for (const auto& i : predicted->instances) want[i.process].push_back({i.cpu});
        for (const auto& pin : pinned->pins) {
            auto& v = got[pin.process];
            if (v.size() <= static_cast<size_t>(pin.replica)) v.resize(static_cast<size_t>(pin.replica) + 1);
            v[static_cast<size_t>(pin.replica)] = pin.cpus;
        }
        EXPECT_EQ(got, want) << "config/kpn/" << p.mapping
                             << ".yaml pins differently from odroid-xu4-mappings.yaml";
    }
}

TEST(ShippedProfiles, SlamdCheckAcceptsThem) {
    TempDir t;
    const std::string run = quoted(SLAMD_BIN) + " --check --config /dev/null --set " +
                            quoted("profiles.file=" + kShipped) + " --set " +
                            quoted("profiles.kpn_dir=" + kSource + "/config/kpn") +
                            " --backend null --replay synthetic:room_short --state-dir " +
                            quoted(t / "state") + " >" + quoted(t / "out.txt") + " 2>&1";
    EXPECT_EQ(std::system(run.c_str()), 0) << run << "\n" << TempDir::read(t / "out.txt");
    EXPECT_NE(TempDir::read(t / "out.txt").find("configuration OK"), std::string::npos);
}

}  // namespace
}  // namespace dse
