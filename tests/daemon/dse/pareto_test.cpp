#include "dse/pareto.h"

#include <gtest/gtest.h>

#include "dse/analysis.h"
#include "dse/profile_choice.h"

namespace dse {
namespace {

DesignPoint pt(const std::string& name, double fps, double w) {
    return {{name, {{"big", 1000}}}, fps, w};
}

TEST(Pareto, KeepsOnlyNonDominatedPointsSortedByPower) {
    const std::vector<DesignPoint> pts = {
        pt("a", 10, 5),  // front
        pt("b", 8, 6),   // dominated by a
        pt("c", 15, 8),  // front
        pt("d", 15, 9),  // dominated by c (same fps, more power)
        pt("e", 20, 12), // front
        pt("f", 12, 8),  // dominated by c
        pt("g", 4, 3),   // front (cheapest)
    };
    const auto front = paretoFront(pts);
    ASSERT_EQ(front.size(), 4u);
    EXPECT_EQ(pts[front[0]].config.mapping, "g");
    EXPECT_EQ(pts[front[1]].config.mapping, "a");
    EXPECT_EQ(pts[front[2]].config.mapping, "c");
    EXPECT_EQ(pts[front[3]].config.mapping, "e");
}

TEST(Pareto, KeepsOneOfExactDuplicatesTheFirst) {
    // Like map1 predicted at every LITTLE frequency: equal fps and power.
    const std::vector<DesignPoint> pts = {pt("x", 4, 3), pt("a", 10, 5), pt("b", 10, 5),
                                          pt("c", 10, 5), pt("d", 10, 5.0001)};
    EXPECT_FALSE(dominates(pts[1], pts[2]));
    EXPECT_FALSE(dominates(pts[2], pts[1]));
    const auto front = paretoFront(pts);
    ASSERT_EQ(front.size(), 2u);
    EXPECT_EQ(pts[front[0]].config.mapping, "x");
    EXPECT_EQ(pts[front[1]].config.mapping, "a");
    // Over a subset without the first duplicate, the next one stands for it.
    const auto sub = paretoFront(pts, {0, 2, 3});
    ASSERT_EQ(sub.size(), 2u);
    EXPECT_EQ(pts[sub[1]].config.mapping, "b");
    EXPECT_TRUE(paretoFront({}).empty());
}

TEST(ConstraintBox, BoundsAreInclusive) {
    const ConstraintBox box{10, 20, 9, 12};
    EXPECT_TRUE(box.contains(pt("x", 10, 9)));
    EXPECT_TRUE(box.contains(pt("x", 20, 12)));
    EXPECT_FALSE(box.contains(pt("x", 9.99, 10)));
    EXPECT_FALSE(box.contains(pt("x", 15, 12.01)));
    EXPECT_FALSE(box.contains(pt("x", 21, 10)));
    EXPECT_FALSE(box.contains(pt("x", 15, 8.9)));
}

TEST(ConstraintBox, FiltersTheFront) {
    const std::vector<DesignPoint> pts = {pt("slow", 8, 7), pt("in1", 15.6, 9.57),
                                          pt("in2", 17.24, 11.7), pt("hot", 19, 12.5)};
    const auto inBox = insideBox(pts, paretoFront(pts), {10, 20, 9, 12});
    ASSERT_EQ(inBox.size(), 2u);
    EXPECT_EQ(pts[inBox[0]].config.mapping, "in1");
    EXPECT_EQ(pts[inBox[1]].config.mapping, "in2");
}

TEST(ProfileChoice, FastestInBoxThenStepsThatBuyFlightTime) {
    const FlightBudget budget{1.8, 14.8, 71.0};
    // The paper's A/B/C plus front points that buy too little flight time.
    const std::vector<DesignPoint> pts = {
        pt("A", 17.24, 11.70), pt("A-", 17.10, 11.60),  // +1.4 s: skipped
        pt("B", 16.70, 11.00), pt("C", 15.60, 9.57), pt("D", 12.0, 9.2),
        pt("over", 19.0, 12.6),  // outside the box
    };
    const auto chosen = chooseProfiles(pts, {10, 20, 9, 12}, budget, {3, 8.0});
    ASSERT_EQ(chosen.size(), 3u);
    EXPECT_EQ(pts[chosen[0]].config.mapping, "A");
    EXPECT_EQ(pts[chosen[1]].config.mapping, "B");
    EXPECT_EQ(pts[chosen[2]].config.mapping, "C");
}

DesignPoint throttled(DesignPoint p) {
    p.throttled = true;
    return p;
}

TEST(ProfileChoice, LeavesThrottledPointsOutUnlessAllowed) {
    const FlightBudget budget{1.8, 14.8, 71.0};
    const std::vector<DesignPoint> pts = {
        throttled(pt("T1", 19.0, 11.8)),  // fastest in the box, frequencies not held
        throttled(pt("T2", 18.5, 10.9)),  // dominates A
        pt("A", 18.0, 11.0), pt("B", 17.0, 10.0), pt("C", 15.0, 9.2)};
    const ConstraintBox box{10, 20, 9, 12};
    const auto chosen = chooseProfiles(pts, box, budget, {3, 1.0});
    ASSERT_EQ(chosen.size(), 3u);
    EXPECT_EQ(pts[chosen[0]].config.mapping, "A");
    EXPECT_EQ(pts[chosen[1]].config.mapping, "B");
    EXPECT_EQ(pts[chosen[2]].config.mapping, "C");
    EXPECT_EQ(eligiblePoints(pts, {3, 1.0}), (std::vector<size_t>{2, 3, 4}));

    ChoiceRule allow{3, 1.0};
    allow.allowThrottled = true;
    const auto withThrottled = chooseProfiles(pts, box, budget, allow);
    ASSERT_EQ(withThrottled.size(), 3u);
    EXPECT_EQ(pts[withThrottled[0]].config.mapping, "T1");
    EXPECT_EQ(pts[withThrottled[1]].config.mapping, "T2");  // A is dominated by T2
    EXPECT_EQ(pts[withThrottled[2]].config.mapping, "B");

    // Nothing but throttled points in the box: no profiles.
    EXPECT_TRUE(chooseProfiles({pts[0], pts[1]}, box, budget, {3, 1.0}).empty());
}

TEST(Analysis, ListsThrottledPointsOffTheFrontAndMarksThem) {
    const std::vector<DesignPoint> pts = {throttled(pt("T", 19.0, 11.8)), pt("A", 18.0, 11.0),
                                          pt("C", 15.6, 9.57)};
    const Analysis a = analyse(pts, {10, 20, 9, 12}, {1.8, 14.8, 71.0}, {3, 5.0}, {"A", "B", "C"});
    EXPECT_EQ(a.throttled, 1u);
    EXPECT_FALSE(a.throttledAllowed);
    EXPECT_EQ(a.front, (std::vector<size_t>{2, 1}));
    EXPECT_EQ(a.chosen, (std::vector<size_t>{1, 2}));
    const std::string table = formatAllPoints(a, {10, 20, 9, 12});
    EXPECT_NE(table.find("| profile | throttled |\n"), std::string::npos) << table;
    EXPECT_NE(table.find("| T      | 1.0 "), std::string::npos) << table;
    EXPECT_NE(table.find("| yes    |         | yes       |\n"), std::string::npos) << table;
    // Without throttled points the table keeps its usual columns.
    const Analysis plain = analyse({pts[1], pts[2]}, {10, 20, 9, 12}, {1.8, 14.8, 71.0},
                                   {3, 5.0}, {"A", "B", "C"});
    EXPECT_EQ(formatAllPoints(plain, {10, 20, 9, 12}).find("throttled"), std::string::npos);
}

TEST(ProfileChoice, EmptyWhenNothingIsInTheBox) {
    const std::vector<DesignPoint> pts = {pt("a", 5, 5), pt("b", 25, 15)};
    EXPECT_TRUE(chooseProfiles(pts, {10, 20, 9, 12}, {}, {3, 5.0}).empty());
}

TEST(Analysis, NamesChosenPointsAndComputesFlightTimes) {
    const std::vector<DesignPoint> pts = {pt("A", 17.24, 11.70), pt("C", 15.60, 9.57)};
    const Analysis a = analyse(pts, {10, 20, 9, 12}, {1.8, 14.8, 71.0}, {2, 5.0}, {"A", "B"});
    ASSERT_EQ(a.chosenNames.size(), 2u);
    EXPECT_EQ(a.chosenNames[1], "B");
    EXPECT_EQ(formatFlightTime(a.flightS[0]), "19:20");
    const std::string table = formatTableII(a);
    EXPECT_NE(table.find("| A       | A       |"), std::string::npos) << table;
    EXPECT_NE(table.find("19:50"), std::string::npos) << table;
}

}  // namespace
}  // namespace dse
