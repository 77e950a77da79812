#include "slam/solve/triangulation.h"

#include <cmath>
#include <limits>

#include <Eigen/SVD>

namespace slam {

ProjectionMatrix projectionMatrix(const Eigen::Matrix3d& K, const SE3& Tcw) {
    ProjectionMatrix Rt;
    Rt.leftCols<3>() = Tcw.rotationMatrix();
    Rt.col(3) = Tcw.translation();
    return K * Rt;
}

std::optional<Eigen::Vector3d> triangulateLinear(const ProjectionMatrix& P1,
                                                 const ProjectionMatrix& P2,
                                                 const Eigen::Vector2d& x1,
                                                 const Eigen::Vector2d& x2) {
    Eigen::Matrix4d A;
    A.row(0) = x1.x() * P1.row(2) - P1.row(0);
    A.row(1) = x1.y() * P1.row(2) - P1.row(1);
    A.row(2) = x2.x() * P2.row(2) - P2.row(0);
    A.row(3) = x2.y() * P2.row(2) - P2.row(1);
    // Row scaling does not change the null vector but keeps the SVD well
    // conditioned when pixel and normalised magnitudes are mixed.
    for (int r = 0; r < 4; ++r) {
        const double n = A.row(r).norm();
        if (n > 0) A.row(r) /= n;
    }
    Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
    const Eigen::Vector4d X = svd.matrixV().col(3);
    if (!X.allFinite() || std::abs(X(3)) < 1e-12 * X.head<3>().norm() || X(3) == 0.0)
        return std::nullopt;
    Eigen::Vector3d p = X.head<3>() / X(3);
    if (!p.allFinite()) return std::nullopt;
    return p;
}

double parallaxCosine(const Eigen::Vector3d& X, const Eigen::Vector3d& c1,
                      const Eigen::Vector3d& c2) {
    const Eigen::Vector3d r1 = X - c1;
    const Eigen::Vector3d r2 = X - c2;
    const double n = r1.norm() * r2.norm();
    if (n <= 0) return 1.0;
    return r1.dot(r2) / n;
}

double reprojectionError2(const Eigen::Vector3d& Xc, const Eigen::Vector2d& uv,
                          const Eigen::Matrix3d& K) {
    if (!(Xc.z() > 0)) return std::numeric_limits<double>::infinity();
    const double invz = 1.0 / Xc.z();
    const double u = K(0, 0) * Xc.x() * invz + K(0, 1) * Xc.y() * invz + K(0, 2);
    const double v = K(1, 1) * Xc.y() * invz + K(1, 2);
    const double du = u - uv.x();
    const double dv = v - uv.y();
    return du * du + dv * dv;
}

bool reprojectionConsistent(const Eigen::Vector3d& Xc, const Eigen::Vector2d& uv,
                            const Eigen::Matrix3d& K, double sigma2, double chi2) {
    return reprojectionError2(Xc, uv, K) < chi2 * sigma2;
}

}  // namespace slam
