#pragma once
// The daemon tests' name for the shared scratch directory.

#include "../common/temp_dir.h"

namespace slamd::test {
using kpnslam::test::TempDir;
}  // namespace slamd::test
