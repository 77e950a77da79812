#include "slam/match/descriptor.h"

#include <gtest/gtest.h>

namespace slam {
namespace {

int naiveDistance(const uint8_t* a, const uint8_t* b) {
    int d = 0;
    for (int byte = 0; byte < 32; ++byte)
        for (int bit = 0; bit < 8; ++bit) d += ((a[byte] >> bit) & 1) != ((b[byte] >> bit) & 1);
    return d;
}

TEST(DescriptorDistance, EqualsBitwiseCount) {
    cv::RNG rng(1);
    // One spare byte in front so that rows at odd addresses are tested too.
    cv::Mat buf(200, 33, CV_8U);
    rng.fill(buf, cv::RNG::UNIFORM, 0, 256);
    for (int i = 0; i < 200; ++i) {
        for (int j = 0; j < 200; j += 7) {
            const uint8_t* a = buf.ptr<uint8_t>(i) + (i % 2);
            const uint8_t* b = buf.ptr<uint8_t>(j) + (j % 2);
            ASSERT_EQ(descriptorDistance(a, b), naiveDistance(a, b));
            ASSERT_EQ(detail::descriptorDistanceWords(a, b), naiveDistance(a, b));
        }
    }
}

TEST(DescriptorDistance, ExtremesAndMatRows) {
    cv::Mat zeros = cv::Mat::zeros(1, 32, CV_8U), ones(1, 32, CV_8U, cv::Scalar(255));
    EXPECT_EQ(descriptorDistance(zeros, ones), 256);
    EXPECT_EQ(descriptorDistance(ones, ones), 0);
    EXPECT_EQ(descriptorDistance(ones.ptr<uint8_t>(), zeros.ptr<uint8_t>()), 256);
    cv::Mat m(3, 32, CV_8U, cv::Scalar(0));
    m.at<uint8_t>(1, 31) = 0x81;  // last word, both ends of a byte
    m.at<uint8_t>(2, 0) = 0x01;
    EXPECT_EQ(descriptorDistance(m.row(0), m.row(1)), 2);
    EXPECT_EQ(descriptorDistance(m.row(1), m.row(2)), 3);
}

}  // namespace
}  // namespace slam
