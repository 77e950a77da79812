#pragma once
// ORB-SLAM2's keypoint distribution: split the detection area recursively
// into quadrants until there are as many non-empty nodes as wanted, then keep
// the strongest corner of each node. Spreads features evenly over the image
// instead of clustering them on the most contrasted region.

#include <vector>

#include <opencv2/core.hpp>

namespace slam {

// corners: candidates inside region, in raster order (as detectGridFast gives
// them). Returns the indices (ascending) of at most `target` corners: one per
// final node, the highest response (ties: lowest index); if the last split
// overshoots, the weakest extra ones are dropped. Reentrant.
std::vector<int> distributeQuadtree(const std::vector<cv::KeyPoint>& corners,
                                    const cv::Rect2f& region, int target);

}  // namespace slam
