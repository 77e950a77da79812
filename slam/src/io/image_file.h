#pragma once
// Decodes one image file as 8-bit gray and checks its size, the shared last
// step of every file-backed Sequence::image().

#include <string>

#include <opencv2/core.hpp>

#include "kpn/result.h"

namespace slam::detail {

kpn::Result<cv::Mat> readGrayImage(const std::string& path, int width, int height);

}  // namespace slam::detail
