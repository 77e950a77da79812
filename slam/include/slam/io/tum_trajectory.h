#pragma once
// TUM trajectory files: one "t tx ty tz qx qy qz qw" line per pose, pose =
// Twc (camera -> world), t in seconds; '#' lines are comments. Written with
// %.9f stamps and %.9g numbers, the precision the evaluation tools expect.

#include <string>

#include "kpn/result.h"
#include "slam/io/trajectory.h"

namespace slam {

// Written durably (slam/data/durable_file.h): a power cut leaves the
// previous file or the new one, whole.
kpn::Status writeTumTrajectory(const std::string& path, const Trajectory& trajectory);
std::string formatTumTrajectory(const Trajectory& trajectory);

// Lines need exactly 8 numbers and strictly increasing stamps; errors name
// file:line.
kpn::Result<Trajectory> readTumTrajectory(const std::string& path);

// A reference trajectory as tools/ate.py reads it: an ASL ground-truth CSV
// (first column in ns, i.e. > 1e12; q as w x y z) or a TUM file (seconds).
// Rows are sorted by time; poses are whatever the file holds (EuRoC: body).
kpn::Result<Trajectory> readReferenceTrajectory(const std::string& path);

}  // namespace slam
