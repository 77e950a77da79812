#pragma once
// Flight-time arithmetic of the power budget: a battery of C ampere-hours at
// V volts feeds the motors and the computer, so t = C*V / (P_motors + P).
// Pure functions; thread-safe.

#include <string>

namespace dse {

struct FlightBudget {
    double capacityAh = 1.8;
    double voltageV = 14.8;
    double motorPowerW = 71.0;
};

// Seconds of flight with the computer drawing `computePowerW`.
double flightTimeSeconds(const FlightBudget& budget, double computePowerW);

// "mm:ss" the way the paper prints it: the time in minutes is rounded to
// hundredths first and that fraction is turned into seconds. Rounding the
// exact seconds instead would print 19:20, 19:30, 19:50 for A/B/C (B is
// 1169.56 s); the paper's 19:29 for B only follows from this two-step rule.
std::string formatFlightTime(double seconds);

}  // namespace dse
