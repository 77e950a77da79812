// slam::computeAte against the reference script tools/ate.py, run on the
// same files: same matches, same alignment, same statistics.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "io_test_util.h"
#include "slam/io/asl_sensor.h"
#include "slam/io/ate.h"
#include "slam/io/tum_trajectory.h"

namespace slam {
namespace {

struct ScriptResult {
    int matched = -1, estimated = -1;
    double scale = 0, rmse = 0, mean = 0, median = 0, max = 0;
    std::vector<std::array<double, 4>> aligned;  // t x y z from --save
};

std::string ateScript() {
    return test::dataDir() + "/../tools/ate.py";
}

ScriptResult runScript(const std::string& args, const test::TempDir& d) {
    ScriptResult r;
    const std::string out = d / "script.out", saved = d / "aligned.txt";
    const std::string cmd =
        "python3 " + ateScript() + " " + args + " --save " + saved + " > " + out + " 2>&1";
    if (std::system(cmd.c_str()) != 0) return r;
    std::ifstream in(out);
    std::string line;
    while (std::getline(in, line)) {
        std::sscanf(line.c_str(), "matched %d/%d", &r.matched, &r.estimated);
        std::sscanf(line.c_str(), "alignment: %*s scale %lf", &r.scale);
        std::sscanf(line.c_str(), "ATE RMSE %lf m  mean %lf  median %lf  max %lf", &r.rmse, &r.mean,
                    &r.median, &r.max);
    }
    std::ifstream al(saved);
    std::array<double, 4> v{};
    while (al >> v[0] >> v[1] >> v[2] >> v[3]) r.aligned.push_back(v);
    return r;
}

// A plausible monocular estimate: the reference positions at the given
// stamps, in another frame and scale, with centimetre noise.
Trajectory makeEstimate(const Trajectory& reference, const std::vector<double>& stamps,
                        uint64_t seed) {
    std::mt19937_64 rng(seed);
    auto noise = [&] { return 0.04 * (static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5); };
    const Sim3 S(
        Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1, -0.2).normalized())),
        Eigen::Vector3d(-3, 7, 0.5), 0.31);
    Trajectory est;
    size_t j = 0;
    for (double t : stamps) {
        while (j + 1 < reference.size() && reference[j + 1].timestamp <= t) ++j;
        Eigen::Vector3d p = reference[j].Twc.translation();
        p += Eigen::Vector3d(noise(), noise(), noise());
        est.push_back({t, SE3(Eigen::Quaterniond::Identity(), S * p)});
    }
    return est;
}

void compare(const std::string& estPath, const std::string& gtPath, const AteOptions& o,
             const std::string& extraArgs, const test::TempDir& d) {
    auto est = readTumTrajectory(estPath);
    auto gt = readReferenceTrajectory(gtPath);
    ASSERT_TRUE(est.ok() && gt.ok());
    auto mine = computeAte(*est, *gt, o);
    ASSERT_TRUE(mine.ok()) << mine.error().message;
    const ScriptResult ref = runScript(estPath + " " + gtPath + " " + extraArgs, d);
    ASSERT_GT(ref.matched, 0) << "ate.py failed on " << estPath << " " << gtPath << " "
                              << extraArgs;
    EXPECT_EQ(static_cast<int>(mine->matched), ref.matched);
    EXPECT_EQ(static_cast<int>(mine->estimated), ref.estimated);
    // The script prints scale with 6 decimals and errors with 4.
    EXPECT_NEAR(mine->alignment.scale(), ref.scale, 6e-7);
    EXPECT_NEAR(mine->rmse, ref.rmse, 6e-5);
    EXPECT_NEAR(mine->mean, ref.mean, 6e-5);
    EXPECT_NEAR(mine->median, ref.median, 6e-5);
    EXPECT_NEAR(mine->max, ref.max, 6e-5);
    // Its saved aligned positions (6 decimals) against ours, and the RMSE
    // they give against our associated reference positions: to ~1e-6.
    ASSERT_EQ(ref.aligned.size(), mine->matched);
    double sq = 0.0;
    for (size_t i = 0; i < mine->matched; ++i) {
        const Eigen::Vector3d p(ref.aligned[i][1], ref.aligned[i][2], ref.aligned[i][3]);
        EXPECT_NEAR(ref.aligned[i][0], mine->times[i], 6e-7);
        EXPECT_LT((p - mine->aligned[i]).cwiseAbs().maxCoeff(), 6e-7) << i;
        sq += (p - mine->reference[i]).squaredNorm();
    }
    EXPECT_NEAR(std::sqrt(sq / static_cast<double>(mine->matched)), mine->rmse, 1e-6);
    EXPECT_GT(mine->rmse, 0.005);  // the noise is there, so the comparison means something
}

