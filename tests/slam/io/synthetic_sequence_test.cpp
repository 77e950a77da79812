// The synthetic scenes: deterministic, consistent with their ground truth,
// textured enough for ORB, and flown like a drone.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/io/sequence.h"
#include "slam/io/synthetic_sequence.h"

namespace slam {
namespace {

std::unique_ptr<SyntheticSequence> open(const std::string& spec) {
    auto s = SyntheticSequence::open(spec);
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return s.ok() ? std::move(*s) : nullptr;
}

// Normalised cross-correlation of two equally sized float patches.
double ncc(const cv::Mat& a, const cv::Mat& b) {
    cv::Scalar ma, sa, mb, sb;
    cv::meanStdDev(a, ma, sa);
    cv::meanStdDev(b, mb, sb);
    if (sa[0] < 1e-6 || sb[0] < 1e-6) return 0.0;
    cv::Mat da = a - ma[0], db = b - mb[0];
    return da.dot(db) / (static_cast<double>(a.total()) * sa[0] * sb[0]);
}

cv::Mat toFloat(const cv::Mat& img) {
    cv::Mat f;
    img.convertTo(f, CV_32F);
    return f;
}

// Bilinearly sampled size x size patch of a CV_32F image centred at c.
cv::Mat patch(const cv::Mat& img, const cv::Point2d& c, int size) {
    cv::Mat out;
    cv::getRectSubPix(img, {size, size},
                      cv::Point2f(static_cast<float>(c.x), static_cast<float>(c.y)), out);
    return out;
}

TEST(SyntheticSequence, SameSeedGivesIdenticalImages) {
    auto a = open("room_short?seed=7");
    auto b = open("room_short?seed=7");
    auto c = open("room_short?seed=8");
    ASSERT_TRUE(a && b && c);
    for (size_t i : {0u, 123u}) {
        const cv::Mat ia = a->image(i).value(), ib = b->image(i).value(), ic = c->image(i).value();
        ASSERT_EQ(ia.type(), CV_8UC1);
        ASSERT_EQ(ia.size(), cv::Size(752, 480));
        EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0) << "frame " << i;
        EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1) / static_cast<double>(ia.total()), 10.0)
            << "frame " << i;
    }
}

TEST(SyntheticSequence, ImagesDoNotDependOnTheThreadCount) {
    auto s = open("room_short?noise=2");
    ASSERT_TRUE(s);
    const int threads = cv::getNumThreads();
    const cv::Mat many = s->image(40).value();
    cv::setNumThreads(1);
    const cv::Mat one = s->image(40).value();
    cv::setNumThreads(threads);
    EXPECT_EQ(cv::norm(many, one, cv::NORM_INF), 0.0);
}

struct Reprojection {
    int tested = 0;
    int consistent = 0;  // predicted position matches as well as the best nearby
    double meanShiftX = 0, meanShiftY = 0, meanNcc = 0;
};

// Back-projects textured pixels of frame i with the rendered depth, moves
// them into frame j with Tji and compares 11x11 patches there. Where the
// patch really went is searched on a quarter-pixel grid within +-2 px.
Reprojection reproject(const SyntheticSequence& s, size_t i, size_t j, const SE3& Tji) {
    const PinholeCamera cam = PinholeCamera::create(s.camera()).value();
    const cv::Mat ii = toFloat(s.image(i).value()), ij = toFloat(s.image(j).value());
    const cv::Mat di = s.depth(i), dj = s.depth(j);
    Reprojection r;
    for (int v = 16; v < 480 - 16; v += 24)
        for (int u = 16; u < 752 - 16; u += 24) {
            const double z = di.at<float>(v, u);
            const Eigen::Vector3d pj = Tji * (cam.unproject({u, v}) * z);
            const Eigen::Vector2d q = cam.project(pj);
            if (q.x() < 12 || q.y() < 12 || q.x() > 752 - 12 || q.y() > 480 - 12) continue;
            // Skip points hidden in frame j (depth there is nearer).
            const float zj =
                dj.at<float>(static_cast<int>(q.y() + 0.5), static_cast<int>(q.x() + 0.5));
            if (std::abs(static_cast<double>(zj) - pj.z()) > 0.05) continue;
            const cv::Mat a = patch(ii, {static_cast<double>(u), static_cast<double>(v)}, 11);
            cv::Scalar mean, sd;
            cv::meanStdDev(a, mean, sd);
            if (sd[0] < 12) continue;  // flat texture says nothing about position
            double best = -2.0, bx = 0.0, by = 0.0;
            for (double dy = -2; dy <= 2; dy += 0.25)
                for (double dx = -2; dx <= 2; dx += 0.25) {
                    const double c = ncc(a, patch(ij, {q.x() + dx, q.y() + dy}, 11));
                    if (c > best) {
                        best = c;
                        bx = dx;
                        by = dy;
                    }
                }
            const double predicted = ncc(a, patch(ij, {q.x(), q.y()}, 11));
            ++r.tested;
            // A straight edge matches equally well along itself, so compare
            // scores, not positions.
            if (predicted >= best - 0.02) ++r.consistent;
            r.meanShiftX += bx;
            r.meanShiftY += by;
            r.meanNcc += predicted;
        }
    if (r.tested > 0) {
        r.meanShiftX /= r.tested;
        r.meanShiftY /= r.tested;
        r.meanNcc /= r.tested;
    }
    return r;
}

