#include "slam/optimize/pose_graph.h"

#include <cstring>

#include <gtest/gtest.h>

#include "synthetic.h"

namespace slam {
namespace {

Eigen::Vector3d centreOf(const Sim3& Scw) {
    return Scw.inverse().translation();
}

struct Loop {
    std::vector<Sim3> truth;
    std::vector<PoseGraphNode> nodes;
    std::vector<PoseGraphEdge> edges;
};

// n keyframes on a circle of radius 5, looking outwards. The odometry edges
// carry the true relative motion with small noise; the initial estimates
// are the odometry chained with a scale drift of 2 % and a yaw drift of
// 0.5 degrees per step, as monocular tracking produces. One loop edge
// (n-1 -> 0) as loop detection would measure it.
Loop makeLoop(uint64_t seed, int n) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 1);
    Loop L;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        const SE3 Twc(Eigen::Quaterniond(Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY())),
                      Eigen::Vector3d(5 * std::cos(a), 0.1 * std::sin(3 * a), 5 * std::sin(a)));
        L.truth.push_back(Sim3(Twc.inverse()));
    }
    auto relative = [&](int i, int j) {
        return L.truth[static_cast<size_t>(j)] * L.truth[static_cast<size_t>(i)].inverse();
    };
    auto noisy = [&](const Sim3& S, double sigma) {
        const Eigen::Vector3d w(noise(rng), noise(rng), noise(rng));
        const Eigen::Vector3d t(noise(rng), noise(rng), noise(rng));
        return Sim3(
            Eigen::Quaterniond(Eigen::AngleAxisd(sigma * w.norm(), w.normalized())) * S.rotation(),
            S.translation() + sigma * t, S.scale() * std::exp(sigma * noise(rng)));
    };

    L.nodes.push_back({L.truth[0], true});
    const Sim3 drift(
        Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI / 180, Eigen::Vector3d::UnitY())),
        Eigen::Vector3d::Zero(), 1.02);
    for (int i = 1; i < n; ++i) {
        const Sim3 odo = noisy(relative(i - 1, i), 1e-3);
        L.edges.push_back({i - 1, i, odo, 1.0});
        // Drifted estimate: S_i = drift * odo * S_{i-1}.
        L.nodes.push_back({drift * odo * L.nodes.back().Scw, false});
    }
    L.edges.push_back({n - 1, 0, noisy(relative(n - 1, 0), 1e-3), 1.0});
    return L;
}

double maxCentreError(const Loop& L) {
    double e = 0;
    for (size_t i = 0; i < L.nodes.size(); ++i)
        e = std::max(e, (centreOf(L.nodes[i].Scw) - centreOf(L.truth[i])).norm());
    return e;
}

TEST(PoseGraph, LoopEdgeRemovesScaleAndYawDrift) {
    Loop L = makeLoop(70, 30);
    const double before = maxCentreError(L);
    ASSERT_GT(before, 1.0);  // the drift is large (metres on a 31 m loop)
    optimizePoseGraph(L.nodes, L.edges, 20);
    const double after = maxCentreError(L);
    EXPECT_LT(after, 0.05);
    for (size_t i = 0; i < L.nodes.size(); ++i) {
        EXPECT_NEAR(L.nodes[i].Scw.scale(), 1.0, 0.01) << "node " << i;
        EXPECT_LT(test::rotationErrorDeg(L.nodes[i].Scw.rotation().toRotationMatrix(),
                                         L.truth[i].rotation().toRotationMatrix()),
                  0.6)  // odometry noise 1 mrad per axis and step: a random walk of ~0.5 degrees
            << "node " << i;
    }
    EXPECT_EQ(L.nodes[0].Scw.translation(), L.truth[0].translation());
}

TEST(PoseGraph, WithoutLoopEdgeTheDriftStays) {
    // The odometry alone is consistent with any chained estimate only up to
    // its own measurements: the optimiser pulls the drifted chain back onto
    // the odometry, which is what the loop edge then closes. Without
    // odometry noise and drift-free measurements the chain is already
    // optimal, so the nodes are untouched up to round-off.
    Loop L = makeLoop(71, 12);
    L.edges.pop_back();
    std::vector<PoseGraphNode> chained;
    chained.push_back(L.nodes[0]);
    for (const PoseGraphEdge& e : L.edges) chained.push_back({e.Sji * chained.back().Scw, false});
    L.nodes = chained;
    optimizePoseGraph(L.nodes, L.edges, 20);
    for (size_t i = 0; i < L.nodes.size(); ++i)
        EXPECT_LT((centreOf(L.nodes[i].Scw) - centreOf(chained[i].Scw)).norm(), 1e-6);
}

TEST(PoseGraph, DeterministicAndValidated) {
    Loop a = makeLoop(72, 20), b = makeLoop(72, 20);
    optimizePoseGraph(a.nodes, a.edges, 10);
    optimizePoseGraph(b.nodes, b.edges, 10);
    for (size_t i = 0; i < a.nodes.size(); ++i) {
        EXPECT_EQ(std::memcmp(a.nodes[i].Scw.translation().data(),
                              b.nodes[i].Scw.translation().data(), 24),
                  0);
        EXPECT_EQ(a.nodes[i].Scw.scale(), b.nodes[i].Scw.scale());
    }
    std::vector<PoseGraphEdge> bad = a.edges;
    bad[2].j = 99;
    EXPECT_THROW(optimizePoseGraph(a.nodes, bad, 10), std::invalid_argument);
    bad = a.edges;
    bad[0].weight = 0;
    EXPECT_THROW(optimizePoseGraph(a.nodes, bad, 10), std::invalid_argument);
}

}  // namespace
}  // namespace slam
