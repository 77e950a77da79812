// The analytic Jacobians of the private cost functions against central
// differences: lifted ones through the manifolds' Plus, and the bundle
// adjustment's pose chart.
#include <array>

#include <gtest/gtest.h>

#include "lie_manifolds.h"
#include "reprojection_costs.h"
#include "synthetic.h"

namespace slam {
namespace {

using detail::PinholeK;

// Numerical d r(Plus(x, delta)) / d delta at 0 against J_ambient * PlusJacobian.
template <int Ambient>
void checkJacobian(const ceres::CostFunction& cost, const ceres::Manifold& manifold,
                   std::array<double, Ambient> x, std::vector<double*> others, int block,
                   double tol) {
    std::vector<double*> params = others;
    params.insert(params.begin() + block, x.data());
    const int tangent = manifold.TangentSize();
    std::vector<double> Jamb(2 * Ambient), plusJ(static_cast<size_t>(Ambient * tangent));
    std::vector<double*> jac(params.size(), nullptr);
    jac[static_cast<size_t>(block)] = Jamb.data();
    double r[2];
    ASSERT_TRUE(cost.Evaluate(params.data(), r, jac.data()));
    ASSERT_TRUE(manifold.PlusJacobian(x.data(), plusJ.data()));
    for (int k = 0; k < tangent; ++k) {
        double analytic[2] = {0, 0};
        for (int a = 0; a < Ambient; ++a) {
            for (int row = 0; row < 2; ++row)
                analytic[row] += Jamb[static_cast<size_t>(row * Ambient + a)] *
                                 plusJ[static_cast<size_t>(a * tangent + k)];
        }
        const double h = 1e-6;
        std::vector<double> delta(static_cast<size_t>(tangent), 0.0);
        std::array<double, Ambient> xp{}, xm{};
        delta[static_cast<size_t>(k)] = h;
        manifold.Plus(x.data(), delta.data(), xp.data());
        delta[static_cast<size_t>(k)] = -h;
        manifold.Plus(x.data(), delta.data(), xm.data());
        double rp[2], rm[2];
        params[static_cast<size_t>(block)] = xp.data();
        cost.Evaluate(params.data(), rp, nullptr);
        params[static_cast<size_t>(block)] = xm.data();
        cost.Evaluate(params.data(), rm, nullptr);
        params[static_cast<size_t>(block)] = x.data();
        for (int row = 0; row < 2; ++row)
            EXPECT_NEAR(analytic[row], (rp[row] - rm[row]) / (2 * h), tol)
                << "tangent " << k << " row " << row;
    }
}

TEST(LieManifolds, SE3PlusMinusRoundTrip) {
    detail::SE3Manifold m;
    std::array<double, 7> x{}, y{}, back{};
    detail::toParams(test::pose(0.3, -0.2, 0.1, Eigen::Vector3d(1, 2, 3)), x.data());
    const double delta[6] = {0.05, -0.02, 0.03, 0.1, -0.2, 0.05};
    m.Plus(x.data(), delta, y.data());
    double d[6];
    m.Minus(y.data(), x.data(), d);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(d[i], delta[i], 1e-12);
    m.Plus(x.data(), d, back.data());
    for (int i = 0; i < 7; ++i)
        EXPECT_NEAR(back[static_cast<size_t>(i)], y[static_cast<size_t>(i)], 1e-12);
}

TEST(LieManifolds, Sim3PlusMinusRoundTripAndFixedScale) {
    std::array<double, 8> x{}, y{};
    detail::toParams(Sim3(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())),
                          Eigen::Vector3d(1, -1, 0.5), 1.7),
                     x.data());
    detail::Sim3Manifold m(false);
    const double delta[7] = {0.05, -0.02, 0.03, 0.1, -0.2, 0.05, 0.1};
    m.Plus(x.data(), delta, y.data());
    double d[7];
    m.Minus(y.data(), x.data(), d);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(d[i], delta[i], 1e-12);
    detail::Sim3Manifold fixed(true);
    EXPECT_EQ(fixed.TangentSize(), 6);
    fixed.Plus(x.data(), delta, y.data());
    EXPECT_EQ(y[7], x[7]);
}