TEST(SyntheticSequence, RenderedTextureMovesWithTheGroundTruthPoses) {
    auto s = open("room_short");
    ASSERT_TRUE(s);
    const size_t i = 30, j = 32;  // 0.1 s and about 7 cm apart
    const Reprojection r = reproject(*s, i, j, s->Twc(j).inverse() * s->Twc(i));
    ASSERT_GT(r.tested, 200);
    EXPECT_GT(static_cast<double>(r.consistent) / r.tested, 0.9)
        << r.consistent << " of " << r.tested;
    // No bias: a half-pixel-centre or pose-convention slip shows here.
    EXPECT_LT(std::abs(r.meanShiftX), 0.1);
    EXPECT_LT(std::abs(r.meanShiftY), 0.1);
    EXPECT_GT(r.meanNcc, 0.9);
    // The check has teeth: the pose of the next frame (3.5 cm off) fails it.
    const Reprojection wrong = reproject(*s, i, j, s->Twc(j + 1).inverse() * s->Twc(i));
    EXPECT_LT(static_cast<double>(wrong.consistent) / wrong.tested, 0.3);
}

TEST(SyntheticSequence, EveryFrameHasPlentyOfOrbFeatures) {
    auto s = open("room_loop");
    ASSERT_TRUE(s);
    auto orb = cv::ORB::create(3000, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
    for (size_t i = 0; i < s->size(); i += 60) {
        std::vector<cv::KeyPoint> kp;
        orb->detect(s->image(i).value(), kp);
        EXPECT_GE(kp.size(), 1500u) << "frame " << i;
    }
}

TEST(SyntheticSequence, FliesASmoothClosedLoopLikeADrone) {
    auto s = open("room_loop");
    ASSERT_TRUE(s);
    ASSERT_EQ(s->size(), 600u);
    const Trajectory& gt = *s->groundTruth();
    const double dt = 1.0 / s->camera().fps;
    double minSpeed = 1e9, maxSpeed = 0, maxTurn = 0;
    for (size_t k = 1; k < gt.size(); ++k) {
        const double speed = (gt[k].Twc.translation() - gt[k - 1].Twc.translation()).norm() / dt;
        minSpeed = std::min(minSpeed, speed);
        maxSpeed = std::max(maxSpeed, speed);
        maxTurn =
            std::max(maxTurn, gt[k].Twc.rotation().angularDistance(gt[k - 1].Twc.rotation()) / dt);
        EXPECT_TRUE(s->scene().isFree(gt[k].Twc.translation(), 0.5)) << "frame " << k;
    }
    EXPECT_GT(minSpeed, 0.5);
    EXPECT_LT(maxSpeed, 1.5);
    EXPECT_LT(maxTurn, 0.8);  // rad/s
    // Back at the start after one loop (22 s = 440 frames) ...
    EXPECT_LT((gt[440].Twc.translation() - gt[0].Twc.translation()).norm(), 1e-9);
    EXPECT_LT(gt[440].Twc.rotation().angularDistance(gt[0].Twc.rotation()), 1e-9);
    // ... having gone somewhere, and translating from the first frames on.
    EXPECT_GT((gt[220].Twc.translation() - gt[0].Twc.translation()).norm(), 4.0);
    EXPECT_GT((gt[10].Twc.translation() - gt[0].Twc.translation()).norm(), 0.25);

    auto shortSeq = open("room_short");
    ASSERT_TRUE(shortSeq);
    ASSERT_EQ(shortSeq->size(), 200u);
    EXPECT_LT(
        ((*shortSeq->groundTruth())[199].Twc.translation() - gt[199].Twc.translation()).norm(),
        1e-12);
}

TEST(SyntheticSequence, BlanksTheRequestedFrames) {
    auto s = open("room_short?blank=5-7&frames=10");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->size(), 10u);
    for (size_t i : {5u, 6u, 7u}) EXPECT_EQ(cv::countNonZero(s->image(i).value()), 0) << i;
    EXPECT_GT(cv::countNonZero(s->image(4).value()), 300000);
    EXPECT_GT(cv::countNonZero(s->image(8).value()), 300000);
}

