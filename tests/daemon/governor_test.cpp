// Governor decisions on a fake clock with the paper's A/B/C profiles:
// A 11.70 W, B 11.00 W, C 9.57 W, motors 71 W, required 1140 s.
#include <gtest/gtest.h>

#include <cmath>

#include "governor.h"
#include "hysteresis.h"

namespace slamd {
namespace {

ProfileSet paperProfiles() {
    ProfileSet s;
    s.platform = "odroid-xu4";
    s.clusters = {{"big", {4, 5, 6, 7}, "policy4"}, {"little", {0, 1, 2, 3}, "policy0"}};
    s.profiles = {{"A", "map3", {{"big", 1800000}, {"little", 1000000}}, 17.24, 11.70},
                  {"B", "map3", {{"big", 1800000}, {"little", 800000}}, 16.70, 11.00},
                  {"C", "map3", {{"big", 1600000}, {"little", 800000}}, 15.60, 9.57}};
    return s;
}

GovernorConfig quickConfig() {
    GovernorConfig c;
    c.requiredFlightTimeS = 1140.0;
    c.motorPowerW = 71.0;
    c.upgradeMarginS = 10.0;
    c.upgradeDelayS = 5.0;
    c.downgradeDelayS = 2.0;
    c.minDwellS = 0.0;
    c.invalidDelayS = 5.0;
    return c;
}

BatterySample energy(double wh) {
    BatterySample b;
    b.valid = true;
    b.remainingWh = wh;
    return b;
}

// Energy at which profile power `p` gives exactly `seconds` of endurance.
double whFor(double seconds, double p) { return seconds * (71.0 + p) / 3600.0; }

constexpr int A = 0, B = 1, C = 2;

TEST(Hysteresis, FollowsRequestOnlyAfterItHeld) {
    Hysteresis h(false);
    h.setTimeFromFalse(3.0);
    h.setTimeFromTrue(1.0);
    h.update(true, 10.0);
    EXPECT_FALSE(h.state());
    h.update(true, 12.9);
    EXPECT_FALSE(h.state());
    EXPECT_NEAR(h.pendingFor(12.9), 2.9, 1e-12);
    h.update(true, 13.0);
    EXPECT_TRUE(h.state());
    h.update(false, 13.5);  // a short dip does not count ...
    h.update(true, 13.9);   // ... and a renewed request restarts nothing
    EXPECT_TRUE(h.state());
    h.update(false, 14.0);
    h.update(false, 15.0);
    EXPECT_FALSE(h.state());
}

TEST(Governor, EnduranceIsEnergyOverTotalPower) {
    EXPECT_DOUBLE_EQ(Governor::endurance(26.64, 71.0, 11.70), 26.64 * 3600.0 / 82.70);
    // Full paper battery (1800 mAh at 14.8 V) with profile A: about 19.3 minutes.
    EXPECT_NEAR(Governor::endurance(1.8 * 14.8, 71.0, 11.70) / 60.0, 19.33, 0.01);
}

TEST(Governor, StaysOnFastestWhenItCovers) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    const auto d = g.update(energy(26.64), 1.0);
    EXPECT_EQ(d.profile, A);
    EXPECT_FALSE(d.changed);
    EXPECT_NE(d.reason.find("A (endurance 1160 s) covers required 1140 s"), std::string::npos) << d.reason;
    ASSERT_TRUE(d.enduranceS);
    EXPECT_NEAR(*d.enduranceS, 26.64 * 3600.0 / 82.70, 1e-9);
}

TEST(Governor, DowngradesToFastestProfileThatStillCovers) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    // Between A's and B's thresholds: A falls short, B covers.
    const double wh = (whFor(1140, 11.70) + whFor(1140, 11.00)) / 2.0;
    auto d = g.update(energy(wh), 10.0);
    EXPECT_FALSE(d.changed);
    EXPECT_NE(d.reason.find("downgrade pending"), std::string::npos) << d.reason;
    d = g.update(energy(wh), 11.9);
    EXPECT_FALSE(d.changed);
    d = g.update(energy(wh), 12.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, B);
    EXPECT_EQ(d.previous, A);
    EXPECT_NE(d.reason.find("falls short of required 1140 s; switching to B"), std::string::npos) << d.reason;
}

