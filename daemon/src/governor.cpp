#include "governor.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace slamd {

namespace {

std::string secs(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f s", s);
    return buf;
}

}  // namespace

Governor::Governor(ProfileSet profiles, const GovernorConfig& config, int initial, double nowS)
    : profiles_(std::move(profiles)),
      config_(config),
      bySpeed_(profiles_.bySpeed()),
      current_(initial),
      lastSwitchS_(nowS) {
    upgrade_.setTimeFromFalse(config_.upgradeDelayS);
    downgrade_.setTimeFromFalse(config_.downgradeDelayS);
    invalid_.setTimeFromFalse(config_.invalidDelayS);
    last_.profile = current_;
    last_.previous = current_;
    last_.reason = "started on profile " + name(current_);
}

double Governor::endurance(double remainingWh, double motorW, double profileW) {
    const double p = motorW + profileW;
    return p > 0.0 ? remainingWh * 3600.0 / p : std::numeric_limits<double>::infinity();
}

int Governor::rank(int profile) const {
    for (std::size_t i = 0; i < bySpeed_.size(); ++i)
        if (bySpeed_[i] == profile) return static_cast<int>(i);
    return static_cast<int>(bySpeed_.size());
}

std::string Governor::name(int profile) const {
    return profile >= 0 && static_cast<std::size_t>(profile) < profiles_.profiles.size()
               ? profiles_.profiles[static_cast<std::size_t>(profile)].name
               : "?";
}

GovernorDecision Governor::make(int target, double nowS, std::string reason, std::optional<double> endurance) {
    GovernorDecision d;
    d.previous = current_;
    d.profile = target;
    d.changed = target != current_;
    d.manual = manual_;
    d.enduranceS = endurance;
    d.reason = std::move(reason);
    if (d.changed) {
        current_ = target;
        lastSwitchS_ = nowS;
        upgrade_.reset(false);
        downgrade_.reset(false);
    }
    last_ = d;
    return d;
}

GovernorDecision Governor::update(const BatterySample& battery, double nowS) {
    if (!manual_) return decideAuto(battery, nowS);
    std::string reason = "manual override holds " + name(current_);
    std::optional<double> e;
    if (battery.valid) {
        e = endurance(battery.remainingWh, config_.motorPowerW,
                      profiles_.profiles[static_cast<std::size_t>(current_)].expectedPowerW);
        reason += " (endurance " + secs(*e) + (*e >= config_.requiredFlightTimeS ? " covers" : " does NOT cover") +
                  " required " + secs(config_.requiredFlightTimeS) + ")";
    } else {
        reason += " (battery data unusable: " + battery.problem + ")";
    }
    return make(current_, nowS, reason, e);
}

GovernorDecision Governor::decideInvalid(const BatterySample& battery, double nowS) {
    invalid_.update(true, nowS);
    upgrade_.reset(false);
    downgrade_.reset(false);
    const int frugal = profiles_.mostFrugal();
    const std::string why = "battery data unusable (" + battery.problem + ")";
    if (!invalid_.state())
        return make(current_, nowS,
                    why + "; holding " + name(current_) + " for " + secs(invalid_.pendingFor(nowS)) + " of " +
                        secs(config_.invalidDelayS) + " before falling back to most frugal " + name(frugal),
                    std::nullopt);
    if (current_ == frugal)
        return make(current_, nowS, why + "; staying on most frugal profile " + name(frugal), std::nullopt);
    return make(frugal, nowS, why + "; switching from " + name(current_) + " to most frugal profile " + name(frugal),
                std::nullopt);
}

