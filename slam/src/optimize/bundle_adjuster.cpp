#include "slam/optimize/bundle_adjuster.h"

#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/iteration_callback.h>
#include <ceres/loss_function.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include "kpn/log.h"
#include "pose_chart.h"
#include "reprojection_costs.h"

namespace slam {

namespace {

std::atomic<uint64_t> iterationsDone{0};

// Counts every iteration; reads nothing of the solve, so the result is the
// same with it.
class ProgressCallback final : public ceres::IterationCallback {
public:
    ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
        iterationsDone.fetch_add(1, std::memory_order_relaxed);
        return ceres::SOLVER_CONTINUE;
    }
};

class CancelCallback final : public ceres::IterationCallback {
public:
    explicit CancelCallback(const std::atomic<bool>* flag) : flag_(flag) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
        if (flag_->load(std::memory_order_relaxed)) {
            cancelled_ = true;
            // Keep the parameters of the last accepted step.
            return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
        }
        return ceres::SOLVER_CONTINUE;
    }
    bool cancelled() const { return cancelled_; }

private:
    const std::atomic<bool>* flag_;
    bool cancelled_ = false;
};

void validate(const std::vector<BAPose>& poses, const std::vector<BAPoint>& points,
              const std::vector<BAObservation>& obs) {
    for (size_t i = 0; i < obs.size(); ++i) {
        const BAObservation& o = obs[i];
        if (o.pose < 0 || static_cast<size_t>(o.pose) >= poses.size() || o.point < 0 ||
            static_cast<size_t>(o.point) >= points.size()) {
            throw std::invalid_argument(
                "bundleAdjust: observation " + std::to_string(i) + " refers to pose " +
                std::to_string(o.pose) + " of " + std::to_string(poses.size()) + " and point " +
                std::to_string(o.point) + " of " + std::to_string(points.size()));
        }
    }
}

double meanSquaredCentreDistance(const std::vector<SE3>& current, const std::vector<BAPose>& poses,
                                 const std::vector<char>& poseUsed, const Eigen::Vector3d& origin) {
    double sum = 0.0;
    int n = 0;
    for (size_t i = 0; i < poses.size(); ++i) {
        if (!poseUsed[i] || poses[i].fixed) continue;
        sum += (current[i].centre() - origin).squaredNorm();
        ++n;
    }
    return n > 0 ? sum / n : 0.0;
}

}  // namespace

uint64_t bundleAdjustIterations() { return iterationsDone.load(std::memory_order_relaxed); }

