#pragma once
// One explored configuration and what it gives: the unit that predict,
// measure, the Pareto analysis and the profile writer all exchange.
// Plain value type; thread-compatible.

#include <map>
#include <string>

namespace dse {

struct Configuration {
    std::string mapping;                 // e.g. "map3"
    std::map<std::string, int> freqMhz;  // cluster name -> frequency

    // Stable text key, e.g. "map3/big=1800/little=1000", used to resume.
    std::string key() const;
    bool operator==(const Configuration&) const = default;
};

struct DesignPoint {
    Configuration config;
    double fps = 0.0;
    double powerW = 0.0;
    // Measured only: the board did not hold the configuration's frequencies
    // while it was measured (read back below the target, or logged
    // throttled), so fps and power belong to some lower frequency. Such a
    // point is left out of the Pareto front and the profile choice unless the
    // choice rule allows it (ChoiceRule::allowThrottled).
    bool throttled = false;
};

}  // namespace dse
