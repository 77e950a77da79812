#include "slam/feature/feature_grid.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <gtest/gtest.h>

namespace slam {
namespace {

// Bounds as a barrel-distorted 752 x 480 camera gives them.
const std::array<double, 4> kBounds{-12.5, 770.25, -8.0, 491.5};

std::vector<cv::KeyPoint> randomKeypoints(int n, uint64_t seed) {
    cv::RNG rng(seed);
    std::vector<cv::KeyPoint> kps;
    for (int i = 0; i < n; ++i) {
        // Some keypoints fall outside the bounds on purpose.
        cv::KeyPoint kp(cv::Point2f(rng.uniform(-40.f, 800.f), rng.uniform(-30.f, 520.f)), 31.f);
        kp.octave = rng.uniform(0, 8);
        kps.push_back(kp);
    }
    // Exact duplicates of positions must all be found.
    kps.push_back(kps[3]);
    kps.push_back(kps[3]);
    return kps;
}

std::vector<size_t> bruteArea(const std::vector<cv::KeyPoint>& kps, float x, float y, float r,
                              int minLevel, int maxLevel) {
    std::vector<size_t> out;
    for (size_t i = 0; i < kps.size(); ++i) {
        if (minLevel >= 0 && kps[i].octave < minLevel) continue;
        if (maxLevel >= 0 && kps[i].octave > maxLevel) continue;
        if (std::fabs(kps[i].pt.x - x) < r && std::fabs(kps[i].pt.y - y) < r) out.push_back(i);
    }
    return out;
}

TEST(FeatureGrid, AreaQueryEqualsBruteForce) {
    const auto kps = randomKeypoints(3000, 1);
    const FeatureGrid grid(kps, kBounds);
    EXPECT_EQ(grid.size(), kps.size());
    EXPECT_EQ(grid.cols(), 64);
    EXPECT_EQ(grid.rows(), 48);
    cv::RNG rng(2);
    size_t nonEmpty = 0;
    for (int q = 0; q < 2000; ++q) {
        const float x = rng.uniform(-60.f, 820.f), y = rng.uniform(-60.f, 540.f);
        const float r = rng.uniform(0.5f, 120.f);
        const int minLevel = rng.uniform(-1, 4);
        const int maxLevel =
            rng.uniform(0, 3) == 0 ? -1 : rng.uniform(minLevel < 0 ? 0 : minLevel, 8);
        const auto expected = bruteArea(kps, x, y, r, minLevel, maxLevel);
        ASSERT_EQ(grid.featuresInArea(x, y, r, minLevel, maxLevel), expected)
            << "x " << x << " y " << y << " r " << r << " levels " << minLevel << ".." << maxLevel;
        nonEmpty += expected.empty() ? 0 : 1;
    }
    EXPECT_GT(nonEmpty, 1500u);  // the queries did exercise the index
}

TEST(FeatureGrid, LineQueryEqualsBruteForce) {
    const auto kps = randomKeypoints(3000, 3);
    const FeatureGrid grid(kps, kBounds);
    cv::RNG rng(4);
    for (int q = 0; q < 1000; ++q) {
        const float theta = rng.uniform(0.f, 3.14159f);
        const Eigen::Vector2f n(std::cos(theta), std::sin(theta));
        const Eigen::Vector2f p(rng.uniform(-50.f, 800.f), rng.uniform(-50.f, 530.f));
        const float scale = rng.uniform(0.01f, 100.f);  // lines need not be normalised
        const Eigen::Vector3f line(n.x() * scale, n.y() * scale, -n.dot(p) * scale);
        const float d = rng.uniform(0.5f, 10.f);
        const int maxLevel = rng.uniform(-1, 8);
        std::vector<size_t> expected;
        for (size_t i = 0; i < kps.size(); ++i) {
            if (maxLevel >= 0 && kps[i].octave > maxLevel) continue;
            const float dist = std::fabs(n.x() * kps[i].pt.x + n.y() * kps[i].pt.y - n.dot(p));
            if (dist < d) expected.push_back(i);
        }
        const auto found = grid.featuresNearLine(line, d, -1, maxLevel);
        // Float rounding may differ at the exact band edge; allow a sliver.
        std::vector<size_t> missing, extra;
        std::set_difference(expected.begin(), expected.end(), found.begin(), found.end(),
                            std::back_inserter(missing));
        std::set_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                            std::back_inserter(extra));
        for (size_t i : missing) {
            const float dist = std::fabs(n.x() * kps[i].pt.x + n.y() * kps[i].pt.y - n.dot(p));
            EXPECT_GT(dist, d * 0.9999f) << "missed keypoint " << i << " at distance " << dist;
        }
        for (size_t i : extra) {
            const float dist = std::fabs(n.x() * kps[i].pt.x + n.y() * kps[i].pt.y - n.dot(p));
            EXPECT_LT(dist, d * 1.0001f) << "extra keypoint " << i << " at distance " << dist;
        }
    }
    EXPECT_TRUE(grid.featuresNearLine(Eigen::Vector3f(0, 0, 1), 5).empty());
}

TEST(FeatureGrid, CellsPartitionTheKeypoints) {
    const auto kps = randomKeypoints(500, 5);
    const FeatureGrid grid(kps, kBounds);
    size_t total = 0;
    for (int r = 0; r < grid.rows(); ++r) {
        for (int c = 0; c < grid.cols(); ++c) {
            for (size_t i : grid.cell(c, r)) {
                const auto cell = grid.cellOf(kps[i].pt.x, kps[i].pt.y);
                EXPECT_EQ(cell[0], c);
                EXPECT_EQ(cell[1], r);
                ++total;
            }
        }
    }
    EXPECT_EQ(total, kps.size());
    // Clamping: far outside points map to border cells.
    EXPECT_EQ(grid.cellOf(-1000, -1000), (std::array<int, 2>{0, 0}));
    EXPECT_EQ(grid.cellOf(1e6f, 1e6f), (std::array<int, 2>{63, 47}));
    EXPECT_EQ(grid.cellOf(std::nanf(""), 100)[0], 0);
}

TEST(FeatureGrid, EmptyGridFindsNothing) {
    const FeatureGrid empty;
    EXPECT_TRUE(empty.featuresInArea(10, 10, 100).empty());
    EXPECT_TRUE(empty.featuresNearLine(Eigen::Vector3f(1, 0, -5), 3).empty());
    const FeatureGrid none({}, kBounds);
    EXPECT_TRUE(none.featuresInArea(10, 10, 100).empty());
    EXPECT_TRUE(none.cell(0, 0).empty());
}

}  // namespace
}  // namespace slam
