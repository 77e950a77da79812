#include "slam/io/synthetic_scene.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "procedural_texture.h"
#include "split_mix.h"

namespace slam {

namespace {

// Texture coordinates of a point on the face normal to `axis`: the two other
// coordinates, measured from the face's corner.
inline void faceUv(int axis, const Eigen::Vector3d& p, const Eigen::Vector3d& lo, float& u,
                   float& v) {
    const int a = axis == 0 ? 1 : 0;
    const int b = axis == 2 ? 1 : 2;
    u = static_cast<float>(p[a] - lo[a]);
    v = static_cast<float>(p[b] - lo[b]);
}

inline Eigen::Vector2d faceSize(int axis, const Eigen::Vector3d& size) {
    const int a = axis == 0 ? 1 : 0;
    const int b = axis == 2 ? 1 : 2;
    return {size[a], size[b]};
}

}  // namespace

SyntheticScene::SyntheticScene(const Eigen::Vector3d& roomSize, std::vector<SceneBox> boxes,
                               uint64_t seed, double texel)
    : room_(roomSize), boxes_(std::move(boxes)) {
    assert(boxes_.size() <= 64 && "box masks are 64 bits");
    uint64_t surface = 0;
    auto add = [&](const Eigen::Vector2d& size) {
        textures_.push_back(
            std::make_unique<detail::ProceduralTexture>(detail::ProceduralTexture::paint(
                size.x(), size.y(), texel, detail::mixSeed(seed, surface++))));
    };
    // Room faces 2k (at 0) and 2k+1 (at roomSize[k]) for axis k.
    for (int axis = 0; axis < 3; ++axis) {
        add(faceSize(axis, room_));
        add(faceSize(axis, room_));
    }
    // Box faces: -x, +x, -y, +y, +z (the bottom rests on the floor).
    for (const SceneBox& b : boxes_) {
        cache_.push_back({std::cos(b.yaw), std::sin(b.yaw), b.halfSize.squaredNorm() * (1 + 1e-9)});
        const Eigen::Vector3d size = 2.0 * b.halfSize;
        for (int f = 0; f < 5; ++f) add(faceSize(f / 2, size));
    }
}

SyntheticScene::SyntheticScene(SyntheticScene&&) noexcept = default;
SyntheticScene& SyntheticScene::operator=(SyntheticScene&&) noexcept = default;
SyntheticScene::~SyntheticScene() = default;

SyntheticScene SyntheticScene::room(uint64_t seed) {
    detail::SplitMix rng(detail::mixSeed(seed, 0x726f6f6dull));
    auto j = [&](double a) { return rng.uniform(-a, a); };
    std::vector<SceneBox> boxes;
    auto box = [&](double x, double y, double hx, double hy, double h, double yaw) {
        boxes.push_back({Eigen::Vector3d(x, y, h / 2), Eigen::Vector3d(hx, hy, h / 2), yaw});
    };
    // Corner boxes, 1 m from both walls at most 0.71 m (turned) in radius.
    box(1.0 + j(0.1), 1.0 + j(0.1), 0.45, 0.4, rng.uniform(0.8, 2.2), j(0.5));
    box(9.0 + j(0.1), 1.0 + j(0.1), 0.4, 0.45, rng.uniform(0.8, 2.2), j(0.5));
    box(9.0 + j(0.1), 7.0 + j(0.1), 0.45, 0.45, rng.uniform(0.8, 2.2), j(0.5));
    box(1.0 + j(0.1), 7.0 + j(0.1), 0.4, 0.4, rng.uniform(0.8, 2.2), j(0.5));
    // Along the long walls, and a pillar up to the ceiling in the middle.
    box(3.5 + j(0.5), 0.35, 0.6, 0.3, rng.uniform(0.5, 1.3), 0.0);
    box(6.5 + j(0.5), 7.65, 0.6, 0.3, rng.uniform(0.5, 1.3), 0.0);
    box(5.0, 4.0, 0.3, 0.3, 3.5, j(0.3));
    return SyntheticScene(Eigen::Vector3d(10.0, 8.0, 3.5), std::move(boxes), seed);
}

std::optional<SyntheticScene::Hit> SyntheticScene::castRay(const Eigen::Vector3d& o,
                                                           const Eigen::Vector3d& d,
                                                           uint64_t boxMask) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Hit best;
    best.distance = inf;
    int bestAxis = 0;
    // Leaving the room: the nearest wall plane ahead.
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) continue;
        const double s = ((d[k] > 0 ? room_[k] : 0.0) - o[k]) / d[k];
        if (s > 0 && s < best.distance) {
            best.distance = s;
            best.surface = 2 * k + (d[k] > 0 ? 1 : 0);
            bestAxis = k;
        }
    }
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
    for (size_t bi = 0; bi < boxes_.size(); ++bi) {
        if (!(boxMask >> bi & 1u)) continue;
        const SceneBox& b = boxes_[bi];
        const Eigen::Vector3d r = o - b.centre;
        // Bounding sphere: skip when the ray's line passes outside it.
        const double dd = d.squaredNorm();
        if (r.cross(d).squaredNorm() > cache_[bi].radius2 * dd) continue;
        const double c = cache_[bi].c, s = cache_[bi].s;
        const Eigen::Vector3d ol(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z());
        const Eigen::Vector3d dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
        double tNear = -inf, tFar = inf;
        int nearAxis = -1;
        for (int k = 0; k < 3; ++k) {
            if (dl[k] == 0.0) {
                if (std::abs(ol[k]) > b.halfSize[k]) tNear = inf;
                continue;
            }
            double t0 = (-b.halfSize[k] - ol[k]) / dl[k];
            double t1 = (b.halfSize[k] - ol[k]) / dl[k];
            if (t0 > t1) std::swap(t0, t1);
            if (t0 > tNear) {
                tNear = t0;
                nearAxis = k;
            }
            tFar = std::min(tFar, t1);
        }
        if (nearAxis < 0 || tNear > tFar || tNear <= 0 || tNear >= best.distance) continue;
        const int face = 2 * nearAxis + (dl[nearAxis] < 0 ? 1 : 0);
        if (face == 4) continue;  // the bottom face rests on the floor
        best.distance = tNear;
        best.surface = static_cast<int>(6 + 5 * bi) + (face == 5 ? 4 : face);
        bestAxis = nearAxis;
        local = ol + tNear * dl + b.halfSize;  // from the box's lower corner
    }
    if (best.surface < 0) return std::nullopt;
    const double dn = best.surface < 6 ? d[bestAxis] : 0.0;
    if (best.surface < 6) {
        faceUv(bestAxis, o + best.distance * d, Eigen::Vector3d::Zero(), best.u, best.v);
        best.cosine = static_cast<float>(std::abs(dn) / d.norm());
    } else {
        const BoxCache& bc = cache_[static_cast<size_t>(best.surface - 6) / 5];
        faceUv(bestAxis, local, Eigen::Vector3d::Zero(), best.u, best.v);
        const double c = bc.c, s = bc.s;
        const Eigen::Vector3d dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
        best.cosine = static_cast<float>(std::abs(dl[bestAxis]) / d.norm());
    }
    return best;
}

