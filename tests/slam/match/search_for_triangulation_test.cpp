#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "slam/match/orb_matcher.h"

namespace slam {
namespace {

// Synthetic 3D points seen by two cameras with exact ground truth: each
// point has a random descriptor, its view-2 feature the same with 8 bits
// flipped. Decoys in view 2 have even closer descriptors but lie off the
// epipolar line.
struct EpipolarScene {
    Eigen::Matrix3d K, F12;
    std::vector<cv::KeyPoint> kps1, kps2;
    cv::Mat desc1, desc2;
    std::vector<int> truth12;  // view-2 index of each view-1 feature (-1: none)
    std::vector<char> decoy2;
    FeatureGrid grid2;
    std::vector<float> scales, sigma2;
};

void flipBits(uint8_t* d, int n, cv::RNG& rng) {
    std::vector<int> bits(256);
    std::iota(bits.begin(), bits.end(), 0);
    for (int k = 0; k < n; ++k) {
        const int j = rng.uniform(k, 256);
        std::swap(bits[static_cast<size_t>(k)], bits[static_cast<size_t>(j)]);
        d[bits[static_cast<size_t>(k)] / 8] ^=
            static_cast<uint8_t>(1u << (bits[static_cast<size_t>(k)] % 8));
    }
}

// decoysInBand: the decoys lie just inside the epipolar band of their level
// (95 % of its half-width) with descriptors closer than the true match's, so
// that a search which misses the band's edge picks a different feature.
EpipolarScene makeScene(const Eigen::Vector3d& centre2, uint64_t seed, bool decoysInBand = false) {
    EpipolarScene s;
    s.K << 450, 0, 376, 0, 450, 240, 0, 0, 1;
    for (int l = 0; l < 8; ++l) {
        s.scales.push_back(std::pow(1.2f, static_cast<float>(l)));
        s.sigma2.push_back(s.scales.back() * s.scales.back());
    }
    // Camera 1 at the origin; camera 2 turned 4 deg about y, centre centre2.
    const Eigen::Matrix3d R21 =
        Eigen::AngleAxisd(4.0 * M_PI / 180, Eigen::Vector3d::UnitY()).matrix();
    const Eigen::Vector3d t21 = -R21 * centre2;
    Eigen::Matrix3d tx;
    tx << 0, -t21.z(), t21.y(), t21.z(), 0, -t21.x(), -t21.y(), t21.x(), 0;
    const Eigen::Matrix3d Kinv = s.K.inverse();
    const Eigen::Matrix3d F21 = Kinv.transpose() * tx * R21 * Kinv;  // x2^T F21 x1 = 0
    s.F12 = F21.transpose();

    cv::RNG rng(seed);
    std::vector<cv::KeyPoint> view2;
    std::vector<std::vector<uint8_t>> desc2Rows;
    std::vector<int> owner2;  // view-1 index a view-2 feature belongs to, -1 decoy
    std::vector<std::vector<uint8_t>> desc1Rows;
    auto project = [&](const Eigen::Vector3d& pc) {
        const Eigen::Vector3d p = s.K * pc;
        return Eigen::Vector2d(p.x() / p.z(), p.y() / p.z());
    };
    auto inside = [](const Eigen::Vector2d& p) {
        return p.x() > 20 && p.y() > 20 && p.x() < 732 && p.y() < 460;
    };
    while (s.kps1.size() < 600) {
        const Eigen::Vector3d X(rng.uniform(-4.0, 4.0), rng.uniform(-2.5, 2.5),
                                rng.uniform(5.0, 12.0));
        const Eigen::Vector2d u1 = project(X), u2 = project(R21 * X + t21);
        if (!inside(u1) || !inside(u2)) continue;
        const int octave = rng.uniform(0, 4);
        const float angle = rng.uniform(0.f, 360.f);
        cv::KeyPoint k1(cv::Point2f(static_cast<float>(u1.x() + rng.gaussian(0.3)),
                                    static_cast<float>(u1.y() + rng.gaussian(0.3))),
                        31.f * s.scales[static_cast<size_t>(octave)], angle, 0, octave);
        cv::KeyPoint k2(cv::Point2f(static_cast<float>(u2.x() + rng.gaussian(0.3)),
                                    static_cast<float>(u2.y() + rng.gaussian(0.3))),
                        k1.size,
                        std::fmod(angle + 340.f + static_cast<float>(rng.gaussian(2.0)), 360.f), 0,
                        octave);
        std::vector<uint8_t> d(32);
        for (auto& b : d) b = static_cast<uint8_t>(rng.uniform(0, 256));
        std::vector<uint8_t> d2 = d;
        flipBits(d2.data(), 8, rng);
        const int i1 = static_cast<int>(s.kps1.size());
        s.kps1.push_back(k1);
        desc1Rows.push_back(d);
        view2.push_back(k2);
        desc2Rows.push_back(d2);
        owner2.push_back(i1);
        if (i1 % 3 == 0) {
            // Decoy: 4 bits from the view-1 descriptor (closer than the true
            // match), 15 px off the epipolar line of k1.
            const Eigen::Vector3d line = s.F12.transpose() * Eigen::Vector3d(k1.pt.x, k1.pt.y, 1);
            const Eigen::Vector2d n = line.head<2>().normalized();
            std::vector<uint8_t> dd = d;
            flipBits(dd.data(), decoysInBand ? 7 : 4, rng);
            cv::KeyPoint kd = k2;
            // The line's distance at k2 itself (noise) plus the decoy's offset.
            const double onLine = line.x() * static_cast<double>(k2.pt.x) +
                                  line.y() * static_cast<double>(k2.pt.y) + line.z();
            const double offset = decoysInBand
                                      ? 0.95 * std::sqrt(3.84) * static_cast<double>(s.scales[static_cast<size_t>(octave)]) -
                                            onLine / line.head<2>().norm()
                                      : 15.0;
            kd.pt += cv::Point2f(static_cast<float>(offset * n.x()), static_cast<float>(offset * n.y()));
            view2.push_back(kd);
            desc2Rows.push_back(dd);
            owner2.push_back(-1);
        }
    }
    // Shuffle view 2 so that indices carry no information.
    std::vector<size_t> order(view2.size());
    std::iota(order.begin(), order.end(), 0);
    for (size_t k = order.size() - 1; k > 0; --k)
        std::swap(order[k], order[static_cast<size_t>(rng.uniform(0, static_cast<int>(k) + 1))]);
    s.truth12.assign(s.kps1.size(), -1);
    s.desc1.create(static_cast<int>(s.kps1.size()), 32, CV_8U);
    for (size_t i = 0; i < desc1Rows.size(); ++i)
        std::copy(desc1Rows[i].begin(), desc1Rows[i].end(),
                  s.desc1.ptr<uint8_t>(static_cast<int>(i)));
    s.desc2.create(static_cast<int>(view2.size()), 32, CV_8U);
    for (size_t k = 0; k < order.size(); ++k) {
        const size_t src = order[k];
        s.kps2.push_back(view2[src]);
        std::copy(desc2Rows[src].begin(), desc2Rows[src].end(),
                  s.desc2.ptr<uint8_t>(static_cast<int>(k)));
        s.decoy2.push_back(owner2[src] < 0);
        if (owner2[src] >= 0) s.truth12[static_cast<size_t>(owner2[src])] = static_cast<int>(k);
    }
    s.grid2 = FeatureGrid(s.kps2, {0, 752, 0, 480});
    return s;
}

TEST(SearchForTriangulation, FindsTheTrueMatchesAlongEpipolarLines) {
    const EpipolarScene s = makeScene(Eigen::Vector3d(0.6, 0.1, 0.05), 1);
    std::vector<std::pair<size_t, size_t>> pairs;
    const int n = searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, {}, s.grid2, s.F12,
                                         s.scales, s.sigma2, pairs);
    ASSERT_EQ(n, static_cast<int>(pairs.size()));
    int correct = 0;
    for (const auto& [i1, i2] : pairs) {
        EXPECT_FALSE(s.decoy2[i2]) << "decoy off the epipolar line matched";
        correct += s.truth12[i1] == static_cast<int>(i2);
    }
    EXPECT_EQ(correct, n);
    EXPECT_GE(n, 570);  // of 600; a few lose to look-alikes or the ratio test
    EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));

    // The same with explicit candidate lists (every view-2 feature).
    std::vector<size_t> everyone(s.kps2.size());
    std::iota(everyone.begin(), everyone.end(), 0);
    const std::vector<std::vector<size_t>> candidates(s.kps1.size(), everyone);
    std::vector<std::pair<size_t, size_t>> viaCandidates;
    searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, {}, s.grid2, s.F12, s.scales,
                           s.sigma2, viaCandidates, {}, &candidates);
    EXPECT_EQ(viaCandidates, pairs);
}

