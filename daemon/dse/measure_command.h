#pragma once
// `slam-dse measure`: the exploration on a real board (or a fake sysfs tree).

#include "dse/cli_options.h"

namespace dse {

int runMeasure(const CliOptions& options);

}  // namespace dse