float SyntheticScene::shade(const Hit& hit, float footprint) const {
    return textures_[static_cast<size_t>(hit.surface)]->sample(hit.u, hit.v, footprint);
}

uint64_t SyntheticScene::visibleBoxes(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                                      double halfAngle) const {
    uint64_t mask = 0;
    for (size_t i = 0; i < boxes_.size(); ++i) {
        const Eigen::Vector3d r = boxes_[i].centre - origin;
        const double dist = r.norm(), radius = std::sqrt(cache_[i].radius2);
        if (dist <= radius) {
            mask |= 1ull << i;
            continue;
        }
        const double angle = std::acos(std::clamp(r.dot(axis) / dist, -1.0, 1.0));
        if (angle <= halfAngle + std::asin(radius / dist)) mask |= 1ull << i;
    }
    return mask;
}

bool SyntheticScene::isFree(const Eigen::Vector3d& p, double margin) const {
    for (int k = 0; k < 3; ++k)
        if (p[k] < margin || p[k] > room_[k] - margin) return false;
    for (size_t i = 0; i < boxes_.size(); ++i) {
        const SceneBox& b = boxes_[i];
        const double c = cache_[i].c, s = cache_[i].s;
        const Eigen::Vector3d r = p - b.centre;
        const Eigen::Vector3d l(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z());
        if ((l.cwiseAbs() - b.halfSize).maxCoeff() < margin) return false;
    }
    return true;
}

}  // namespace slam
