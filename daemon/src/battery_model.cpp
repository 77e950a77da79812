#include "battery_model.h"

#include <algorithm>
#include <sstream>

namespace slamd {

BatteryModel::BatteryModel(const BatteryModelConfig& config)
    : config_(config),
      fullWh_(config.capacityMah * 1e-3 * config.voltageV),
      remainingWh_(fullWh_ * config.initialPercent / 100.0) {}

std::string BatteryModel::describe() const {
    std::ostringstream os;
    os << "model " << config_.capacityMah << " mAh at " << config_.voltageV << " V, motors "
       << config_.motorPowerW << " W";
    return os.str();
}

void BatteryModel::integrate(double nowS) {
    if (!started_) {
        started_ = true;
        lastS_ = nowS;
        return;
    }
    const double dt = nowS - lastS_;
    if (dt <= 0.0) return;  // a clock that stands still or steps back drains nothing
    remainingWh_ = std::max(0.0, remainingWh_ - (config_.motorPowerW + loadW_) * dt / 3600.0);
    lastS_ = nowS;
}

void BatteryModel::setLoadPower(double watts, double nowS) {
    integrate(nowS);  // the old load applies up to now
    loadW_ = watts;
}

BatterySample BatteryModel::sample(double nowS) {
    integrate(nowS);
    BatterySample s;
    s.valid = true;
    s.remainingWh = remainingWh_;
    s.capacityPercent = fullWh_ > 0 ? 100.0 * remainingWh_ / fullWh_ : 0.0;
    s.voltageV = config_.voltageV;
    s.currentA = (config_.motorPowerW + loadW_) / config_.voltageV;
    s.status = "model";
    return s;
}

}  // namespace slamd