TEST(Governor, NoProfileCoversMeansMostFrugal) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    g.update(energy(10.0), 0.0);
    const auto d = g.update(energy(10.0), 2.0);
    EXPECT_EQ(d.profile, C);
    EXPECT_NE(d.reason.find("no profile covers required 1140 s"), std::string::npos) << d.reason;
    const auto again = g.update(energy(9.0), 3.0);
    EXPECT_FALSE(again.changed);
    EXPECT_NE(again.reason.find("staying on most frugal C"), std::string::npos) << again.reason;
}

TEST(Governor, UpgradeNeedsMarginHeldForTheDelay) {
    Governor g(paperProfiles(), quickConfig(), C, 0.0);
    // A covers 1140 s but not 1140 + 10 s: only B is an upgrade with margin.
    const double justA = whFor(1145, 11.70);
    ASSERT_GE(Governor::endurance(justA, 71, 11.00), 1150.0);
    auto d = g.update(energy(justA), 0.0);
    EXPECT_FALSE(d.changed);
    EXPECT_NE(d.reason.find("B (endurance"), std::string::npos) << d.reason;
    EXPECT_NE(d.reason.find("upgrade pending"), std::string::npos) << d.reason;
    d = g.update(energy(justA), 4.9);
    EXPECT_FALSE(d.changed);
    d = g.update(energy(justA), 5.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, B);
    // On B now: A covers but lacks the margin, so B stays.
    d = g.update(energy(justA), 100.0);
    EXPECT_FALSE(d.changed);
    EXPECT_NE(d.reason.find("faster A"), std::string::npos) << d.reason;
    EXPECT_NE(d.reason.find("lacks the 10 s margin"), std::string::npos) << d.reason;
}

TEST(Governor, HysteresisStopsFlappingAroundAThreshold) {
    Governor g(paperProfiles(), quickConfig(), B, 0.0);
    const double edge = whFor(1140, 11.70);  // A exactly at the requirement
    int switches = 0;
    for (int k = 0; k < 200; ++k) {
        const double noise = (k % 2 ? 1 : -1) * 0.002;  // +-2 mWh sensor noise
        if (g.update(energy(edge + noise), k * 0.5).changed) ++switches;
    }
    EXPECT_EQ(switches, 0);
    EXPECT_EQ(g.current(), B);
}

TEST(Governor, MinimumDwellDelaysTheNextSwitch) {
    GovernorConfig cfg = quickConfig();
    cfg.minDwellS = 30.0;
    Governor g(paperProfiles(), cfg, C, 0.0);
    const double plenty = 30.0;  // every profile covers with margin
    auto d = g.update(energy(plenty), 0.0);
    d = g.update(energy(plenty), 5.0);  // hysteresis satisfied, dwell not
    EXPECT_FALSE(d.changed);
    EXPECT_NE(d.reason.find("minimum dwell holds C 25 s more"), std::string::npos) << d.reason;
    d = g.update(energy(plenty), 29.9);
    EXPECT_FALSE(d.changed);
    d = g.update(energy(plenty), 30.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, A);
    // A sudden drop right after the switch also waits for the dwell.
    const double low = whFor(1140, 9.57) + 0.01;  // only C covers
    d = g.update(energy(low), 31.0);
    d = g.update(energy(low), 33.0);
    EXPECT_FALSE(d.changed);
    EXPECT_NE(d.reason.find("minimum dwell"), std::string::npos) << d.reason;
    d = g.update(energy(low), 60.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, C);
}