BAResult bundleAdjust(std::vector<BAPose>& poses, std::vector<BAPoint>& points,
                      const std::vector<BAObservation>& obs, const Eigen::Matrix3d& K,
                      const BAOptions& options) {
    validate(poses, points, obs);
    BAResult result;
    result.outlierObservation.assign(obs.size(), 0);
    if (obs.empty()) return result;
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
        result.aborted = true;
        return result;
    }

    // Poses are charted about where they start (pose_chart.h); `current`
    // holds them as SE3 after each solve, for the outlier test and the gauge.
    std::vector<SE3> current(poses.size());
    for (size_t i = 0; i < poses.size(); ++i) current[i] = poses[i].Tcw;
    detail::PoseCharts charts(current);
    std::vector<std::array<double, 3>> pointParams(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
        Eigen::Map<Eigen::Vector3d>(pointParams[i].data()) = points[i].Xw;
    }
    std::vector<char> active(obs.size(), 1);
    std::vector<char> poseUsed(poses.size(), 0), pointUsed(points.size(), 0);

    ceres::LossFunctionWrapper loss(
        options.robust ? new ceres::HuberLoss(std::sqrt(options.huberChi2)) : nullptr,
        ceres::TAKE_OWNERSHIP);
    // The costs in one array, in the order Ceres evaluates them (by point,
    // the elimination order): evaluation reads each cost once per pass, and
    // costs allocated one by one, among Ceres's own blocks, missed the cache.
    std::vector<std::optional<detail::ChartedPosePointCost>> costs(obs.size());
    ceres::Problem::Options problemOptions;
    problemOptions.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problemOptions.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problemOptions.evaluation_callback = &charts;
    // Indices were validated above and every block is added once per
    // observation by this function: Ceres's per-call checks only cost time.
    problemOptions.disable_all_safety_checks = true;
    ceres::Problem problem(problemOptions);
    const detail::PinholeK k(K);
    for (size_t i = 0; i < obs.size(); ++i) {
        const auto pi = static_cast<size_t>(obs[i].pose);
        const auto xi = static_cast<size_t>(obs[i].point);
        problem.AddResidualBlock(
            &costs[i].emplace(obs[i].uv, obs[i].invSigma2, k, &active[i], &charts.charted(pi)), &loss,
            charts.params(pi), pointParams[xi].data());
        poseUsed[pi] = pointUsed[xi] = 1;
    }

    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    int freePoses = 0, freePoints = 0, fixedPoses = 0, fixedPoints = 0, lastFixedPose = -1;
    for (size_t i = 0; i < poses.size(); ++i) {
        if (!poseUsed[i]) continue;
        if (poses[i].fixed) {
            problem.SetParameterBlockConstant(charts.params(i));
            ++fixedPoses;
            lastFixedPose = static_cast<int>(i);
        } else {
            ++freePoses;
        }
        ordering->AddElementToGroup(charts.params(i), 1);
    }
    for (size_t i = 0; i < points.size(); ++i) {
        if (!pointUsed[i]) continue;
        if (points[i].fixed) {
            problem.SetParameterBlockConstant(pointParams[i].data());
            ++fixedPoints;
        } else {
            ++freePoints;
        }
        ordering->AddElementToGroup(pointParams[i].data(), 0);  // eliminated first
    }

    // The scale is a gauge freedom when exactly one used pose and no used
    // point is fixed (BAOptions::holdGaugeScale).
    const int gaugePose =
        options.holdGaugeScale && fixedPoses == 1 && fixedPoints == 0 && freePoses > 0
            ? lastFixedPose
            : -1;
    const Eigen::Vector3d gaugeOrigin = gaugePose >= 0
                                            ? poses[static_cast<size_t>(gaugePose)].Tcw.centre()
                                            : Eigen::Vector3d::Zero();
    const double gaugeBefore =
        gaugePose >= 0 ? meanSquaredCentreDistance(current, poses, poseUsed, gaugeOrigin) : 0.0;

    ceres::Solver::Options solverOptions;
    solverOptions.num_threads = 1;
    // Levenberg-Marquardt damps by the diagonal of J'J either way; scaling
    // the columns first only conditions the dense Schur solve, which does
    // not need it here: the same adjustments (the ATEs of KITTI-200 and the
    // MH05 segment, seeds 0-3, to four digits) for 4 % fewer instructions.
    solverOptions.jacobi_scaling = false;
    solverOptions.logging_type = ceres::SILENT;
    solverOptions.minimizer_progress_to_stdout = false;
    if (freePoses > 0 && freePoints > 0) {
        const bool dense = options.linearSolver == BALinearSolver::DenseSchur ||
                           (options.linearSolver == BALinearSolver::Auto &&
                            freePoses <= kBADenseSchurMaxPoses);
        solverOptions.linear_solver_type = dense ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
        solverOptions.linear_solver_ordering = ordering;
    } else {
        // Only one kind of block moves: no Schur structure to exploit.
        solverOptions.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    }
    solverOptions.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    ProgressCallback progress;
    solverOptions.callbacks.push_back(&progress);
    std::unique_ptr<CancelCallback> callback;
    if (options.cancel) {
        callback = std::make_unique<CancelCallback>(options.cancel);
        solverOptions.callbacks.push_back(callback.get());
    }

    auto classify = [&] {
        int nBad = 0;
        for (size_t i = 0; i < obs.size(); ++i) {
            if (!active[i]) continue;
            const SE3& T = current[static_cast<size_t>(obs[i].pose)];
            const Eigen::Vector3d Pc =
                T * Eigen::Map<const Eigen::Vector3d>(
                        pointParams[static_cast<size_t>(obs[i].point)].data());
            bool bad = !(Pc.z() > 0);
            if (!bad) {
                const Eigen::Vector2d uv(K(0, 0) * Pc.x() / Pc.z() + K(0, 2),
                                         K(1, 1) * Pc.y() / Pc.z() + K(1, 2));
                bad = !((uv - obs[i].uv).squaredNorm() * obs[i].invSigma2 <= options.huberChi2);
            }
            if (bad) {
                result.outlierObservation[i] = 1;
                active[i] = 0;
                ++nBad;
            }
        }
        return nBad;
    };

    ceres::Solver::Summary summary;
    solverOptions.max_num_iterations = options.iterations;
    auto readPoses = [&] {
        for (size_t i = 0; i < poses.size(); ++i)
            if (poseUsed[i] && !poses[i].fixed) current[i] = charts.pose(i);
    };
    ceres::Solve(solverOptions, &problem, &summary);
    readPoses();
    result.initialCost = summary.initial_cost;
    result.finalCost = summary.final_cost;
    result.iterations = static_cast<int>(summary.iterations.size());
    result.aborted = callback && callback->cancelled();

    if (!result.aborted && options.removeOutliers) {
        classify();
        loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
        solverOptions.max_num_iterations = options.refineIterations;
        ceres::Solve(solverOptions, &problem, &summary);
        readPoses();
        result.finalCost = summary.final_cost;
        result.iterations += static_cast<int>(summary.iterations.size());
        result.aborted = callback && callback->cancelled();
        // Observations still inconsistent after the refinement are reported
        // too, so that the caller can erase them from the map.
        classify();
    } else if (!result.aborted) {
        classify();
    }
    KPN_LOG_DEBUG("bundle-adjust")
        << obs.size() << " observations, " << freePoses << " free poses, " << freePoints
        << " free points: " << result.iterations << " iterations, cost " << result.initialCost
        << " -> " << result.finalCost << ", last pass "
        << summary.preprocessor_time_in_seconds * 1e3 << " ms preprocess, "
        << summary.minimizer_time_in_seconds * 1e3 << " ms minimiser ("
        << summary.linear_solver_time_in_seconds * 1e3 << " ms linear solver, "
        << (summary.residual_evaluation_time_in_seconds +
            summary.jacobian_evaluation_time_in_seconds) *
               1e3
        << " ms evaluation), last pass " << summary.num_successful_steps << " successful / "
        << summary.num_unsuccessful_steps << " unsuccessful steps";

    // Scaling about the fixed centre changes no residual (and no outlier
    // decision, which compares residuals), so doing it once at the end is
    // the same as holding the gauge at every step.
    double gauge = 1.0;
    if (gaugePose >= 0) {
        const double after = meanSquaredCentreDistance(current, poses, poseUsed, gaugeOrigin);
        if (gaugeBefore > 0.0 && after > 0.0) gauge = std::sqrt(gaugeBefore / after);
        if (!std::isfinite(gauge)) gauge = 1.0;
    }
    result.gaugeScale = gauge;
    if (gaugePose >= 0)
        KPN_LOG_DEBUG("bundle-adjust")
            << "scale gauge held about pose " << gaugePose << ": x" << gauge;
    for (size_t i = 0; i < poses.size(); ++i) {
        if (!poseUsed[i] || poses[i].fixed) continue;
        SE3 T = current[i];
        if (gauge != 1.0) {
            const Eigen::Vector3d C = gaugeOrigin + gauge * (T.centre() - gaugeOrigin);
            T.translation() = -(T.rotation() * C);
        }
        poses[i].Tcw = T;
    }
    for (size_t i = 0; i < points.size(); ++i) {
        if (!pointUsed[i] || points[i].fixed) continue;
        const Eigen::Vector3d X = Eigen::Map<const Eigen::Vector3d>(pointParams[i].data());
        points[i].Xw = gauge != 1.0 ? Eigen::Vector3d(gaugeOrigin + gauge * (X - gaugeOrigin)) : X;
    }
    return result;
}

}  // namespace slam
