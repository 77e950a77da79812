#include "slam/solve/two_view.h"

#include <algorithm>
#include <future>
#include <random>

#include "kpn/log.h"
#include "two_view_models.h"
#include "two_view_motion.h"

namespace slam {

namespace {

using detail::MinimalSet;
using detail::MotionCheck;
using detail::MotionHypothesis;

constexpr const char* kLog = "two-view";
// RH = SH / (SH + SF) above this selects the homography (planar or
// low-parallax scenes); ORB-SLAM2's value, slightly below the paper's 0.45.
constexpr double kHomographyRatio = 0.40;

std::vector<MinimalSet> drawMinimalSets(size_t nMatches, int iterations, uint64_t seed) {
    // mt19937_64 is fully specified by the standard and the modulo draw does
    // not depend on a library's distribution implementation, so the sets are
    // identical on every platform.
    std::mt19937_64 rng(seed);
    std::vector<int> pool(nMatches);
    std::vector<MinimalSet> sets(static_cast<size_t>(std::max(iterations, 1)));
    for (MinimalSet& set : sets) {
        for (size_t i = 0; i < nMatches; ++i) pool[i] = static_cast<int>(i);
        size_t available = nMatches;
        for (int& index : set) {
            const size_t k = static_cast<size_t>(rng() % available);
            index = pool[k];
            pool[k] = pool[--available];
        }
    }
    return sets;
}

struct Selection {
    MotionHypothesis motion;
    MotionCheck check;
};

std::optional<Selection> selectFromHomography(const std::vector<MotionHypothesis>& hypotheses,
                                              const std::vector<Eigen::Vector2d>& p1,
                                              const std::vector<Eigen::Vector2d>& p2,
                                              const detail::ModelFit& fit, const Eigen::Matrix3d& K,
                                              const TwoViewParams& params) {
    const double th2 = 4.0 * params.sigma * params.sigma;
    int bestGood = 0, secondGood = 0;
    std::optional<Selection> best;
    for (const MotionHypothesis& h : hypotheses) {
        MotionCheck c = detail::checkMotion(h, p1, p2, fit.inliers, K, th2);
        if (c.nGood > bestGood) {
            secondGood = bestGood;
            bestGood = c.nGood;
            best = Selection{h, std::move(c)};
        } else if (c.nGood > secondGood) {
            secondGood = c.nGood;
        }
    }
    if (!best) return std::nullopt;
    const bool unique = secondGood < 0.75 * bestGood;
    const bool enough = bestGood > params.minTriangulated && bestGood > 0.9 * fit.nInliers;
    const bool parallax = best->check.parallaxDeg >= params.minParallaxDeg;
    KPN_LOG_DEBUG(kLog) << "H: best " << bestGood << " second " << secondGood << " of "
                        << fit.nInliers << " inliers, parallax " << best->check.parallaxDeg
                        << " deg";
    if (!unique || !enough || !parallax) return std::nullopt;
    return best;
}

std::optional<Selection> selectFromFundamental(const std::vector<MotionHypothesis>& hypotheses,
                                               const std::vector<Eigen::Vector2d>& p1,
                                               const std::vector<Eigen::Vector2d>& p2,
                                               const detail::ModelFit& fit,
                                               const Eigen::Matrix3d& K,
                                               const TwoViewParams& params) {
    const double th2 = 4.0 * params.sigma * params.sigma;
    std::vector<MotionCheck> checks;
    int maxGood = 0;
    size_t bestIndex = 0;
    for (size_t k = 0; k < hypotheses.size(); ++k) {
        checks.push_back(detail::checkMotion(hypotheses[k], p1, p2, fit.inliers, K, th2));
        if (checks[k].nGood > maxGood) {
            maxGood = checks[k].nGood;
            bestIndex = k;
        }
    }
    const int minGood = std::max(static_cast<int>(0.9 * fit.nInliers), params.minTriangulated);
    int similar = 0;
    for (const MotionCheck& c : checks) similar += c.nGood > 0.7 * maxGood ? 1 : 0;
    KPN_LOG_DEBUG(kLog) << "F: best " << maxGood << " similar " << similar << " of " << fit.nInliers
                        << " inliers, parallax " << checks[bestIndex].parallaxDeg << " deg";
    if (maxGood < minGood || similar > 1) return std::nullopt;
    if (checks[bestIndex].parallaxDeg < params.minParallaxDeg) return std::nullopt;
    return Selection{hypotheses[bestIndex], std::move(checks[bestIndex])};
}

struct ModelSearch {
    std::vector<int> index1;  // frame-1 feature of each matched pair
    std::vector<Eigen::Vector2d> p1, p2;
    detail::ModelFit fitH, fitF;
    bool useH = false;
};

std::optional<ModelSearch> searchModels(const std::vector<cv::Point2f>& undistKps1,
                                        const std::vector<cv::Point2f>& undistKps2,
                                        const std::vector<int>& matches12,
                                        const TwoViewParams& params) {
    ModelSearch ms;
    const size_t n1 = std::min(undistKps1.size(), matches12.size());
    for (size_t i = 0; i < n1; ++i) {
        const int j = matches12[i];
        if (j < 0 || static_cast<size_t>(j) >= undistKps2.size()) continue;
        ms.index1.push_back(static_cast<int>(i));
        ms.p1.emplace_back(undistKps1[i].x, undistKps1[i].y);
        ms.p2.emplace_back(undistKps2[static_cast<size_t>(j)].x,
                           undistKps2[static_cast<size_t>(j)].y);
    }
    if (ms.p1.size() < 8 || !(params.sigma > 0)) return std::nullopt;

    const std::vector<MinimalSet> sets =
        drawMinimalSets(ms.p1.size(), params.iterations, params.seed);
    // Both searches read only const data and each writes its own result, so
    // running them concurrently cannot change the outcome.
    auto futureH = std::async(std::launch::async, [&] {
        return detail::findHomography(ms.p1, ms.p2, sets, params.sigma);
    });
    ms.fitF = detail::findFundamental(ms.p1, ms.p2, sets, params.sigma);
    ms.fitH = futureH.get();

    const double total = ms.fitH.score + ms.fitF.score;
    if (!(total > 0)) return std::nullopt;
    ms.useH = ms.fitH.score / total > kHomographyRatio;
    return ms;
}

}  // namespace

std::optional<TwoViewModelChoice> selectTwoViewModel(const std::vector<cv::Point2f>& undistKps1,
                                                     const std::vector<cv::Point2f>& undistKps2,
                                                     const std::vector<int>& matches12,
                                                     const TwoViewParams& params) {
    const std::optional<ModelSearch> ms = searchModels(undistKps1, undistKps2, matches12, params);
    if (!ms) return std::nullopt;
    return TwoViewModelChoice{ms->useH, ms->fitH.score, ms->fitF.score, ms->fitH.nInliers,
                              ms->fitF.nInliers};
}

std::optional<TwoViewResult> reconstructTwoView(const std::vector<cv::Point2f>& undistKps1,
                                                const std::vector<cv::Point2f>& undistKps2,
                                                const std::vector<int>& matches12,
                                                const Eigen::Matrix3d& K,
                                                const TwoViewParams& params) {
    std::optional<ModelSearch> ms = searchModels(undistKps1, undistKps2, matches12, params);
    if (!ms) return std::nullopt;
    const auto& p1 = ms->p1;
    const auto& p2 = ms->p2;

    std::optional<Selection> sel;
    if (ms->useH) {
        sel = selectFromHomography(detail::decomposeHomography(ms->fitH.M21, K), p1, p2, ms->fitH,
                                   K, params);
    } else {
        const Eigen::Matrix3d E21 = K.transpose() * ms->fitF.M21 * K;
        sel = selectFromFundamental(detail::decomposeEssential(E21), p1, p2, ms->fitF, K, params);
    }
    if (!sel) return std::nullopt;

    TwoViewResult result;
    result.T21 = SE3(sel->motion.R21, sel->motion.t21);
    result.points.assign(undistKps1.size(), Eigen::Vector3d::Zero());
    result.triangulated.assign(undistKps1.size(), 0);
    for (size_t k = 0; k < ms->index1.size(); ++k) {
        if (!sel->check.triangulated[k]) continue;
        const auto i = static_cast<size_t>(ms->index1[k]);
        result.points[i] = sel->check.points[k];
        result.triangulated[i] = 1;
        ++result.nGood;
    }
    result.usedHomography = ms->useH;
    result.scoreH = ms->fitH.score;
    result.scoreF = ms->fitF.score;
    result.parallaxDeg = sel->check.parallaxDeg;
    return result;
}

}  // namespace slam
