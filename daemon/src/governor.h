#pragma once
// Chooses the power profile. Pure logic over plain values: a battery sample
// and the time go in, a decision with a human-readable reason comes out;
// applying it to the hardware is someone else's job (PolicyApplier).
//
// Policy (docs/daemon.md): predicted endurance of profile p is
//   t(p) = E_remaining / (P_motors + P_profile(p)).
// The governor runs the fastest profile whose endurance covers the flight
// time still required. Moving to a faster profile needs a margin
// (upgradeMarginS) that holds for upgradeDelayS; moving to a slower one
// happens once the current profile has fallen short for downgradeDelayS.
// Either switch waits for minDwellS after the previous one. Battery data that
// is missing or implausible for invalidDelayS sends the governor to the most
// frugal profile (the choice that maximises flight time when the energy is
// unknown), ignoring dwell. Manual override pins a profile until automatic
// mode is requested again. Thread-compatible: owned by the event loop.

#include <optional>
#include <string>
#include <vector>

#include "battery_source.h"
#include "hysteresis.h"
#include "profile_set.h"

namespace slamd {

struct GovernorConfig {
    double requiredFlightTimeS = 1140.0;  // 19 minutes
    double motorPowerW = 71.0;
    double upgradeMarginS = 60.0;
    double upgradeDelayS = 10.0;
    double downgradeDelayS = 2.0;
    double minDwellS = 30.0;
    double invalidDelayS = 5.0;
};

struct GovernorDecision {
    int profile = -1;
    int previous = -1;
    bool changed = false;
    bool manual = false;
    std::optional<double> enduranceS;  // of `profile`, when the battery is known
    std::string reason;
};

class Governor {
public:
    // `initial` is the profile running at `nowS` (index into profiles).
    Governor(ProfileSet profiles, const GovernorConfig& config, int initial, double nowS);

    GovernorDecision update(const BatterySample& battery, double nowS);
    // Manual override; `who` goes into the reason. Errors name the profile.
    kpn::Result<GovernorDecision> setManual(const std::string& name, const std::string& who, double nowS);
    void setAutomatic(double nowS);
    // Undoes a switch that could not be applied: back to `profile`, with why.
    void revert(int profile, const std::string& why, double nowS);

    kpn::Status setRequiredFlightTime(double seconds);
    double requiredFlightTime() const { return config_.requiredFlightTimeS; }

    int current() const { return current_; }
    bool manual() const { return manual_; }
    const GovernorDecision& last() const { return last_; }
    const ProfileSet& profiles() const { return profiles_; }

    static double endurance(double remainingWh, double motorW, double profileW);

private:
    GovernorDecision decideAuto(const BatterySample& battery, double nowS);
    GovernorDecision decideInvalid(const BatterySample& battery, double nowS);
    GovernorDecision make(int target, double nowS, std::string reason, std::optional<double> endurance);
    int rank(int profile) const;
    std::string name(int profile) const;

    ProfileSet profiles_;
    GovernorConfig config_;
    std::vector<int> bySpeed_;
    int current_;
    bool manual_ = false;
    double lastSwitchS_;
    Hysteresis upgrade_;
    Hysteresis downgrade_;
    Hysteresis invalid_;
    GovernorDecision last_;
};

}  // namespace slamd
