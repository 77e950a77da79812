// The extractor's private building blocks: sampling pattern, grid FAST and
// quadtree distribution.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <tuple>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>

#include "feature/grid_fast.h"
#include "feature/orb_descriptor.h"
#include "feature/orb_pattern.h"
#include "feature/quadtree.h"
#include "synthetic_texture.h"

namespace slam {
namespace {

TEST(OrbPattern, StaysInsideTheRotationSafeDisc) {
    const auto pattern = orbSamplingPattern();
    std::set<std::tuple<int, int, int, int>> pairs;
    double sumX = 0, sumSq = 0;
    for (const BinaryTest& t : pattern) {
        EXPECT_LE(t.x1 * t.x1 + t.y1 * t.y1, 225);
        EXPECT_LE(t.x2 * t.x2 + t.y2 * t.y2, 225);
        EXPECT_FALSE(t.x1 == t.x2 && t.y1 == t.y2);
        EXPECT_TRUE(pairs.insert({t.x1, t.y1, t.x2, t.y2}).second);
        EXPECT_EQ(pairs.count({t.x2, t.y2, t.x1, t.y1}), 0u);
        sumX += t.x1 + t.x2;
        sumSq += t.x1 * t.x1 + t.y1 * t.y1 + t.x2 * t.x2 + t.y2 * t.y2;
    }
    // Isotropic Gaussian, sigma 6.2 truncated at 15: centred, spread ~6 px.
    EXPECT_NEAR(sumX / 512.0, 0.0, 1.0);
    EXPECT_NEAR(std::sqrt(sumSq / 1024.0), 6.0, 0.6);
}

TEST(OrbPattern, IsFixedForever) {
    // The vocabulary is trained on these descriptors: a change here silently
    // breaks every stored vocabulary and map. Update only with a new
    // vocabulary and a format version bump.
    const auto a = orbSamplingPattern(), b = orbSamplingPattern();
    uint64_t hash = 1469598103934665603ULL;  // FNV-1a over the offsets
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(BinaryTest)), 0);
        for (int8_t v : {a[i].x1, a[i].y1, a[i].x2, a[i].y2}) {
            hash ^= static_cast<uint8_t>(v);
            hash *= 1099511628211ULL;
        }
    }
    EXPECT_EQ(hash, 4404095047603664510ULL) << "pattern hash " << hash;
}

TEST(OrbDescriptor, OrientationPointsToTheBrightSide) {
    // A half-bright disc: the centroid lies towards the bright half.
    OrbDescriptor d;
    for (int deg : {0, 45, 90, 135, 180, 225, 270, 315}) {
        cv::Mat img(64, 64, CV_8UC1, cv::Scalar(20));
        const double a = deg * CV_PI / 180.0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                if ((x - 32) * std::cos(a) + (y - 32) * std::sin(a) > 0.25)
                    img.at<uint8_t>(y, x) = 220;
        const float angle = d.orientation(img, 32, 32);
        EXPECT_NEAR(std::remainder(angle - deg, 360.0f), 0.0f, 2.0f) << deg;
    }
}

