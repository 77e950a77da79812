// Battery sources: the power_supply class on a fake sysfs tree, and the
// configured model integrating motor plus profile power over time.
#include <gtest/gtest.h>

#include "battery_model.h"
#include "sysfs_battery.h"
#include "temp_dir.h"

namespace slamd {
namespace {

using test::TempDir;

void supply(const TempDir& t, const std::string& attr, const std::string& value) {
    t.write("class/power_supply/BAT0/" + attr, value + "\n");
}

TEST(SysfsBattery, EnergyNowIsPreferred) {
    TempDir t;
    supply(t, "energy_now", "20000000");  // uWh
    supply(t, "charge_now", "1");         // ignored when energy_now exists
    supply(t, "voltage_now", "14800000");
    supply(t, "current_now", "-5600000");
    supply(t, "capacity", "75");
    supply(t, "status", "Discharging");
    SysfsBattery b(t.path(), "BAT0");
    const auto s = b.sample(0.0);
    ASSERT_TRUE(s.valid) << s.problem;
    EXPECT_DOUBLE_EQ(s.remainingWh, 20.0);
    EXPECT_DOUBLE_EQ(*s.voltageV, 14.8);
    EXPECT_DOUBLE_EQ(*s.currentA, 5.6);
    EXPECT_DOUBLE_EQ(*s.capacityPercent, 75.0);
    EXPECT_EQ(s.status, "Discharging");
}

TEST(SysfsBattery, ChargeTimesVoltageWithoutEnergy) {
    TempDir t;
    supply(t, "charge_now", "1500000");  // uAh
    supply(t, "voltage_now", "15000000");
    SysfsBattery b(t.path(), "BAT0");
    const auto s = b.sample(0.0);
    ASSERT_TRUE(s.valid) << s.problem;
    EXPECT_NEAR(s.remainingWh, 1.5 * 15.0, 1e-12);
}

TEST(SysfsBattery, CapacityTimesFullEnergyAsLastResort) {
    TempDir t;
    supply(t, "capacity", "40");
    supply(t, "energy_full", "26640000");
    SysfsBattery b(t.path(), "BAT0");
    const auto s = b.sample(0.0);
    ASSERT_TRUE(s.valid) << s.problem;
    EXPECT_NEAR(s.remainingWh, 0.4 * 26.64, 1e-12);
}

TEST(SysfsBattery, MissingSupplyIsInvalidWithReason) {
    TempDir t;
    SysfsBattery b(t.path(), "BAT0");
    const auto s = b.sample(0.0);
    EXPECT_FALSE(s.valid);
    EXPECT_NE(s.problem.find("class/power_supply/BAT0: no such power supply"), std::string::npos) << s.problem;
}

TEST(SysfsBattery, GarbageValuesNameTheFile) {
    {
        TempDir t;
        supply(t, "energy_now", "lots");
        SysfsBattery b(t.path(), "BAT0");
        const auto s = b.sample(0.0);
        EXPECT_FALSE(s.valid);
        EXPECT_NE(s.problem.find("energy_now: expected an integer, got 'lots'"), std::string::npos) << s.problem;
    }
    {
        TempDir t;
        supply(t, "capacity", "250");
        supply(t, "energy_full", "26640000");
        SysfsBattery b(t.path(), "BAT0");
        const auto s = b.sample(0.0);
        EXPECT_FALSE(s.valid);
        EXPECT_NE(s.problem.find("capacity: 250 is not a percentage"), std::string::npos) << s.problem;
    }
    {
        TempDir t;
        supply(t, "charge_now", "1000");
        supply(t, "voltage_now", "-3");
        SysfsBattery b(t.path(), "BAT0");
        EXPECT_FALSE(b.sample(0.0).valid);
    }
    {
        TempDir t;
        supply(t, "status", "Discharging");  // nothing to compute energy from
        SysfsBattery b(t.path(), "BAT0");
        const auto s = b.sample(0.0);
        EXPECT_FALSE(s.valid);
        EXPECT_NE(s.problem.find("no usable energy_now"), std::string::npos) << s.problem;
    }
}

TEST(BatteryModel, IntegratesMotorAndProfilePower) {
    BatteryModelConfig c;  // the paper's quadcopter: 1800 mAh, 14.8 V, motors 71 W
    BatteryModel m(c);
    EXPECT_DOUBLE_EQ(m.fullWh(), 1.8 * 14.8);
    m.setLoadPower(11.70, 0.0);
    auto s = m.sample(0.0);
    EXPECT_DOUBLE_EQ(s.remainingWh, 26.64);
    s = m.sample(600.0);  // 10 min at 82.7 W
    EXPECT_NEAR(s.remainingWh, 26.64 - 82.70 * 600.0 / 3600.0, 1e-9);
    m.setLoadPower(9.57, 600.0);  // profile C from now on
    s = m.sample(900.0);
    EXPECT_NEAR(s.remainingWh, 26.64 - 82.70 * 600.0 / 3600.0 - 80.57 * 300.0 / 3600.0, 1e-9);
    EXPECT_NEAR(*s.capacityPercent, 100.0 * s.remainingWh / 26.64, 1e-9);
    EXPECT_NEAR(*s.currentA, 80.57 / 14.8, 1e-12);
    // Never below zero, and a clock that steps back drains nothing.
    s = m.sample(100000.0);
    EXPECT_DOUBLE_EQ(s.remainingWh, 0.0);
    EXPECT_DOUBLE_EQ(m.sample(50.0).remainingWh, 0.0);
}

TEST(BatteryModel, InitialChargeFromConfiguration) {
    BatteryModelConfig c;
    c.initialPercent = 50.0;
    BatteryModel m(c);
    EXPECT_DOUBLE_EQ(m.sample(3.0).remainingWh, 13.32);
}

}  // namespace
}  // namespace slamd
