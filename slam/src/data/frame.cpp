#include "slam/data/frame.h"

#include "slam/camera/pinhole_camera.h"

namespace slam {

Frame::Frame(uint64_t id, double timestamp, const PinholeCamera& camera, const ScaleLevels& levels,
             FrameFeatures features)
    : id_(id),
      timestamp_(timestamp),
      camera_(&camera),
      levels_(&levels),
      features_(std::move(features)),
      grid_(features_.keysUn, camera.undistortedBounds()) {
    mapPoints.resize(features_.keysUn.size());
    outlier.assign(features_.keysUn.size(), 0);
}

bool Frame::isInFrustum(MapPoint& mp, double viewingCosLimit) const {
    mp.track.inView = false;
    const Eigen::Vector3d& P = mp.position();
    const Eigen::Vector3d pc = pose() * P;
    if (pc.z() <= 0.0) return false;
    const Eigen::Vector2d uv = camera_->project(pc);
    if (!camera_->inImage(uv)) return false;
    const Eigen::Vector3d PO = P - pose().centre();
    const double dist = PO.norm();
    if (dist < mp.minDistance() || dist > mp.maxDistance()) return false;
    const double viewCos = PO.dot(mp.normal()) / dist;
    if (viewCos < viewingCosLimit) return false;
    mp.track.inView = true;
    mp.track.projX = uv.x();
    mp.track.projY = uv.y();
    mp.track.level = mp.predictLevel(dist, *levels_);
    mp.track.viewCos = viewCos;
    return true;
}

}  // namespace slam