TEST(LieManifolds, ReprojectionJacobiansMatchNumerical) {
    const Eigen::Matrix3d K = test::intrinsics();
    const PinholeK k(K);
    const SE3 Tcw = test::pose(0.1, -0.3, 0.05, Eigen::Vector3d(0.2, -0.1, 0.4));
    const Eigen::Vector3d Xw = Tcw.inverse() * Eigen::Vector3d(0.7, -0.4, 3.0);
    const char active = 1;
    std::array<double, 7> pose{};
    detail::toParams(Tcw, pose.data());
    detail::SE3Manifold se3;
    const Eigen::Vector2d uv(300, 200);

    detail::PoseReprojectionCost poseCost(Xw, uv, 0.7, k, &active);
    checkJacobian<7>(poseCost, se3, pose, {}, 0, 1e-5);

    std::array<double, 8> sim{};
    detail::toParams(Sim3(Tcw.rotation(), Tcw.translation(), 1.3), sim.data());
    const Eigen::Vector3d X2(0.3, 0.2, 2.5), X1(-0.4, 0.1, 3.5);
    detail::Sim3ForwardCost fwd(X2, uv, 0.5, k, &active);
    detail::Sim3InverseCost inv(X1, uv, 0.5, k, &active);
    for (bool fixScale : {false, true}) {
        detail::Sim3Manifold m(fixScale);
        checkJacobian<8>(fwd, m, sim, {}, 0, 1e-5);
        checkJacobian<8>(inv, m, sim, {}, 0, 1e-5);
    }
}

// Bundle adjustment's pose chart: T(d) = (Exp(omega), tau) T0. The cost's
// Jacobians against central differences of its residual, at a point away
// from T0 (where the left Jacobian of SO(3) is not the identity); the
// residual against projecting with the chart's pose.
TEST(PoseChart, ChartedCostJacobiansMatchNumerical) {
    const PinholeK k(test::intrinsics());
    const SE3 T0 = test::pose(0.1, -0.3, 0.05, Eigen::Vector3d(0.2, -0.1, 0.4));
    std::array<double, 3> X{};
    Eigen::Map<Eigen::Vector3d>(X.data()) = T0.inverse() * Eigen::Vector3d(0.7, -0.4, 3.0);
    const char active = 1;
    const Eigen::Vector2d uv(300, 200);
    detail::PoseCharts charts({T0});
    double* d = charts.params(0);
    for (int c = 0; c < 6; ++c) EXPECT_EQ(d[c], 0.0);
    EXPECT_LT((charts.pose(0).centre() - T0.centre()).norm(), 1e-15);
    const double start[6] = {0.2, -0.15, 0.1, 0.1, -0.05, 0.2};
    std::copy(start, start + 6, d);
    charts.PrepareForEvaluation(true, true);
    detail::ChartedPosePointCost cost(uv, 0.7, k, &active, &charts.charted(0));

    double r[2], Jpose[12], Jpoint[6];
    double* params[2] = {d, X.data()};
    double* jac[2] = {Jpose, Jpoint};
    ASSERT_TRUE(cost.Evaluate(params, r, jac));
    const Eigen::Vector3d Pc = charts.pose(0) * Eigen::Map<const Eigen::Vector3d>(X.data());
    double expected[2];
    ASSERT_TRUE(detail::projectWhitened(k, Pc, uv, std::sqrt(0.7), expected, nullptr));
    EXPECT_NEAR(r[0], expected[0], 1e-9);
    EXPECT_NEAR(r[1], expected[1], 1e-9);

    const double h = 1e-6;
    auto residualAt = [&](double* block, int c, double step, double* out) {
        const double keep = block[c];
        block[c] = keep + step;
        charts.PrepareForEvaluation(false, true);
        ASSERT_TRUE(cost.Evaluate(params, out, nullptr));
        block[c] = keep;
        charts.PrepareForEvaluation(false, true);
    };
    for (int c = 0; c < 6; ++c) {
        double rp[2], rm[2];
        residualAt(d, c, h, rp);
        residualAt(d, c, -h, rm);
        for (int row = 0; row < 2; ++row)
            EXPECT_NEAR(Jpose[row * 6 + c], (rp[row] - rm[row]) / (2 * h), 1e-5)
                << "pose parameter " << c << " row " << row;
    }
    for (int c = 0; c < 3; ++c) {
        double rp[2], rm[2];
        residualAt(X.data(), c, h, rp);
        residualAt(X.data(), c, -h, rm);
        for (int row = 0; row < 2; ++row)
            EXPECT_NEAR(Jpoint[row * 3 + c], (rp[row] - rm[row]) / (2 * h), 1e-5)
                << "point coordinate " << c << " row " << row;
    }
}

TEST(LieManifolds, InactiveCostIsZero) {
    const char inactive = 0;
    const PinholeK k(test::intrinsics());
    detail::PoseReprojectionCost cost(Eigen::Vector3d(0, 0, 3), Eigen::Vector2d(10, 10), 1.0, k,
                                      &inactive);
    std::array<double, 7> pose{0, 0, 0, 1, 0, 0, 0};
    double r[2] = {1, 1}, J[14];
    std::fill(J, J + 14, 1.0);
    double* params[1] = {pose.data()};
    double* jac[1] = {J};
    ASSERT_TRUE(cost.Evaluate(params, r, jac));
    EXPECT_EQ(r[0], 0.0);
    EXPECT_EQ(r[1], 0.0);
    for (double v : J) EXPECT_EQ(v, 0.0);
}

}  // namespace
}  // namespace slam