GovernorDecision Governor::decideAuto(const BatterySample& battery, double nowS) {
    if (!battery.valid) return decideInvalid(battery, nowS);
    invalid_.reset(false);

    const double required = config_.requiredFlightTimeS;
    auto endur = [&](int p) {
        return endurance(battery.remainingWh, config_.motorPowerW,
                         profiles_.profiles[static_cast<std::size_t>(p)].expectedPowerW);
    };
    int desired = -1, upgradeTarget = -1;
    for (int p : bySpeed_) {
        if (desired < 0 && endur(p) >= required) desired = p;
        if (upgradeTarget < 0 && endur(p) >= required + config_.upgradeMarginS) upgradeTarget = p;
    }
    const bool noneCovers = desired < 0;
    if (noneCovers) desired = profiles_.mostFrugal();

    const int rc = rank(current_);
    const bool wantDown = rank(desired) > rc;
    const bool wantUp = !wantDown && upgradeTarget >= 0 && rank(upgradeTarget) < rc;
    upgrade_.update(wantUp, nowS);
    downgrade_.update(wantDown, nowS);
    const double dwellLeft = config_.minDwellS - (nowS - lastSwitchS_);
    const std::string cur = name(current_) + " (endurance " + secs(endur(current_)) + ")";
    const std::string req = "required " + secs(required);

    if (wantDown) {
        const std::string shortBy = cur + " falls short of " + req;
        if (!downgrade_.state())
            return make(current_, nowS,
                        shortBy + "; downgrade pending " + secs(downgrade_.pendingFor(nowS)) + " of " +
                            secs(config_.downgradeDelayS),
                        endur(current_));
        if (dwellLeft > 0)
            return make(current_, nowS, shortBy + "; minimum dwell holds it " + secs(dwellLeft) + " more",
                        endur(current_));
        const std::string to = name(desired) + " (endurance " + secs(endur(desired)) + ")";
        return make(desired, nowS,
                    noneCovers ? "no profile covers " + req + "; switching from " + name(current_) +
                                     " to most frugal " + to
                               : shortBy + "; switching to " + to,
                    endur(desired));
    }
    if (wantUp) {
        const std::string better = name(upgradeTarget) + " (endurance " + secs(endur(upgradeTarget)) +
                                   ") covers " + req + " with margin " + secs(config_.upgradeMarginS);
        if (!upgrade_.state())
            return make(current_, nowS,
                        better + "; upgrade pending " + secs(upgrade_.pendingFor(nowS)) + " of " +
                            secs(config_.upgradeDelayS),
                        endur(current_));
        if (dwellLeft > 0)
            return make(current_, nowS, better + "; minimum dwell holds " + name(current_) + " " + secs(dwellLeft) + " more",
                        endur(current_));
        return make(upgradeTarget, nowS, better + "; switching from " + name(current_), endur(upgradeTarget));
    }
    if (noneCovers)
        return make(current_, nowS, "no profile covers " + req + "; staying on most frugal " + cur, endur(current_));
    std::string reason = cur + " covers " + req;
    if (rank(desired) < rc)
        reason += "; faster " + name(desired) + " (endurance " + secs(endur(desired)) + ") lacks the " +
                  secs(config_.upgradeMarginS) + " margin";
    else if (rc == 0)
        reason += "; it is the fastest profile";
    return make(current_, nowS, reason, endur(current_));
}

kpn::Result<GovernorDecision> Governor::setManual(const std::string& profile, const std::string& who, double nowS) {
    const int idx = profiles_.find(profile);
    if (idx < 0) {
        std::string known;
        for (const auto& p : profiles_.profiles) known += (known.empty() ? "" : ", ") + p.name;
        return kpn::Error("no profile named '" + profile + "' (known: " + known + ")");
    }
    manual_ = true;
    return make(idx, nowS, "manual override to " + profile + " by " + who, std::nullopt);
}

void Governor::setAutomatic(double) {
    manual_ = false;
    upgrade_.reset(false);
    downgrade_.reset(false);
    invalid_.reset(false);
    last_.manual = false;
    last_.reason = "automatic mode resumed on " + name(current_);
}

void Governor::revert(int profile, const std::string& why, double nowS) {
    const int failed = current_;
    current_ = profile;
    lastSwitchS_ = nowS;
    last_.changed = false;
    last_.previous = failed;
    last_.profile = profile;
    last_.reason = "switch to " + name(failed) + " failed (" + why + "); kept " + name(profile);
}

kpn::Status Governor::setRequiredFlightTime(double seconds) {
    if (!(seconds >= 0.0) || seconds > 86400.0)
        return kpn::Error("required flight time " + std::to_string(seconds) + " s: expected 0..86400 seconds");
    config_.requiredFlightTimeS = seconds;
    return {};
}

}  // namespace slamd
