#include "slam/io/ate.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace slam {

namespace {

// ate.py's association: the nearest ground-truth sample if within the exact
// tolerance, else linear interpolation between the bracketing samples if they
// are at most maxDt apart. Rotation for the sensor offset: the nearer sample.
std::optional<Eigen::Vector3d> referenceAt(const Trajectory& gt, const std::vector<double>& stamps,
                                           double t, const AteOptions& o) {
    const size_t n = gt.size();
    const size_t j =
        static_cast<size_t>(std::lower_bound(stamps.begin(), stamps.end(), t) - stamps.begin());
    size_t nearest = j;
    if (j == n || (j > 0 && std::abs(stamps[j - 1] - t) <= std::abs(stamps[j] - t)))
        nearest = j - 1;
    const StampedPose* g0 = nullptr;
    const StampedPose* g1 = nullptr;
    double a = 0.0;
    if (std::abs(stamps[nearest] - t) <= o.exactTolerance) {
        g0 = g1 = &gt[nearest];
    } else if (j == 0 || j >= n) {
        return std::nullopt;
    } else {
        g0 = &gt[j - 1];
        g1 = &gt[j];
        if (g1->timestamp - g0->timestamp > o.maxDt) return std::nullopt;
        a = g1->timestamp > g0->timestamp ? (t - g0->timestamp) / (g1->timestamp - g0->timestamp)
                                          : 0.0;
    }
    Eigen::Vector3d p = g0->Twc.translation() * (1 - a) + g1->Twc.translation() * a;
    if (o.sensorOffset) p += (a < 0.5 ? g0 : g1)->Twc.rotationMatrix() * *o.sensorOffset;
    return p;
}

}  // namespace

kpn::Result<Sim3> alignUmeyama(const std::vector<Eigen::Vector3d>& from,
                               const std::vector<Eigen::Vector3d>& to, bool withScale) {
    if (from.size() != to.size()) return kpn::Error("alignment: point lists differ in length");
    const size_t n = from.size();
    if (n < 3)
        return kpn::Error("alignment: needs at least 3 point pairs, got " + std::to_string(n));
    Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i) {
        mx += from[i];
        my += to[i];
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    double varX = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d xc = from[i] - mx;
        cov += (to[i] - my) * xc.transpose();
        varX += xc.squaredNorm();
    }
    if (varX <= 0.0) return kpn::Error("alignment: all estimated points coincide");
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d sv = svd.singularValues();
    if (sv(1) <= 1e-12 * sv(0)) return kpn::Error("alignment: points are collinear");
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1;
    const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
    const double s = withScale ? (sv.asDiagonal() * S).trace() / varX : 1.0;
    const Eigen::Vector3d t = my - s * R * mx;
    return Sim3(Eigen::Quaterniond(R), t, s);
}

kpn::Result<AteResult> computeAte(const Trajectory& estimate, const Trajectory& groundTruth,
                                  const AteOptions& options,
                                  const std::vector<double>& frameTimes) {
    if (groundTruth.empty()) return kpn::Error("ATE: ground truth is empty");
    Trajectory gt = groundTruth;
    std::stable_sort(gt.begin(), gt.end(), [](const StampedPose& a, const StampedPose& b) {
        return a.timestamp < b.timestamp;
    });
    std::vector<double> stamps;
    for (const StampedPose& p : gt) stamps.push_back(p.timestamp);

    AteResult r;
    r.estimated = estimate.size();
    std::vector<Eigen::Vector3d> est;
    for (const StampedPose& e : estimate) {
        auto ref = referenceAt(gt, stamps, e.timestamp, options);
        if (!ref) continue;
        r.times.push_back(e.timestamp);
        est.push_back(e.Twc.translation());
        r.reference.push_back(*ref);
    }
    r.matched = est.size();
    if (r.matched < 3)
        return kpn::Error("ATE: too few matched poses: " + std::to_string(r.matched) + " of " +
                          std::to_string(r.estimated));
    auto S = alignUmeyama(est, r.reference, options.withScale);
    if (!S) return S.error();
    r.alignment = *S;

    double sum = 0.0, sumSq = 0.0;
    for (size_t i = 0; i < r.matched; ++i) {
        r.aligned.push_back(r.alignment * est[i]);
        const double e = (r.aligned.back() - r.reference[i]).norm();
        r.errors.push_back(e);
        sum += e;
        sumSq += e * e;
        if (i > 0) r.pathLength += (r.reference[i] - r.reference[i - 1]).norm();
    }
    const double n = static_cast<double>(r.matched);
    r.rmse = std::sqrt(sumSq / n);
    r.mean = sum / n;
    std::vector<double> sorted = r.errors;
    std::sort(sorted.begin(), sorted.end());
    r.median = sorted[r.matched / 2];  // ate.py's choice: the upper middle
    r.max = sorted.back();
    r.span = r.times.back() - r.times.front();

    std::vector<double> matchedTimes = r.times;
    std::sort(matchedTimes.begin(), matchedTimes.end());
    for (double t : frameTimes.empty() ? stamps : frameTimes) {
        if (!frameTimes.empty() && !referenceAt(gt, stamps, t, options)) continue;
        ++r.referenceFrames;
        auto it =
            std::lower_bound(matchedTimes.begin(), matchedTimes.end(), t - options.exactTolerance);
        if (it != matchedTimes.end() && *it <= t + options.exactTolerance) ++r.coveredFrames;
    }
    r.coverage = r.referenceFrames
                     ? static_cast<double>(r.coveredFrames) / static_cast<double>(r.referenceFrames)
                     : 0.0;
    return r;
}

}  // namespace slam