// The line search must find exactly what an exhaustive search finds (every
// view-2 feature a candidate of every view-1 feature), wherever the epipole
// lies: inside the image (forward motion, KITTI's case), far outside it
// (sideways), and with descriptor look-alikes that make ties and ratio
// rejections frequent.
TEST(SearchForTriangulation, LineSearchEqualsExhaustiveSearch) {
    const std::vector<Eigen::Vector3d> centres = {
        {0.6, 0.1, 0.05}, {0.02, 0.01, 0.9}, {-0.05, 0.3, -0.6}, {0.4, -0.4, 0.4}, {1e-4, 0.5, 0}};
    for (size_t c = 0; c < centres.size(); ++c) {
        for (int ties = 0; ties < 2; ++ties) {
            EpipolarScene s = makeScene(centres[c], 40 + c, true);
            // Only the four levels in use: the widest band is then that of
            // the coarsest features, whose decoys sit at its very edge.
            s.scales.resize(4);
            s.sigma2.resize(4);
            if (ties) {
                // Groups of five view-2 features share one descriptor.
                for (int r = 0; r < s.desc2.rows; ++r) s.desc2.row(r / 5 * 5).copyTo(s.desc2.row(r));
            }
            std::vector<char> skip2(s.kps2.size(), 0);
            for (size_t i = 0; i < skip2.size(); i += 7) skip2[i] = 1;
            TriangulationSearchParams params;
            params.checkOrientation = false;
            std::vector<std::pair<size_t, size_t>> viaLine, exhaustive;
            searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, skip2, s.grid2, s.F12,
                                   s.scales, s.sigma2, viaLine, params);
            std::vector<size_t> everyone(s.kps2.size());
            std::iota(everyone.begin(), everyone.end(), 0);
            const std::vector<std::vector<size_t>> candidates(s.kps1.size(), everyone);
            searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, skip2, s.grid2, s.F12,
                                   s.scales, s.sigma2, exhaustive, params, &candidates);
            EXPECT_EQ(viaLine, exhaustive) << "camera 2 at " << centres[c].transpose()
                                           << (ties ? ", with ties" : "");
            EXPECT_GE(exhaustive.size(), ties ? 50u : 300u);
            if (!ties) {
                int decoys = 0;
                for (const auto& [i1, i2] : exhaustive) decoys += s.decoy2[i2];
                EXPECT_GE(decoys, 100) << "the decoys inside the band are the best matches";
            }
        }
    }
}

