#pragma once
// Writes any Sequence in the EuRoC/ASL layout that EurocSequence reads back
// identically: mav0/cam0/data.csv, data/<t_ns>.png (lossless), sensor.yaml
// and, with ground truth, state_groundtruth_estimate0/data.csv holding the
// camera poses with T_BS = identity (the body is the camera).

#include <string>

#include "kpn/result.h"
#include "slam/io/sequence.h"

namespace slam {

// Creates `root`/mav0/... (root may exist; files in it are overwritten).
// Frames [first, first + count) are written; count 0 means to the end.
kpn::Status writeAslSequence(const Sequence& sequence, const std::string& root, size_t first = 0,
                             size_t count = 0);

}  // namespace slam
