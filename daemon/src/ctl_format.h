#pragma once
// Human-readable renderings of slamd's replies for slamctl.

#include <string>

#include <nlohmann/json.hpp>

namespace slamd {

std::string formatStatus(const nlohmann::json& status);
std::string formatWatchLine(const nlohmann::json& status);
std::string formatProfile(const nlohmann::json& profile);
// One event of the `poses` stream as a TUM trajectory line
// ("timestamp tx ty tz qx qy qz qw", so that `slamctl poses > live.txt` is
// readable by evo and slam-ate), or a comment line for a frame without a
// pose; a change of the reset counter from *lastReset (-1: none yet) comes
// first as a comment of its own. No trailing newline.
std::string formatPoseEvent(const nlohmann::json& event, long long* lastReset);

}  // namespace slamd