TEST(SearchForTriangulation, HonoursSkipMasks) {
    const EpipolarScene s = makeScene(Eigen::Vector3d(0.6, 0.1, 0.05), 2);
    std::vector<char> skip1(s.kps1.size(), 0), skip2(s.kps2.size(), 0);
    for (size_t i = 0; i < skip1.size(); i += 5) skip1[i] = 1;
    for (size_t i = 1; i < skip1.size(); i += 5) skip2[static_cast<size_t>(s.truth12[i])] = 1;
    std::vector<std::pair<size_t, size_t>> pairs;
    searchForTriangulation(s.kps1, s.desc1, skip1, s.kps2, s.desc2, skip2, s.grid2, s.F12, s.scales,
                           s.sigma2, pairs);
    ASSERT_GE(pairs.size(), 300u);
    for (const auto& [i1, i2] : pairs) {
        EXPECT_FALSE(skip1[i1]);
        EXPECT_FALSE(skip2[i2]);
        EXPECT_EQ(s.truth12[i1], static_cast<int>(i2));
    }
}

TEST(SearchForTriangulation, RotationCheckDropsFlippedFeatures) {
    EpipolarScene s = makeScene(Eigen::Vector3d(0.6, 0.1, 0.05), 3);
    // Turn 5 % of the true view-2 features by 180 deg: under a tenth of the
    // main bin, so the histogram drops them (10 % or more would be kept as
    // a second mode, as in ORB-SLAM2).
    std::vector<char> flipped(s.kps1.size(), 0);
    for (size_t i = 0; i < s.kps1.size(); i += 20) {
        cv::KeyPoint& kp = s.kps2[static_cast<size_t>(s.truth12[i])];
        kp.angle = std::fmod(kp.angle + 180.f, 360.f);
        flipped[i] = 1;
    }
    std::vector<std::pair<size_t, size_t>> checked, unchecked;
    TriangulationSearchParams noCheck;
    noCheck.checkOrientation = false;
    searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, {}, s.grid2, s.F12, s.scales,
                           s.sigma2, checked);
    searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, {}, s.grid2, s.F12, s.scales,
                           s.sigma2, unchecked, noCheck);
    int flippedChecked = 0, flippedUnchecked = 0;
    for (const auto& p : checked) flippedChecked += flipped[p.first];
    for (const auto& p : unchecked) flippedUnchecked += flipped[p.first];
    EXPECT_GE(flippedUnchecked, 25);
    EXPECT_EQ(flippedChecked, 0);
    EXPECT_EQ(checked.size() + static_cast<size_t>(flippedUnchecked), unchecked.size());
}

