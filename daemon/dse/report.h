#pragma once
// Writing an exploration's outputs: the terminal report, the CSV of every
// point, the SVG plot and the profiles in format v1. Shared by predict,
// measure and analyze so their outputs are identical in shape.

#include <string>
#include <vector>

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

// Where the written profiles come from, for the comment on top of the file.
struct Provenance {
    std::string how;         // "predicted" or "measured" (also the plot's title)
    std::string regenerate;  // the command line that rewrites the profiles file
    std::string note;        // what the expected values are, one or more lines
};

// The profile file's header comment (without "# " prefixes).
std::string profilesComment(const PlatformModel& platform, const DseConfig& config,
                            const Provenance& provenance);

// `slam-dse <command> ...` for a profiles file: the arguments, each quoted
// for a POSIX shell when it needs it.
std::string commandLine(const std::vector<std::string>& args);

// Writes whichever of profiles/plot/csv have a non-empty path.
kpn::Status writeOutputs(const Analysis& analysis, const DseConfig& config,
                         const PlatformModel& platform, const Provenance& provenance,
                         const std::string& profilesPath, const std::string& plotPath,
                         const std::string& csvPath);

}  // namespace dse