TEST(SyntheticSequence, NoiseAndLightOptionsDoWhatTheySay) {
    auto clean = open("room_short?frames=60");
    auto noisy = open("room_short?frames=60&noise=2");
    auto lit = open("room_short?frames=60&light=0.2");
    ASSERT_TRUE(clean && noisy && lit);
    cv::Mat c = toFloat(clean->image(10).value()), n = toFloat(noisy->image(10).value());
    cv::Scalar mean, sd;
    cv::meanStdDev(n - c, mean, sd);
    EXPECT_NEAR(mean[0], 0.0, 0.05);
    EXPECT_NEAR(sd[0], 2.0, 0.2);  // rounding to 8 bits adds about 0.3 in quadrature
    // The light option scales intensities by a slowly varying gain.
    std::vector<double> ratios;
    for (size_t i : {0u, 25u, 50u}) {
        const double a = cv::mean(clean->image(i).value())[0],
                     b = cv::mean(lit->image(i).value())[0];
        ratios.push_back(b / a);
        EXPECT_GT(b / a, 0.75);
        EXPECT_LT(b / a, 1.25);
    }
    EXPECT_GT(*std::max_element(ratios.begin(), ratios.end()) -
                  *std::min_element(ratios.begin(), ratios.end()),
              0.05);
}

TEST(SyntheticSequence, DistortedImagesMatchTheUndistortedViewThroughTheCameraModel) {
    auto plain = open("room_short?frames=2");
    auto distorted = open("room_short?frames=2&distort=1");
    ASSERT_TRUE(plain && distorted);
    const PinholeCamera cam = PinholeCamera::create(distorted->camera()).value();
    ASSERT_TRUE(cam.distorted());
    const cv::Mat a = toFloat(distorted->image(1).value()), b = toFloat(plain->image(1).value());
    std::vector<cv::Point2f> px;
    for (int v = 60; v < 420; v += 30)
        for (int u = 60; u < 700; u += 30)
            px.emplace_back(static_cast<float>(u), static_cast<float>(v));
    const auto und = cam.undistortPoints(px);
    std::vector<double> scores;
    for (size_t k = 0; k < px.size(); ++k) {
        if (und[k].x < 10 || und[k].y < 10 || und[k].x > 742 || und[k].y > 470) continue;
        // Tiny patches: distortion changes the local scale by a few percent.
        const cv::Mat pa = patch(a, {px[k].x, px[k].y}, 5), pb = patch(b, {und[k].x, und[k].y}, 5);
        cv::Scalar m, sd;
        cv::meanStdDev(pa, m, sd);
        if (sd[0] > 12) scores.push_back(ncc(pa, pb));
    }
    ASSERT_GT(scores.size(), 100u);
    std::sort(scores.begin(), scores.end());
    EXPECT_GT(scores[scores.size() / 2], 0.9);
}

TEST(SyntheticSequence, SpecErrorsNameTheKey) {
    EXPECT_TRUE(parseSyntheticSpec("room_loop").ok());
    auto o =
        parseSyntheticSpec("room_short?seed=42&frames=30&noise=1.5&light=0.1&blank=3-9&distort=1");
    ASSERT_TRUE(o.ok()) << o.error().message;
    EXPECT_EQ(o->seed, 42u);
    EXPECT_EQ(o->frames, 30u);
    EXPECT_FLOAT_EQ(o->noise, 1.5f);
    EXPECT_EQ(o->blankFirst, 3);
    EXPECT_EQ(o->blankLast, 9);
    EXPECT_TRUE(o->distort);
    for (const char* bad :
         {"room_loop?seed=x", "room_loop?sed=3", "room_loop?blank=9-3", "room_loop?frames=1",
          "room_loop?seed", "hall?seed=1", "room_loop?light=2"}) {
        auto r = parseSyntheticSpec(bad);
        EXPECT_FALSE(r.ok()) << bad;
    }
    EXPECT_NE(parseSyntheticSpec("room_loop?sed=3").error().message.find("'sed'"),
              std::string::npos);
    auto viaFactory = openSequence("synthetic:room_short?seed=3&frames=5");
    ASSERT_TRUE(viaFactory.ok());
    EXPECT_EQ((*viaFactory)->size(), 5u);
}

}  // namespace
}  // namespace slam
