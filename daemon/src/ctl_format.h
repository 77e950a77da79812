#pragma once
// Human-readable renderings of slamd's replies for slamctl.

#include <string>

#include <nlohmann/json.hpp>

namespace slamd {

std::string formatStatus(const nlohmann::json& status);
std::string formatWatchLine(const nlohmann::json& status);
std::string formatProfile(const nlohmann::json& profile);

}  // namespace slamd
