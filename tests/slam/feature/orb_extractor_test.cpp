#include "slam/feature/orb_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/match/descriptor.h"
#include "synthetic_texture.h"

namespace slam {
namespace {

const cv::Size kVga(752, 480);

struct Features {
    std::vector<cv::KeyPoint> kps;
    cv::Mat desc;
};

Features extract(const OrbExtractor& orb, const cv::Mat& img) {
    Features f;
    orb.extract(img, f.kps, f.desc);
    return f;
}

bool identical(const Features& a, const Features& b) {
    if (a.kps.size() != b.kps.size() || a.desc.rows != b.desc.rows) return false;
    for (size_t i = 0; i < a.kps.size(); ++i) {
        const cv::KeyPoint &p = a.kps[i], &q = b.kps[i];
        if (p.pt != q.pt || p.angle != q.angle || p.octave != q.octave || p.size != q.size ||
            p.response != q.response)
            return false;
    }
    return a.desc.empty() || std::memcmp(a.desc.data, b.desc.data, a.desc.total()) == 0;
}

TEST(OrbExtractor, ScaleTablesFollowTheScaleFactor) {
    OrbExtractor orb(OrbParams{});
    ASSERT_EQ(orb.levels(), 8);
    ASSERT_EQ(orb.scaleFactors().size(), 8u);
    EXPECT_EQ(orb.scaleFactors()[0], 1.0f);
    for (size_t l = 0; l < 8; ++l) {
        const float s = std::pow(1.2f, static_cast<float>(l));
        EXPECT_NEAR(orb.scaleFactors()[l], s, 1e-5f * s);
        EXPECT_NEAR(orb.invScaleFactors()[l] * orb.scaleFactors()[l], 1.0f, 1e-6f);
        EXPECT_NEAR(orb.levelSigma2()[l], s * s, 1e-4f * s * s);
        EXPECT_NEAR(orb.invLevelSigma2()[l] * orb.levelSigma2()[l], 1.0f, 1e-6f);
    }
    // Geometric quota, summing to nFeatures.
    const auto& quota = orb.featuresPerLevel();
    int sum = 0;
    for (size_t l = 0; l < quota.size(); ++l) sum += quota[l];
    EXPECT_EQ(sum, 1000);
    EXPECT_EQ(quota[0], 217);  // 1000 (1 - 1/1.2) / (1 - 1.2^-8) = 216.7
    for (size_t l = 1; l + 1 < quota.size(); ++l) EXPECT_NEAR(quota[l], quota[l - 1] / 1.2, 1.0);
}

TEST(OrbExtractor, InvalidParamsAreClamped) {
    OrbParams p;
    p.nLevels = 0;
    p.scaleFactor = 0.5f;
    p.minThFAST = 40;
    OrbExtractor orb(p);
    EXPECT_EQ(orb.levels(), 1);
    EXPECT_EQ(orb.params().minThFAST, orb.params().iniThFAST);
    EXPECT_EQ(orb.featuresPerLevel()[0], 1000);
}

TEST(OrbExtractor, EmptyOrWrongImageGivesNoFeatures) {
    OrbExtractor orb(OrbParams{});
    Features f = extract(orb, cv::Mat());
    EXPECT_TRUE(f.kps.empty());
    EXPECT_EQ(f.desc.rows, 0);
    f = extract(orb, cv::Mat(kVga, CV_8UC3, cv::Scalar::all(0)));
    EXPECT_TRUE(f.kps.empty());
    // A flat image has no corners at all.
    f = extract(orb, cv::Mat(kVga, CV_8UC1, cv::Scalar(90)));
    EXPECT_TRUE(f.kps.empty());
    // Tiny image: every level is smaller than its border.
    f = extract(orb, test::makeTexture(cv::Size(30, 30), 3));
    EXPECT_TRUE(f.kps.empty());
}

TEST(OrbExtractor, FindsAboutNFeaturesSpreadOverLevels) {
    OrbExtractor orb(OrbParams{});
    const cv::Mat img = test::makeTexture(kVga, 1);
    const Features f = extract(orb, img);
    ASSERT_EQ(f.desc.rows, static_cast<int>(f.kps.size()));
    ASSERT_EQ(f.desc.cols, 32);
    ASSERT_EQ(f.desc.type(), CV_8U);
    EXPECT_LE(f.kps.size(), 1000u);
    EXPECT_GE(f.kps.size(), 950u);

    std::vector<int> perLevel(8, 0);
    int previousLevel = 0;
    for (const cv::KeyPoint& kp : f.kps) {
        ASSERT_GE(kp.octave, 0);
        ASSERT_LT(kp.octave, 8);
        EXPECT_GE(kp.octave, previousLevel) << "keypoints come ordered by level";
        previousLevel = kp.octave;
        ++perLevel[static_cast<size_t>(kp.octave)];
        const float s = orb.scaleFactors()[static_cast<size_t>(kp.octave)];
        EXPECT_FLOAT_EQ(kp.size, 31.0f * s);
        EXPECT_GE(kp.angle, 0.0f);
        EXPECT_LT(kp.angle, 360.0f);
        EXPECT_GE(kp.response, 7.0f);
        // The border band stays free at every level.
        EXPECT_GE(kp.pt.x, 16.0f * s - 1e-3f);
        EXPECT_GE(kp.pt.y, 16.0f * s - 1e-3f);
        EXPECT_LT(kp.pt.x, static_cast<float>(img.cols) - 15.0f * s);
        EXPECT_LT(kp.pt.y, static_cast<float>(img.rows) - 15.0f * s);
    }
    for (size_t l = 0; l < 8; ++l) {
        EXPECT_LE(perLevel[l], orb.featuresPerLevel()[l]) << "level " << l;
        EXPECT_GE(perLevel[l], orb.featuresPerLevel()[l] * 9 / 10) << "level " << l;
    }
}

TEST(OrbExtractor, FeaturesCoverTheImage) {
    // The quadtree spreads features: every cell of a coarse 4 x 3 grid over
    // the level-0 image gets a share, not just the most contrasted region.
    OrbExtractor orb(OrbParams{});
    cv::Mat img = test::makeTexture(kVga, 2);
    // A quarter of the image with 4x the contrast would win every
    // response-only selection.
    cv::Mat strong = img(cv::Rect(0, 0, 376, 240));
    strong.convertTo(strong, CV_8U, 3.0, -256.0);
    const Features f = extract(orb, img);
    std::vector<int> cells(12, 0);
    for (const cv::KeyPoint& kp : f.kps) {
        if (kp.octave != 0) continue;
        const int c = std::min(3, static_cast<int>(kp.pt.x / 188.0f));
        const int r = std::min(2, static_cast<int>(kp.pt.y / 160.0f));
        ++cells[static_cast<size_t>(r * 4 + c)];
    }
    const int total = orb.featuresPerLevel()[0];
    for (size_t c = 0; c < cells.size(); ++c)
        EXPECT_GE(cells[c], total / 12 / 3) << "cell " << c << " of a 4 x 3 grid";
}

TEST(OrbExtractor, IsDeterministic) {
    OrbExtractor orb(OrbParams{});
    const cv::Mat img = test::makeTexture(kVga, 4);
    const Features a = extract(orb, img);
    const Features b = extract(orb, img.clone());
    ASSERT_FALSE(a.kps.empty());
    EXPECT_TRUE(identical(a, b));
    // A second extractor with the same params gives the same result too.
    OrbExtractor other(OrbParams{});
    EXPECT_TRUE(identical(a, extract(other, img)));
    // Independent of OpenCV's worker threads (resize and blur may split rows).
    const int threads = cv::getNumThreads();
    cv::setNumThreads(2);  // all this machine's cores; TBB caps it there
    const Features two = extract(orb, img);
    cv::setNumThreads(1);
    const Features single = extract(orb, img);
    cv::setNumThreads(threads);
    EXPECT_TRUE(identical(a, single));
    EXPECT_TRUE(identical(a, two));
    // A view into a larger image (non-continuous rows) gives the same too.
    cv::Mat big(img.rows + 20, img.cols + 40, CV_8UC1, cv::Scalar(0));
    img.copyTo(big(cv::Rect(30, 10, img.cols, img.rows)));
    EXPECT_TRUE(identical(a, extract(orb, big(cv::Rect(30, 10, img.cols, img.rows)))));
}

TEST(OrbExtractor, ConcurrentExtractionMatchesSequential) {
    OrbExtractor orb(OrbParams{});
    const cv::Mat img1 = test::makeTexture(kVga, 5), img2 = test::makeTexture(kVga, 6);
    const Features ref1 = extract(orb, img1), ref2 = extract(orb, img2);
    for (int round = 0; round < 3; ++round) {
        Features a1, a2, b1;
        std::thread t1([&] { a1 = extract(orb, img1); });
        std::thread t2([&] { a2 = extract(orb, img2); });
        std::thread t3([&] { b1 = extract(orb, img1); });
        t1.join();
        t2.join();
        t3.join();
        EXPECT_TRUE(identical(a1, ref1));
        EXPECT_TRUE(identical(a2, ref2));
        EXPECT_TRUE(identical(b1, ref1));
    }
}

// Nearest neighbour of descriptor `row` of `d` among `other`'s rows, with
// Lowe's ratio test (0.8): its row (-1 when ambiguous) and distance.
std::pair<int, int> nearest(const cv::Mat& d, int row, const cv::Mat& other) {
    int best = -1, bestDist = 257, secondDist = 257;
    for (int j = 0; j < other.rows; ++j) {
        const int dist = descriptorDistance(d.ptr<uint8_t>(row), other.ptr<uint8_t>(j));
        if (dist < bestDist) {
            secondDist = bestDist;
            bestDist = dist;
            best = j;
        } else if (dist < secondDist) {
            secondDist = dist;
        }
    }
    if (5 * bestDist >= 4 * secondDist) best = -1;
    return {best, bestDist};
}

// Where a feature found on a coarse level is reported: cv::resize puts the
// centre of level pixel x over image coordinate (x + 0.5) * W0 / Wl - 0.5,
// pixel centres at integers as in the camera model. Taking x * 1.2^l
// instead put features of level 7 1.3 px up and left of where they are.
// Seen here as features found on levels 0-2 of an image and three levels
// up in the same image zoomed by 1.2^3: on average they lie where the zoom
// sends them.
TEST(OrbExtractor, CoarseLevelsReportWhereTheirPixelsLieInTheImage) {
    OrbExtractor orb(OrbParams{});
    constexpr int kLevels = 3;
    const double zoom = std::pow(1.2, kLevels);
    const cv::Mat A = cv::getRotationMatrix2D(cv::Point2f(376, 240), 0, zoom);
    int n = 0;
    double dx = 0, dy = 0;
    for (uint64_t seed : {7, 8, 9, 10}) {
        const cv::Mat img = test::makeTexture(kVga, seed);
        const Features f1 = extract(orb, img), f2 = extract(orb, test::warp(img, A, kVga));
        for (size_t i = 0; i < f1.kps.size(); ++i) {
            if (f1.kps[i].octave > 2) continue;
            const cv::Point2f p = test::apply(A, f1.kps[i].pt);
            if (p.x < 40 || p.y < 40 || p.x > 712 || p.y > 440) continue;
            const auto [best, bestDist] = nearest(f1.desc, static_cast<int>(i), f2.desc);
            if (best < 0 || bestDist > 50) continue;
            const cv::KeyPoint& k2 = f2.kps[static_cast<size_t>(best)];
            if (k2.octave != f1.kps[i].octave + kLevels) continue;
            if (cv::norm(k2.pt - p) > 0.1 * static_cast<double>(k2.size)) continue;
            dx += static_cast<double>(k2.pt.x - p.x);
            dy += static_cast<double>(k2.pt.y - p.y);
            ++n;
        }
    }
    ASSERT_GE(n, 100);
    dx /= n;
    dy /= n;
    std::printf("%d features from levels 0-2 to levels 3-5, %d up: mean offset (%.3f, %.3f) px\n", n, kLevels, dx, dy);
    // x * 1.2^l gave (-0.39, -0.23).
    EXPECT_NEAR(dx, 0.0, 0.1);
    EXPECT_NEAR(dy, 0.0, 0.1);
}

// Repeatability under a similarity transform: brute-force mutual nearest
// neighbours (with a ratio test) between the two images; nearly all should
// land where the transform sends them, their orientation must turn with the
// image and their level must follow the scale change.
struct Repeatability {
    int matches = 0, consistent = 0, angleOk = 0;
    double octaveShift = 0;  // sum over consistent matches of octave2 - octave1
};

Repeatability repeatability(double angleDeg, double scale, uint64_t seed) {
    OrbExtractor orb(OrbParams{});
    const cv::Mat img = test::makeTexture(kVga, seed);
    const cv::Point2f center(376, 240);
    const cv::Mat A = cv::getRotationMatrix2D(center, angleDeg, scale);
    const cv::Mat warped = test::warp(img, A, kVga);
    const Features f1 = extract(orb, img), f2 = extract(orb, warped);

    // Rotation of the image direction (image axes, y down).
    const double a = A.at<double>(0, 0), b = A.at<double>(1, 0);
    const double turnDeg = std::atan2(b, a) * 180.0 / CV_PI;

    Repeatability r;
    for (int i = 0; i < f1.desc.rows; ++i) {
        const cv::Point2f p = test::apply(A, f1.kps[static_cast<size_t>(i)].pt);
        // Only features whose transformed patch lies well inside image 2.
        if (p.x < 40 || p.y < 40 || p.x > 712 || p.y > 440) continue;
        const auto [j, dist] = nearest(f1.desc, i, f2.desc);
        if (j < 0 || dist > 64 || nearest(f2.desc, j, f1.desc).first != i) continue;
        ++r.matches;
        const cv::KeyPoint& k1 = f1.kps[static_cast<size_t>(i)];
        const cv::KeyPoint& k2 = f2.kps[static_cast<size_t>(j)];
        const float tolerance = 3.0f * k2.size / 31.0f;
        if (cv::norm(p - k2.pt) > static_cast<double>(tolerance)) continue;
        ++r.consistent;
        r.octaveShift += k2.octave - k1.octave;
        double d = static_cast<double>(k2.angle) - (static_cast<double>(k1.angle) + turnDeg);
        d = std::remainder(d, 360.0);
        if (std::fabs(d) < 15.0) ++r.angleOk;
    }
    return r;
}

void expectRepeatable(double angleDeg, double scale, int minMatches) {
    const Repeatability r = repeatability(angleDeg, scale, 7);
    ASSERT_GT(r.matches, 0);
    ASSERT_GT(r.consistent, 0);
    const double precision = static_cast<double>(r.consistent) / r.matches;
    const double angleRate = static_cast<double>(r.angleOk) / r.consistent;
    const double shift = r.octaveShift / r.consistent;
    std::printf(
        "rotation %.0f deg, scale %.2f: %d mutual matches, %.1f %% consistent, "
        "%.1f %% with the expected orientation, mean level shift %.2f\n",
        angleDeg, scale, r.matches, 100 * precision, 100 * angleRate, shift);
    EXPECT_GE(r.matches, minMatches);
    EXPECT_GE(precision, 0.95);
    EXPECT_GE(angleRate, 0.95);
    // A zoom by s moves a feature log(s) / log(1.2) levels up the pyramid.
    EXPECT_NEAR(shift, std::log(scale) / std::log(1.2), 0.5);
}

// About 1000 features per image; a zoom leaves only 1 / s^2 of image 1 in view.
TEST(OrbRepeatability, Rotation30) {
    expectRepeatable(30, 1.0, 250);
}
TEST(OrbRepeatability, Rotation90) {
    expectRepeatable(90, 1.0, 220);
}
TEST(OrbRepeatability, Scale12) {
    expectRepeatable(0, 1.2, 200);
}
TEST(OrbRepeatability, Scale15) {
    expectRepeatable(0, 1.5, 100);
}
TEST(OrbRepeatability, Rotation30Scale12) {
    expectRepeatable(30, 1.2, 170);
}

}  // namespace
}  // namespace slam
