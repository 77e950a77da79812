#include "dse/fps_power_plot.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "dse/svg_writer.h"

namespace dse {
namespace {

size_t count(const std::string& s, const std::string& what) {
    size_t n = 0;
    for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

Analysis sample() {
    const std::vector<DesignPoint> pts = {{{"map1", {{"big", 800}}}, 7.0, 6.0},
                                          {{"map3", {{"big", 1800}}}, 17.24, 11.7},
                                          {{"map3", {{"big", 1600}}}, 15.6, 9.57}};
    return analyse(pts, {10, 20, 9, 12}, {1.8, 14.8, 71}, {3, 5.0}, {"A", "B", "C"});
}

std::string svgOfSample() {
    SvgWriter svg(kPlotWidth, kPlotHeight);
    plotFpsPower(sample(), {10, 20, 9, 12}, "test", svg);
    return svg.str();
}

TEST(SvgWriter, EscapesTextAndWrapsTheDocument) {
    SvgWriter svg(100, 50);
    svg.text(1, 2, "a<b & \"c\"");
    const std::string s = svg.str();
    EXPECT_NE(s.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos) << s;
    EXPECT_EQ(s.rfind("</svg>\n"), s.size() - 7);
    EXPECT_NE(s.find("viewBox=\"0 0 100.00 50.00\""), std::string::npos);
}

TEST(FpsPowerPlot, DrawsEveryPointTheFrontTheBoxAndTheChoice) {
    const Analysis a = sample();
    ASSERT_EQ(a.chosen.size(), 2u);
    SvgWriter svg(kPlotWidth, kPlotHeight);
    plotFpsPower(a, {10, 20, 9, 12}, "test", svg);
    const std::string s = svg.str();
    // 3 points + 2 chosen rings + legend (2 mappings + 1 ring).
    EXPECT_EQ(count(s, "<circle"), 3u + 2u + 3u);
    EXPECT_EQ(count(s, "<polyline"), 1u);
    EXPECT_NE(s.find(">A</text>"), std::string::npos);
    EXPECT_NE(s.find(">B</text>"), std::string::npos);
    EXPECT_NE(s.find("Average power (W)"), std::string::npos);
    EXPECT_NE(s.find("fill=\"#9fd89f\""), std::string::npos);  // the constraint box
}

TEST(FpsPowerPlot, DrawsThrottledPointsAsCrossesWithALegendEntry) {
    std::vector<DesignPoint> pts = {{{"map1", {{"big", 800}}}, 7.0, 6.0},
                                    {{"map3", {{"big", 2000}}}, 19.0, 11.8},
                                    {{"map3", {{"big", 1600}}}, 15.6, 9.57}};
    pts[1].throttled = true;
    const Analysis a = analyse(pts, {10, 20, 9, 12}, {1.8, 14.8, 71}, {3, 5.0}, {"A", "B", "C"});
    SvgWriter svg(kPlotWidth, kPlotHeight);
    plotFpsPower(a, {10, 20, 9, 12}, "test", svg);
    const std::string s = svg.str();
    // 2 plain points + 1 chosen ring (C; the throttled point is not chosen) + legend.
    EXPECT_EQ(count(s, "<circle"), 2u + 1u + 3u) << s;
    EXPECT_NE(s.find(">throttled (left out)</text>"), std::string::npos);
    EXPECT_EQ(svgOfSample().find("throttled"), std::string::npos);
}

TEST(FpsPowerPlot, SavesSvgAndPng) {
    const Analysis a = sample();
    const std::string svgPath = ::testing::TempDir() + "/plot.svg";
    const std::string pngPath = ::testing::TempDir() + "/plot.png";
    ASSERT_TRUE(savePlot(a, {10, 20, 9, 12}, "t", svgPath).ok());
    ASSERT_TRUE(savePlot(a, {10, 20, 9, 12}, "t", pngPath).ok());
    std::ifstream in(svgPath);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(ss.str().rfind("<?xml", 0), 0u);
    const cv::Mat png = cv::imread(pngPath);
    ASSERT_FALSE(png.empty());
    EXPECT_EQ(png.cols, 720);
    EXPECT_EQ(png.rows, 480);
    EXPECT_FALSE(savePlot(a, {10, 20, 9, 12}, "t", "/nonexistent/dir/plot.svg").ok());
}

}  // namespace
}  // namespace dse
