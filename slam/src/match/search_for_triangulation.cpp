#include <algorithm>
#include <climits>
#include <cmath>
#include <optional>

#include <Eigen/SVD>

#include "match/matcher_checks.h"
#include "slam/match/orb_matcher.h"
#include "slam/match/rotation_histogram.h"

namespace slam {
namespace {

constexpr double kChi2OneDof = 3.84;  // 95 % for a point-to-line distance

// Epipole of view 2 (F12 e2 = 0), false when it lies at infinity (sideways
// motion), where no feature can be near it.
bool epipole(const Eigen::Matrix3d& F12, Eigen::Vector2d& e2) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F12, Eigen::ComputeFullV);
    const Eigen::Vector3d e = svd.matrixV().col(2);
    if (std::fabs(e.z()) <= 1e-12 * e.norm()) return false;
    e2 = e.head<2>() / e.z();
    return true;
}

// View-2 features indexed by the epipolar line they lie on. Every epipolar
// line of view 2 passes through the epipole e2, so a feature's line is given
// by its orientation theta around e2 (modulo pi: a line, not a ray). A
// feature at radius r from e2 lies within w of the line of orientation phi
// only if |sin(theta - phi)| < w / r. Features are kept in rings of radius
// [R, sqrt(2) R), each sorted by theta, so one line query is a window
// |theta - phi| < asin(w / R) per ring: the candidates found are a superset
// of the band's (at most sqrt(2) times its width), and the exact
// point-to-line test decides. Compared to walking grid cells along the line
// this visits about a third of the features, without allocating or sorting.
//
// A query is one window per ring for each of the thousand or so features
// of the other view, so the windows start from a table of about two
// entries per theta bucket instead of a binary search, and each entry keeps
// the feature's position and level: the exact test reads no keypoint.
class EpipolarIndex {
public:
    struct Entry {
        double theta;
        double x, y;  // the keypoint, as the exact tests compute with it
        uint32_t index;
        int octave;
        int level;  // octave clamped to the levels of the line limits
    };

    // w: the widest band that queries will use.
    // levels: how many line limits queries pass (see onLine).
    EpipolarIndex(const std::vector<cv::KeyPoint>& kps, const std::vector<char>& skip,
                  const Eigen::Vector2d& e2, double w, int levels)
        : e2_(e2), w_(w) {
        std::vector<std::pair<int, Entry>> all;
        all.reserve(kps.size());
        for (size_t i = 0; i < kps.size(); ++i) {
            if (skip[i]) continue;
            const double x = static_cast<double>(kps[i].pt.x), y = static_cast<double>(kps[i].pt.y);
            const Eigen::Vector2d d(x - e2.x(), y - e2.y());
            const double r = d.norm();
            int ring = 0;
            if (r >= kInnerRadius) ring = 1 + static_cast<int>(2.0 * std::log2(r / kInnerRadius));
            all.push_back({ring, {orientation(d.y(), d.x()), x, y, static_cast<uint32_t>(i), kps[i].octave,
                                  std::min(std::max(0, kps[i].octave), levels - 1)}});
        }
        std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) {
            return x.first != y.first ? x.first < y.first : x.second.theta < y.second.theta;
        });
        entries_.reserve(all.size());
        for (const auto& [ring, entry] : all) {
            if (rings_.empty() || rings_.back().ring != ring) {
                const double radius = innerRadius(ring);
                rings_.push_back({ring, radius, halfAngle(w_ * (1.0 + kWidthSlack), radius),
                                  entries_.size(), entries_.size(), 0, 0.0, 0});
            }
            entries_.push_back(entry);
            rings_.back().end = entries_.size();
        }
        for (Ring& ring : rings_) {
            // buckets[b]: the first entry with theta >= b * pi / n.
            const size_t n = std::max<size_t>(1, (ring.end - ring.begin) / 2);
            ring.buckets = n;
            ring.perRadian = static_cast<double>(n) / M_PI;
            ring.firstBucket = bucketStart_.size();
            size_t k = ring.begin;
            for (size_t b = 0; b < n; ++b) {
                const double edge = static_cast<double>(b) * M_PI / static_cast<double>(n);
                while (k < ring.end && entries_[k].theta < edge) ++k;
                bucketStart_.push_back(static_cast<uint32_t>(k));
            }
        }
    }

    size_t size() const { return entries_.size(); }
    const Entry& entry(uint32_t k) const { return entries_[k]; }

    // The features on the line a x + b y + c = 0, (a, b) != 0: those whose
    // (a x + b y + c)^2 is below limit[level] (a squared distance times
    // a^2 + b^2), which must not exceed the constructor's w. Writes their
    // positions in the index to `found` (size() long at least) in index
    // order and returns how many. The windows hold about three times as
    // many features as pass, so the test is branch-free.
    size_t onLine(const Eigen::Vector3d& line, const double* limit, uint32_t* found) const {
        const double norm = line.head<2>().norm();
        // The line passes through e2 up to rounding; widen by what it misses
        // (the rings' angles allow for a little of it).
        const double offset = std::fabs(line.x() * e2_.x() + line.y() * e2_.y() + line.z()) / norm;
        const bool exact = offset <= w_ * kWidthSlack;
        const double phi = orientation(-line.x(), line.y());  // direction (b, -a)
        size_t n = 0;
        auto scan = [&](size_t k, size_t end, double hi) {
            for (; k < end && entries_[k].theta <= hi; ++k) {
                const Entry& e = entries_[k];
                const double num = line.x() * e.x + line.y() * e.y + line.z();
                found[n] = static_cast<uint32_t>(k);
                n += !(num * num >= limit[e.level]);
            }
        };
        for (const Ring& ring : rings_) {
            const double alpha = exact ? ring.alpha : halfAngle(w_ + offset, ring.radius);
            if (alpha >= M_PI_2) {
                scan(ring.begin, ring.end, M_PI);
                continue;
            }
            const double lo = phi - alpha, hi = phi + alpha;
            if (lo < 0.0) {
                scan(windowStart(ring, 0.0), ring.end, hi);
                scan(windowStart(ring, lo + M_PI), ring.end, M_PI);
            } else if (hi >= M_PI) {
                scan(windowStart(ring, lo), ring.end, M_PI);
                scan(windowStart(ring, 0.0), ring.end, hi - M_PI);
            } else {
                scan(windowStart(ring, lo), ring.end, hi);
            }
        }
        return n;
    }