class AteReference : public ::testing::Test {
protected:
    void SetUp() override {
        if (!std::filesystem::exists(ateScript()))
            GTEST_SKIP() << "reference script not found at " << ateScript();
        if (std::system("python3 -c 'pass' > /dev/null 2>&1") != 0)
            GTEST_SKIP() << "python3 not available";
    }
};

TEST_F(AteReference, AgreesOnEurocBodyAndCameraCentres) {
    const std::string root = test::dataDir() + "/euroc_MH_05_difficult_seg/mav0";
    KPNSLAM_REQUIRE_DATA(root);
    const std::string gtPath = root + "/state_groundtruth_estimate0/data.csv";
    const std::string sensorPath = root + "/cam0/sensor.yaml";
    auto body = readReferenceTrajectory(gtPath);
    auto sensor = readAslCameraSensor(sensorPath);
    ASSERT_TRUE(body.ok() && sensor.ok());
    // Every third camera frame, and the same shifted 1.7 ms off the 200 Hz
    // ground truth so that positions are interpolated. (Not 2.5 ms: at the
    // midpoint, which sample's rotation --cam takes would hinge on the last
    // bit of the stamps.)
    std::vector<double> frames, shifted;
    const double t0 = nanosecondsToSeconds(1403638538577829376);
    for (int i = 0; i < 585; i += 3) {
        frames.push_back(t0 + 0.05 * i);
        shifted.push_back(t0 + 0.05 * i + 0.0017);
    }
    test::TempDir d;
    ASSERT_TRUE(writeTumTrajectory(d / "est.txt", makeEstimate(*body, frames, 1)).ok());
    ASSERT_TRUE(writeTumTrajectory(d / "shifted.txt", makeEstimate(*body, shifted, 2)).ok());

    AteOptions sim3;
    compare(d / "est.txt", gtPath, sim3, "", d);
    compare(d / "shifted.txt", gtPath, sim3, "", d);
    AteOptions cam = sim3;
    cam.sensorOffset = sensor->T_BS.translation();
    compare(d / "est.txt", gtPath, cam, "--cam " + sensorPath, d);
    compare(d / "shifted.txt", gtPath, cam, "--cam " + sensorPath, d);
    AteOptions se3;
    se3.withScale = false;
    compare(d / "est.txt", gtPath, se3, "--se3", d);
}

TEST_F(AteReference, AgreesOnATumGroundTruthFile) {
    const std::string gtPath = test::dataDir() + "/kitti00_first200/groundtruth_tum.txt";
    KPNSLAM_REQUIRE_DATA(gtPath);
    auto gt = readReferenceTrajectory(gtPath);
    ASSERT_TRUE(gt.ok()) << gt.error().message;
    std::vector<double> stamps;
    for (size_t i = 0; i < gt->size(); i += 2) stamps.push_back((*gt)[i].timestamp);
    test::TempDir d;
    ASSERT_TRUE(writeTumTrajectory(d / "est.txt", makeEstimate(*gt, stamps, 3)).ok());
    compare(d / "est.txt", gtPath, AteOptions{}, "", d);
}

}  // namespace
}  // namespace slam
