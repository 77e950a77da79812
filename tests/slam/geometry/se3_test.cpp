#include "slam/geometry/se3.h"

#include <gtest/gtest.h>

namespace slam {
namespace {

TEST(SE3, ExpLogRoundTrip) {
    Eigen::Matrix<double, 6, 1> xi;
    xi << 0.3, -0.2, 0.5, 1.0, -2.0, 0.5;
    SE3 T = SE3::exp(xi);
    EXPECT_LT((T.log() - xi).norm(), 1e-9);
}

TEST(SE3, InverseComposesToIdentity) {
    Eigen::Matrix<double, 6, 1> xi;
    xi << -0.1, 0.7, 0.2, 0.4, 0.1, -3.0;
    SE3 T = SE3::exp(xi);
    SE3 I = T * T.inverse();
    EXPECT_LT((I.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
    Eigen::Vector3d p(1, 2, 3);
    EXPECT_LT((T.inverse() * (T * p) - p).norm(), 1e-12);
}

TEST(SE3, CentreIsInverseTranslation) {
    SE3 Tcw(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY())), Eigen::Vector3d(1, 0, 2));
    EXPECT_LT((Tcw * Tcw.centre()).norm(), 1e-12);
}

TEST(Sim3, InverseAndScale) {
    Sim3 S(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(1, 2, 3), 2.5);
    Eigen::Vector3d p(0.5, -1, 4);
    EXPECT_LT((S.inverse() * (S * p) - p).norm(), 1e-12);
    EXPECT_NEAR((S * S.inverse()).scale(), 1.0, 1e-12);
}

}  // namespace
}  // namespace slam