private:
    struct Ring {
        int ring;
        double radius;  // inner radius; 0 for the disc around the epipole
        double alpha;   // half-angle of the window for the width w (pi/2: all)
        size_t begin, end;
        size_t buckets;
        double perRadian;  // buckets per radian of theta
        size_t firstBucket;  // into bucketStart_
    };
    static constexpr double kInnerRadius = 8.0;  // pixels
    static constexpr double kAngleSlack = 1e-9;  // radians, covers atan2/asin rounding
    static constexpr double kWidthSlack = 1e-6;  // relative, for the line's miss of e2

    // Half-angle of the orientations within width of a line at radii >= radius.
    static double halfAngle(double width, double radius) {
        if (!(radius > width)) return M_PI_2;
        return std::asin(width / radius) + kAngleSlack;
    }

    static double innerRadius(int ring) {
        // Shrunk a little so that log2's rounding at a ring's edge stays covered.
        return ring == 0 ? 0.0 : kInnerRadius * std::exp2(0.5 * (ring - 1)) * (1.0 - 1e-9);
    }
    // Orientation of the direction (x, y) as a line, in [0, pi).
    static double orientation(double y, double x) {
        double t = std::atan2(y, x);
        if (t < 0.0) t += M_PI;
        if (t >= M_PI) t -= M_PI;
        return t;
    }
    // The first entry with theta >= lo: the same as a binary search,
    // started from lo's bucket (whose edge, a rounded product, may lie on
    // either side of lo, so the scan checks both ways).
    size_t windowStart(const Ring& ring, double lo) const {
        const double b = lo * ring.perRadian;
        size_t k = b >= static_cast<double>(ring.buckets)
                       ? ring.end
                       : bucketStart_[ring.firstBucket + (b > 0.0 ? static_cast<size_t>(b) : 0)];
        while (k > ring.begin && entries_[k - 1].theta >= lo) --k;
        while (k < ring.end && entries_[k].theta < lo) ++k;
        return k;
    }

    Eigen::Vector2d e2_;
    double w_;
    std::vector<Ring> rings_;
    std::vector<Entry> entries_;
    std::vector<uint32_t> bucketStart_;
};

}  // namespace

