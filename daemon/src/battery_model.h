#pragma once
// A battery that is not measured but modelled: capacity (mAh) at a nominal
// voltage, drained by the motors' constant power plus the SLAM computer's
// power (the active profile's expected power, set on every switch). Used when
// the board has no fuel gauge. Pure: time comes from the caller.

#include "battery_source.h"

namespace slamd {

struct BatteryModelConfig {
    double capacityMah = 1800.0;
    double voltageV = 14.8;
    double motorPowerW = 71.0;
    double initialPercent = 100.0;
};

class BatteryModel : public BatterySource {
public:
    explicit BatteryModel(const BatteryModelConfig& config);
    std::string describe() const override;
    BatterySample sample(double nowS) override;
    void setLoadPower(double watts, double nowS) override;

    double fullWh() const { return fullWh_; }

private:
    void integrate(double nowS);

    BatteryModelConfig config_;
    double fullWh_;
    double remainingWh_;
    double loadW_ = 0.0;
    double lastS_ = 0.0;
    bool started_ = false;
};

}  // namespace slamd