TEST(OrbDescriptor, DescriptorTurnsWithTheImage) {
    // 90 deg turns are exact pixel permutations: the descriptor computed
    // with the turned angle on the turned image must be nearly identical.
    OrbDescriptor d;
    const cv::Mat img = test::makeTexture(cv::Size(96, 96), 11, 60, 0);
    cv::Mat turned;
    cv::rotate(img, turned, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (95 - y, x)
    uint8_t a[32], b[32];
    for (int y = 30; y < 66; y += 7) {
        for (int x = 30; x < 66; x += 7) {
            const float angle = d.orientation(img, x, y);
            const float turnedAngle = d.orientation(turned, 95 - y, x);
            EXPECT_NEAR(std::remainder(turnedAngle - angle - 90.0f, 360.0f), 0.0f, 0.01f);
            d.describe(img, x, y, angle, a);
            d.describe(turned, 95 - y, x, angle + 90.0f, b);
            int diff = 0;
            for (int i = 0; i < 32; ++i) diff += __builtin_popcount(a[i] ^ b[i]);
            // Rounding of rotated offsets can move a few samples by a pixel.
            EXPECT_LE(diff, 12) << x << "," << y;
        }
    }
}

TEST(GridFast, KeepsStrongCornersAndFallsBackInWeakCells) {
    cv::Mat img = test::makeTexture(cv::Size(300, 200), 21);
    // Right half: contrast reduced so that hardly any corner reaches 20.
    cv::Mat weak = img(cv::Rect(150, 0, 150, 200));
    weak.convertTo(weak, CV_8U, 0.12, 110);
    GridFastParams p;
    const std::vector<cv::KeyPoint> corners = detectGridFast(img, p);

    std::vector<cv::KeyPoint> strong;
    cv::FAST(img, strong, p.iniThreshold, true);
    std::set<std::pair<float, float>> found;
    for (const cv::KeyPoint& kp : corners) {
        found.insert({kp.pt.x, kp.pt.y});
        EXPECT_GE(kp.pt.x, 16);
        EXPECT_GE(kp.pt.y, 16);
        EXPECT_LT(kp.pt.x, 300 - 16);
        EXPECT_LT(kp.pt.y, 200 - 16);
    }
    EXPECT_EQ(found.size(), corners.size()) << "no duplicates";
    int strongInside = 0, strongLeft = 0;
    for (const cv::KeyPoint& kp : strong) {
        if (kp.pt.x < 16 || kp.pt.y < 16 || kp.pt.x >= 284 || kp.pt.y >= 184) continue;
        ++strongInside;
        if (kp.pt.x < 150) ++strongLeft;
        EXPECT_TRUE(found.count({kp.pt.x, kp.pt.y})) << kp.pt;
    }
    ASSERT_GT(strongLeft, 100);
    // Weak half: found only by the fallback, with scores below 20.
    int weakCorners = 0;
    for (const cv::KeyPoint& kp : corners)
        if (kp.pt.x >= 166 && kp.response < p.iniThreshold) ++weakCorners;
    EXPECT_GT(weakCorners, 50);
    // Strong half: fallback not used, every corner passed the high threshold.
    for (const cv::KeyPoint& kp : corners) {
        if (kp.pt.x < 134) {
            EXPECT_GE(kp.response, p.iniThreshold) << kp.pt;
        }
    }
    // Raster order.
    EXPECT_TRUE(std::is_sorted(corners.begin(), corners.end(), [](const auto& a, const auto& b) {
        return a.pt.y < b.pt.y || (a.pt.y == b.pt.y && a.pt.x < b.pt.x);
    }));
    (void)strongInside;
}

std::vector<cv::KeyPoint> randomCorners(int n, const cv::Rect2f& region, uint64_t seed) {
    cv::RNG rng(seed);
    std::set<std::pair<int, int>> used;
    std::vector<cv::KeyPoint> kps;
    while (static_cast<int>(kps.size()) < n) {
        const int x = rng.uniform(static_cast<int>(region.x), static_cast<int>(region.br().x));
        const int y = rng.uniform(static_cast<int>(region.y), static_cast<int>(region.br().y));
        if (!used.insert({y, x}).second) continue;
        kps.emplace_back(cv::Point2f(static_cast<float>(x), static_cast<float>(y)), 7.f, -1.f,
                         static_cast<float>(rng.uniform(7, 100)));
    }
    std::sort(kps.begin(), kps.end(), [](const auto& a, const auto& b) {
        return a.pt.y < b.pt.y || (a.pt.y == b.pt.y && a.pt.x < b.pt.x);
    });
    return kps;
}

TEST(Quadtree, KeepsExactlyTheTargetWhenEnoughCorners) {
    const cv::Rect2f region(16, 16, 720, 448);
    const auto corners = randomCorners(3000, region, 1);
    for (int target : {1, 7, 100, 217, 999}) {
        const std::vector<int> kept = distributeQuadtree(corners, region, target);
        EXPECT_EQ(static_cast<int>(kept.size()), target);
        EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
        EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end());
    }
    // Fewer corners than wanted: all of them.
    const auto few = randomCorners(50, region, 2);
    EXPECT_EQ(distributeQuadtree(few, region, 100).size(), 50u);
    EXPECT_TRUE(distributeQuadtree(few, region, 0).empty());
    EXPECT_TRUE(distributeQuadtree({}, region, 10).empty());
}

TEST(Quadtree, SpreadsOverClustersAndKeepsTheStrongest) {
    const cv::Rect2f region(0, 0, 400, 400);
    // 95 % of the corners in the top-left 100 x 100, strong ones included.
    auto corners = randomCorners(1900, cv::Rect2f(0, 0, 100, 100), 3);
    for (auto& kp : corners) kp.response += 100;
    auto sparse = randomCorners(100, region, 4);
    corners.insert(corners.end(), sparse.begin(), sparse.end());
    std::sort(corners.begin(), corners.end(), [](const auto& a, const auto& b) {
        return a.pt.y < b.pt.y || (a.pt.y == b.pt.y && a.pt.x < b.pt.x);
    });
    const std::vector<int> kept = distributeQuadtree(corners, region, 64);
    int outsideCluster = 0;
    for (int i : kept) {
        const cv::Point2f p = corners[static_cast<size_t>(i)].pt;
        if (p.x >= 100 || p.y >= 100) ++outsideCluster;
    }
    // A response-only choice would take all 64 from the cluster.
    EXPECT_GE(outsideCluster, 40);

    // Every kept corner is the strongest of its node: in particular the
    // globally strongest corner is always kept.
    const auto strongest =
        std::max_element(corners.begin(), corners.end(),
                         [](const auto& a, const auto& b) { return a.response < b.response; });
    const int strongestIdx = static_cast<int>(strongest - corners.begin());
    EXPECT_TRUE(std::binary_search(kept.begin(), kept.end(), strongestIdx));
}

TEST(Quadtree, TerminatesOnDuplicatedCorners) {
    const cv::Rect2f region(0, 0, 100, 100);
    std::vector<cv::KeyPoint> same(20, cv::KeyPoint(cv::Point2f(50, 50), 7, -1, 10));
    same[5].response = 30;
    const std::vector<int> kept = distributeQuadtree(same, region, 10);
    ASSERT_EQ(kept.size(), 1u);
    EXPECT_EQ(kept[0], 5);
}

}  // namespace
}  // namespace slam
