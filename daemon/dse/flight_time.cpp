#include "dse/flight_time.h"

#include <cmath>
#include <cstdio>

namespace dse {

double flightTimeSeconds(const FlightBudget& budget, double computePowerW) {
    const double energyWh = budget.capacityAh * budget.voltageV;
    return energyWh / (budget.motorPowerW + computePowerW) * 3600.0;
}

std::string formatFlightTime(double seconds) {
    const long long hundredthsOfMinute = std::llround(seconds / 60.0 * 100.0);
    const long long minutes = hundredthsOfMinute / 100;
    const long long secs = std::llround(static_cast<double>(hundredthsOfMinute % 100) * 0.6);
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%lld:%02lld", minutes, secs);
    return buf;
}

}  // namespace dse
