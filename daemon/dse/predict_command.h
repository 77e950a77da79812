#pragma once
// `slam-dse predict` and `slam-dse analyze`: exploration from the model, or
// the analysis of a measured results log. Return the process exit status.

#include "dse/cli_options.h"

namespace dse {

int runPredict(const CliOptions& options);
int runAnalyze(const CliOptions& options);

}  // namespace dse
