#include "dse/flight_time.h"

#include <gtest/gtest.h>

namespace dse {
namespace {

const FlightBudget kPaper{1.8, 14.8, 71.0};

TEST(FlightTime, ExactSecondsFollowCapacityTimesVoltageOverPower) {
    // 26.64 Wh / 82.70 W = 0.322128 h
    EXPECT_NEAR(flightTimeSeconds(kPaper, 11.70), 26.64 / 82.70 * 3600.0, 1e-9);
    EXPECT_NEAR(flightTimeSeconds(kPaper, 11.70), 1159.66, 0.01);
    EXPECT_NEAR(flightTimeSeconds(kPaper, 11.00), 1169.56, 0.01);
    EXPECT_NEAR(flightTimeSeconds(kPaper, 9.57), 1190.32, 0.01);
}

TEST(FlightTime, ReproducesThePapersABC) {
    EXPECT_EQ(formatFlightTime(flightTimeSeconds(kPaper, 11.70)), "19:20");
    EXPECT_EQ(formatFlightTime(flightTimeSeconds(kPaper, 11.00)), "19:29");
    EXPECT_EQ(formatFlightTime(flightTimeSeconds(kPaper, 9.57)), "19:50");
}

TEST(FlightTime, MorePowerFliesLessAndZeroComputeIsTheMotorsAlone) {
    EXPECT_GT(flightTimeSeconds(kPaper, 9.0), flightTimeSeconds(kPaper, 12.0));
    EXPECT_NEAR(flightTimeSeconds(kPaper, 0.0), 26.64 / 71.0 * 3600.0, 1e-9);
}

TEST(FlightTime, FormatPadsSecondsAndNeverPrintsSixty) {
    EXPECT_EQ(formatFlightTime(65.0), "1:05");
    EXPECT_EQ(formatFlightTime(119.9), "2:00");  // 1.998 min -> 2.00
    EXPECT_EQ(formatFlightTime(119.4), "1:59");  // 1.990 min -> 1:59.4 -> 59
}

}  // namespace
}  // namespace dse