TEST(Governor, GarbageBatteryHoldsThenFallsBackToMostFrugal) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    BatterySample bad;
    bad.problem = "/sys/class/power_supply/BAT0/capacity: 250 is not a percentage 0..100";
    auto d = g.update(bad, 10.0);
    EXPECT_FALSE(d.changed);
    EXPECT_FALSE(d.enduranceS);
    EXPECT_NE(d.reason.find("battery data unusable (/sys/class/power_supply/BAT0/capacity: 250"), std::string::npos)
        << d.reason;
    EXPECT_NE(d.reason.find("holding A"), std::string::npos) << d.reason;
    d = g.update(bad, 14.9);
    EXPECT_FALSE(d.changed);
    d = g.update(bad, 15.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, C);
    EXPECT_NE(d.reason.find("to most frugal profile C"), std::string::npos) << d.reason;
    // Good data again: the normal policy takes over (upgrade after its delay).
    g.update(energy(30.0), 16.0);
    d = g.update(energy(30.0), 21.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, A);
}

TEST(Governor, ShortBatteryGlitchDoesNotSwitch) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    BatterySample bad;
    bad.problem = "read error";
    g.update(bad, 1.0);
    g.update(bad, 5.0);
    g.update(energy(26.64), 5.5);  // back before the 5 s delay ran out
    const auto d = g.update(bad, 9.0);  // a new glitch starts a new delay
    EXPECT_FALSE(d.changed);
    EXPECT_EQ(g.current(), A);
}

TEST(Governor, ManualOverrideAndBackToAutomatic) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    auto m = g.setManual("C", "uid 1000 (pid 42)", 1.0);
    ASSERT_TRUE(m);
    EXPECT_TRUE(m->changed);
    EXPECT_EQ(m->profile, C);
    EXPECT_NE(m->reason.find("manual override to C by uid 1000"), std::string::npos);
    EXPECT_TRUE(g.manual());
    auto d = g.update(energy(40.0), 100.0);  // A would be chosen in auto
    EXPECT_FALSE(d.changed);
    EXPECT_EQ(d.profile, C);
    EXPECT_NE(d.reason.find("manual override holds C"), std::string::npos) << d.reason;
    d = g.update(energy(5.0), 101.0);
    EXPECT_NE(d.reason.find("does NOT cover"), std::string::npos) << d.reason;

    auto bad = g.setManual("Z", "uid 0", 102.0);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("no profile named 'Z' (known: A, B, C)"), std::string::npos);
    EXPECT_EQ(g.current(), C);

    g.setAutomatic(103.0);
    EXPECT_FALSE(g.manual());
    g.update(energy(40.0), 103.0);
    d = g.update(energy(40.0), 108.0);
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.profile, A);
    EXPECT_FALSE(d.manual);
}

TEST(Governor, RequiredFlightTimeIsChangeableAtRuntime) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    const double wh = 26.0;  // A covers 1131 s, not 1140 s
    ASSERT_TRUE(g.setRequiredFlightTime(1100.0));
    auto d = g.update(energy(wh), 0.0);
    d = g.update(energy(wh), 10.0);
    EXPECT_EQ(g.current(), A);
    ASSERT_TRUE(g.setRequiredFlightTime(1140.0));
    g.update(energy(wh), 11.0);
    d = g.update(energy(wh), 13.0);
    EXPECT_EQ(d.profile, B);
    EXPECT_FALSE(g.setRequiredFlightTime(-1.0));
    EXPECT_FALSE(g.setRequiredFlightTime(std::nan("")));
    EXPECT_DOUBLE_EQ(g.requiredFlightTime(), 1140.0);
}

TEST(Governor, RevertKeepsLastGoodProfileAndSaysWhy) {
    Governor g(paperProfiles(), quickConfig(), A, 0.0);
    g.update(energy(10.0), 0.0);
    auto d = g.update(energy(10.0), 2.0);
    ASSERT_EQ(d.profile, C);
    g.revert(A, "scaling_setspeed: Permission denied", 2.0);
    EXPECT_EQ(g.current(), A);
    EXPECT_NE(g.last().reason.find("switch to C failed (scaling_setspeed: Permission denied); kept A"),
              std::string::npos)
        << g.last().reason;
}

}  // namespace
}  // namespace slamd