TEST(SearchForTriangulation, SkipsFeaturesNearTheEpipole) {
    // Forward motion puts the epipole in the image centre, where rays from
    // both views are nearly parallel and depth is unobservable.
    const EpipolarScene s = makeScene(Eigen::Vector3d(0.02, 0.01, 0.8), 4);
    std::vector<std::pair<size_t, size_t>> pairs;
    searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, {}, s.grid2, s.F12, s.scales,
                           s.sigma2, pairs);
    ASSERT_GE(pairs.size(), 300u);
    // Epipole of view 2: camera 1's centre seen from camera 2.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(s.F12, Eigen::ComputeFullV);
    const Eigen::Vector3d e = svd.matrixV().col(2);
    const Eigen::Vector2d e2 = e.head<2>() / e.z();
    ASSERT_GT(e2.x(), 0);
    ASSERT_LT(e2.x(), 752);
    auto nearEpipole = [&](const cv::KeyPoint& kp) {
        const double d2 = (Eigen::Vector2d(kp.pt.x, kp.pt.y) - e2).squaredNorm();
        return d2 < 100.0 * static_cast<double>(s.scales[static_cast<size_t>(kp.octave)]);
    };
    int trueNear = 0;
    for (size_t i2 = 0; i2 < s.kps2.size(); ++i2)
        trueNear += !s.decoy2[i2] && nearEpipole(s.kps2[i2]);
    EXPECT_GT(trueNear, 0) << "the scene must put some features near the epipole";
    for (const auto& [i1, i2] : pairs) {
        EXPECT_FALSE(nearEpipole(s.kps2[i2]));
        EXPECT_EQ(s.truth12[i1], static_cast<int>(i2));
    }
}

TEST(SearchForTriangulation, RejectsInconsistentInput) {
    const EpipolarScene s = makeScene(Eigen::Vector3d(0.6, 0.1, 0.05), 5);
    std::vector<std::pair<size_t, size_t>> pairs;
    EXPECT_EQ(searchForTriangulation(s.kps1, s.desc1, std::vector<char>(3, 0), s.kps2, s.desc2, {},
                                     s.grid2, s.F12, s.scales, s.sigma2, pairs),
              0);
    EXPECT_EQ(searchForTriangulation(s.kps1, s.desc1, {}, s.kps2, s.desc2, {}, s.grid2, s.F12, {},
                                     s.sigma2, pairs),
              0);
    EXPECT_TRUE(pairs.empty());
}

}  // namespace
}  // namespace slam
