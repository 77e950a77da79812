#pragma once
// Writing an exploration's outputs: the terminal report, the CSV of every
// point, the SVG plot and the profiles in format v1. Shared by predict,
// measure and analyze so their outputs are identical in shape.

#include <string>

#include "dse/analysis.h"
#include "dse/calibration.h"
#include "dse/dse_config.h"
#include "dse/platform_model.h"
#include "dse/profile_file.h"
#include "kpn/result.h"

namespace dse {

std::string formatCalibration(const CalibrationResult& result);

std::string formatReport(const Analysis& analysis, const DseConfig& config);

std::string formatCsv(const Analysis& analysis, const DseConfig& config);

// The chosen points as a ProfileSet (kHz, two-decimal expectations).
ProfileSet chosenProfiles(const Analysis& analysis, const PlatformModel& platform);

// Writes whichever of profiles/plot/csv have a non-empty path.
kpn::Status writeOutputs(const Analysis& analysis, const DseConfig& config,
                         const PlatformModel& platform, const std::string& how,
                         const std::string& profilesPath, const std::string& plotPath,
                         const std::string& csvPath);

}  // namespace dse
