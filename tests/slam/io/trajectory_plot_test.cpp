#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "io_test_util.h"
#include "slam/io/trajectory_plot.h"

namespace slam {
namespace {

int countColour(const cv::Mat& img, const cv::Vec3b& c, int tol) {
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x) {
            const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            if (std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol &&
                std::abs(p[2] - c[2]) <= tol)
                ++n;
        }
    return n;
}

TEST(TrajectoryPlot, DrawsBothTrajectoriesTopDown) {
    std::vector<Eigen::Vector3d> gt, est;
    for (int i = 0; i < 200; ++i) {
        const double a = 0.0314 * i;
        gt.emplace_back(5 * std::cos(a), 3 * std::sin(a), 1.0 + 0.01 * std::sin(5 * a));
        est.emplace_back(5.2 * std::cos(a), 3.1 * std::sin(a), 1.0);
    }
    TrajectoryPlotOptions o;
    o.title = "test";
    const cv::Mat img = drawTrajectoryPlot(gt, est, o);
    ASSERT_EQ(img.type(), CV_8UC3);
    EXPECT_EQ(img.cols, 900);
    EXPECT_EQ(img.rows, 800);
    EXPECT_GT(countColour(img, {30, 30, 220}, 20), 500);  // estimate
    EXPECT_GT(countColour(img, {60, 60, 60}, 15), 500);   // ground truth
    // Top-down x-y: the 10 m x 6 m ellipse is wider than tall.
    int minX = img.cols, maxX = 0, minY = img.rows, maxY = 0;
    for (int y = 50; y < img.rows - 60; ++y)  // inside the frame, below the legend
        for (int x = 0; x < img.cols; ++x) {
            const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            if (p[2] > 180 && p[0] < 80 && p[1] < 80) {
                minX = std::min(minX, x), maxX = std::max(maxX, x);
                minY = std::min(minY, y), maxY = std::max(maxY, y);
            }
        }
    ASSERT_GT(maxX, minX);
    EXPECT_NEAR(static_cast<double>(maxX - minX) / (maxY - minY), 5.2 / 3.1, 0.1);

    test::TempDir d;
    ASSERT_TRUE(writeTrajectoryPlot(d / "plot.png", gt, est, o).ok());
    const cv::Mat back = cv::imread(d / "plot.png");
    EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
    EXPECT_FALSE(writeTrajectoryPlot(d / "empty.png", {}, {}).ok());
    EXPECT_FALSE(writeTrajectoryPlot(d / "no/such/dir/plot.png", gt, est).ok());
}

}  // namespace
}  // namespace slam
