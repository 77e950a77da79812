#include <gtest/gtest.h>

#include "io_test_util.h"
#include "slam/io/tum_trajectory.h"

namespace slam {
namespace {

using test::contains;
using test::TempDir;
using test::writeFile;

Trajectory spiral(size_t n) {
    Trajectory t;
    for (size_t i = 0; i < n; ++i) {
        const double a = 0.1 * static_cast<double>(i);
        const Eigen::Quaterniond q(
            Eigen::AngleAxisd(a, Eigen::Vector3d(0.2, -0.5, 1.0).normalized()));
        t.push_back({1403638538.577829376 + 0.05 * static_cast<double>(i),
                     SE3(q, Eigen::Vector3d(3 * std::cos(a), 2 * std::sin(a), 0.01 * a - 5e-7))});
    }
    return t;
}

TEST(TumTrajectory, RoundTripKeepsNineSignificantDigits) {
    TempDir d;
    const Trajectory t = spiral(50);
    ASSERT_TRUE(writeTumTrajectory(d / "t.txt", t).ok());
    auto back = readTumTrajectory(d / "t.txt");
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_EQ(back->size(), t.size());
    for (size_t i = 0; i < t.size(); ++i) {
        EXPECT_NEAR((*back)[i].timestamp, t[i].timestamp, 1e-9 * 2);
        EXPECT_NEAR(((*back)[i].Twc.translation() - t[i].Twc.translation()).norm(), 0.0, 1e-8);
        EXPECT_NEAR((*back)[i].Twc.rotation().angularDistance(t[i].Twc.rotation()), 0.0, 1e-8);
    }
}

TEST(TumTrajectory, WritesTimestampThenPositionThenXyzwQuaternion) {
    TempDir d;
    Trajectory t = {{12.5, SE3(Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5), Eigen::Vector3d(1, 2, 3))}};
    ASSERT_TRUE(writeTumTrajectory(d / "t.txt", t).ok());
    std::ifstream in(d / "t.txt");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "12.500000000 1 2 3 0.5 0.5 0.5 0.5");
}

TEST(TumTrajectory, BadLinesNameFileAndLine) {
    TempDir d;
    writeFile(d / "a.txt", "# comment\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
    auto a = readTumTrajectory(d / "a.txt");
    ASSERT_FALSE(a.ok());
    EXPECT_TRUE(contains(a.error().message, "a.txt:3")) << a.error().message;
    writeFile(d / "b.txt", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
    auto b = readTumTrajectory(d / "b.txt");
    ASSERT_FALSE(b.ok());
    EXPECT_TRUE(contains(b.error().message, "b.txt:2")) << b.error().message;
    writeFile(d / "c.txt", "1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n");
    EXPECT_FALSE(readTumTrajectory(d / "c.txt").ok());
    writeFile(d / "z.txt", "1 0 0 0 0 0 0 0\n");
    EXPECT_FALSE(readTumTrajectory(d / "z.txt").ok());
}

TEST(ReferenceTrajectory, ReadsAslCsvAndUnsortedTum) {
    TempDir d;
    writeFile(d / "gt.csv",
              "#t,p,q\n1403638519492829440,1,2,3,1,0,0,0\n1403638519497829376,1,2,4,1,0,0,0\n");
    auto asl = readReferenceTrajectory(d / "gt.csv");
    ASSERT_TRUE(asl.ok()) << asl.error().message;
    ASSERT_EQ(asl->size(), 2u);
    // Doubles near 1.4e9 s lie 0.24 us apart.
    EXPECT_NEAR((*asl)[1].timestamp - (*asl)[0].timestamp, 0.004999936, 3e-7);
    // A line of separators only holds no field (fuzz_dataset_files found
    // the first field read past the end of such a row).
    writeFile(d / "sep.txt", ",\n1 0 0 0 0 0 0 1\n");
    auto sep = readReferenceTrajectory(d / "sep.txt");
    ASSERT_FALSE(sep.ok());
    EXPECT_TRUE(contains(sep.error().message, "sep.txt:1: field 1: missing")) << sep.error().message;
    writeFile(d / "gt.txt", "2 0 0 2 0 0 0 1\n1 0 0 1 0 0 0 1\n");
    auto tum = readReferenceTrajectory(d / "gt.txt");
    ASSERT_TRUE(tum.ok());
    EXPECT_DOUBLE_EQ((*tum)[0].Twc.translation().z(), 1.0);
}

}  // namespace
}  // namespace slam
