#pragma once
// A richly textured synthetic indoor scene with exact geometry: a room (an
// axis-aligned box seen from inside, z up, floor at z = 0) holding a few
// boxes that may be turned about z. Every surface carries its own procedural
// texture painted from the seed, so a seed fixes the scene bit for bit.
// Immutable after construction; casting rays is safe from many threads.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace slam {

namespace detail {
class ProceduralTexture;
}

struct SceneBox {
    Eigen::Vector3d centre;
    Eigen::Vector3d halfSize;
    double yaw = 0.0;  // rad about world z
};

class SyntheticScene {
public:
    struct Hit {
        double distance = 0.0;     // along the ray, in units of |direction|
        int surface = -1;          // index into the scene's surfaces
        float u = 0.0f, v = 0.0f;  // metres on the surface's texture
        float cosine = 1.0f;       // |cos| between the ray and the surface normal
    };

    // Room of roomSize metres with the given boxes (at most 64); textures of
    // `texel` metres painted from `seed`.
    SyntheticScene(const Eigen::Vector3d& roomSize, std::vector<SceneBox> boxes, uint64_t seed,
                   double texel = 0.006);
    // The "room" scene: 10 x 8 x 3.5 m with seven boxes (four in the corners,
    // two along the long walls, a pillar in the middle) jittered by the seed,
    // clear of the synthetic trajectories' flight path.
    static SyntheticScene room(uint64_t seed);

    SyntheticScene(SyntheticScene&&) noexcept;
    SyntheticScene& operator=(SyntheticScene&&) noexcept;
    ~SyntheticScene();

    const Eigen::Vector3d& roomSize() const { return room_; }
    const std::vector<SceneBox>& boxes() const { return boxes_; }
    size_t surfaceCount() const { return textures_.size(); }

    // First surface hit by origin + s * direction, s > 0 (always some wall
    // when the origin is inside the room and outside every box). Only the
    // boxes whose bit is set in boxMask are tested (see visibleBoxes()).
    std::optional<Hit> castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                               uint64_t boxMask = ~0ull) const;
    // Boxes that may be seen from `origin` within `halfAngle` (rad) of the
    // unit `axis`: a conservative cone test on their bounding spheres.
    uint64_t visibleBoxes(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis,
                          double halfAngle) const;
    // Intensity 0..255 of a hit, filtered for a footprint in metres.
    float shade(const Hit& hit, float footprint) const;
    // Whether a point is inside the room and outside every box by `margin`.
    bool isFree(const Eigen::Vector3d& p, double margin) const;

private:
    Eigen::Vector3d room_;
    std::vector<SceneBox> boxes_;
    // Per box: cos and sin of its yaw and its bounding sphere's squared
    // radius, so that most rays skip a box after a few multiplications.
    struct BoxCache {
        double c, s, radius2;
    };
    std::vector<BoxCache> cache_;
    std::vector<std::unique_ptr<detail::ProceduralTexture>>
        textures_;  // 6 room faces, then 5 per box
};

}  // namespace slam