int searchForTriangulation(
    const std::vector<cv::KeyPoint>& kps1, const cv::Mat& desc1, const std::vector<char>& skip1,
    const std::vector<cv::KeyPoint>& kps2, const cv::Mat& desc2, const std::vector<char>& skip2,
    const FeatureGrid& grid2, const Eigen::Matrix3d& F12, const std::vector<float>& scaleFactors,
    const std::vector<float>& levelSigma2, std::vector<std::pair<size_t, size_t>>& pairs,
    const TriangulationSearchParams& params, const std::vector<std::vector<size_t>>* candidates) {
    constexpr const char* kWhere = "searchForTriangulation";
    pairs.clear();
    if (!detail::validFeatures(kWhere, kps1, desc1) ||
        !detail::validFeatures(kWhere, kps2, desc2) ||
        !detail::validMask(kWhere, "skip1", skip1, kps1.size()) ||
        !detail::validMask(kWhere, "skip2", skip2, kps2.size()))
        return 0;
    if (levelSigma2.empty() || scaleFactors.empty()) {
        KPN_LOG_ERROR("match") << kWhere << ": levelSigma2 and scaleFactors must not be empty";
        return 0;
    }
    if (candidates != nullptr && candidates->size() != kps1.size()) {
        KPN_LOG_ERROR("match") << kWhere << ": candidates has " << candidates->size()
                               << " lists, expected " << kps1.size();
        return 0;
    }

    Eigen::Vector2d e2 = Eigen::Vector2d::Zero();
    const bool hasEpipole = epipole(F12, e2);
    const float maxSigma2 = *std::max_element(levelSigma2.begin(), levelSigma2.end());
    const float band = std::sqrt(static_cast<float>(kChi2OneDof) * maxSigma2);
    std::vector<char> taken = skip2.empty() ? std::vector<char>(kps2.size(), 0) : skip2;
    RotationHistogram histogram;

    // Candidates (from the BoW nodes, or near the epipolar line) all pass
    // the same tests, and the best is the smallest distance with the lowest
    // index, the second the next distance: the result does not depend on
    // the order in which candidates are visited.
    const double bandD = std::sqrt(kChi2OneDof * static_cast<double>(maxSigma2)) * (1.0 + 1e-9);
    std::optional<EpipolarIndex> index;
    std::vector<uint32_t> onLine;
    if (candidates == nullptr && hasEpipole) {
        index.emplace(kps2, taken, e2, bandD, static_cast<int>(levelSigma2.size()));
        onLine.resize(index->size());
    }
    std::vector<size_t> pool;
    std::vector<double> lineLimit(levelSigma2.size());
    for (size_t i1 = 0; i1 < kps1.size(); ++i1) {
        if (!skip1.empty() && skip1[i1]) continue;
        const Eigen::Vector3d x1(static_cast<double>(kps1[i1].pt.x), static_cast<double>(kps1[i1].pt.y), 1.0);
        const Eigen::Vector3d line = F12.transpose() * x1;  // a x2 + b y2 + c = 0
        const double den = line.head<2>().squaredNorm();
        if (!(den > 0.0)) continue;
        // Squared point-to-line distance < chi2 sigma^2 of the level, times den.
        for (size_t l = 0; l < lineLimit.size(); ++l)
            lineLimit[l] = kChi2OneDof * static_cast<double>(levelSigma2[l]) * den;

        const uint8_t* d1 = desc1.ptr<uint8_t>(static_cast<int>(i1));
        int bestDist = INT_MAX, secondDist = INT_MAX, bestIdx = -1;
        // The tests are filters and the best is chosen order-independently
        // (above), so the cheapest, the distance to the line, comes first.
        auto considerOnLine = [&](size_t i2, double x, double y, int octave) {
            if (taken[i2]) return;
            const float exclusion =
                params.epipoleExclusion2 * detail::levelValue(&scaleFactors, octave);
            if (hasEpipole && (Eigen::Vector2d(x, y) - e2).squaredNorm() < static_cast<double>(exclusion))
                return;
            const int dist = descriptorDistance(d1, desc2.ptr<uint8_t>(static_cast<int>(i2)));
            if (dist > params.thLow || dist > secondDist) return;
            const int i = static_cast<int>(i2);
            if (dist < bestDist) {
                secondDist = bestDist;
                bestDist = dist;
                bestIdx = i;
            } else if (dist == bestDist) {
                secondDist = dist;
                bestIdx = std::min(bestIdx, i);
            } else {
                secondDist = dist;
            }
        };
        auto consider = [&](size_t i2, double x, double y, int octave) {
            const double num = line.x() * x + line.y() * y + line.z();
            const size_t level = std::min(static_cast<size_t>(std::max(0, octave)), lineLimit.size() - 1);
            if (num * num >= lineLimit[level]) return;
            considerOnLine(i2, x, y, octave);
        };
        auto considerFeature = [&](size_t i2) {
            if (i2 >= kps2.size()) return;
            const cv::KeyPoint& kp2 = kps2[i2];
            consider(i2, static_cast<double>(kp2.pt.x), static_cast<double>(kp2.pt.y), kp2.octave);
        };
        if (candidates != nullptr) {
            for (size_t i2 : (*candidates)[i1]) considerFeature(i2);
        } else if (index) {
            const size_t n = index->onLine(line, lineLimit.data(), onLine.data());
            for (size_t k = 0; k < n; ++k) {
                const EpipolarIndex::Entry& e = index->entry(onLine[k]);
                considerOnLine(e.index, e.x, e.y, e.octave);
            }
        } else {
            pool = grid2.featuresNearLine(line.cast<float>(), band);
            for (size_t i2 : pool) considerFeature(i2);
        }
        if (bestIdx < 0) continue;
        if (params.nnRatio < 1.0f &&
            !(static_cast<float>(bestDist) < params.nnRatio * static_cast<float>(secondDist)))
            continue;
        const size_t i2 = static_cast<size_t>(bestIdx);
        taken[i2] = 1;
        if (params.checkOrientation)
            histogram.add(kps1[i1].angle - kps2[i2].angle, static_cast<int>(pairs.size()));
        pairs.emplace_back(i1, i2);
    }

    if (params.checkOrientation) {
        std::vector<char> drop(pairs.size(), 0);
        for (int k : histogram.rejected()) drop[static_cast<size_t>(k)] = 1;
        size_t kept = 0;
        for (size_t k = 0; k < pairs.size(); ++k)
            if (!drop[k]) pairs[kept++] = pairs[k];
        pairs.resize(kept);
    }
    return static_cast<int>(pairs.size());
}

}  // namespace slam
