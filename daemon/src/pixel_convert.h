#pragma once
// Conversions from the camera formats slamd accepts to 8-bit gray. Each takes
// the driver's buffer as it is (bytesperline may exceed width) and returns a
// new CV_8UC1 image that owns its pixels, so the driver buffer can be queued
// again at once. Reentrant.

#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slamd {

kpn::Result<cv::Mat> grayFromGrey(const uint8_t* data, std::size_t bytes, int width, int height, int stride);
// YUYV 4:2:2: the luma is every other byte.
kpn::Result<cv::Mat> grayFromYuyv(const uint8_t* data, std::size_t bytes, int width, int height, int stride);
// MJPEG: one JPEG per buffer, decoded straight to gray; the size must match.
kpn::Result<cv::Mat> grayFromMjpeg(const uint8_t* data, std::size_t bytes, int width, int height);

}  // namespace slamd
