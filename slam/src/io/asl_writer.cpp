#include "slam/io/asl_writer.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "slam/io/asl_sensor.h"

namespace slam {

namespace fs = std::filesystem;

kpn::Status writeAslSequence(const Sequence& seq, const std::string& root, size_t first,
                             size_t count) {
    if (first >= seq.size())
        return kpn::Error(seq.name() + ": first frame " + std::to_string(first) +
                          " beyond the last (" + std::to_string(seq.size()) + " frames)");
    const size_t end = count == 0 ? seq.size() : std::min(seq.size(), first + count);
    const fs::path cam0 = fs::path(root) / "mav0" / "cam0";
    std::error_code ec;
    fs::create_directories(cam0 / "data", ec);
    if (ec) return kpn::Error((cam0 / "data").string() + ": cannot create: " + ec.message());

    if (auto st = writeAslCameraSensor((cam0 / "sensor.yaml").string(), {seq.camera(), SE3()},
                                       seq.name() + " (body frame = camera frame)");
        !st)
        return st;

    const std::string csv = (cam0 / "data.csv").string();
    std::FILE* f = std::fopen(csv.c_str(), "w");
    if (!f) return kpn::Error(csv + ": cannot open for writing");
    std::fprintf(f, "#timestamp [ns],filename\n");
    for (size_t i = first; i < end; ++i) {
        auto img = seq.image(i);
        if (!img) {
            std::fclose(f);
            return img.error();
        }
        const std::string name = std::to_string(seq.timestampNs(i)) + ".png";
        const std::string path = (cam0 / "data" / name).string();
        bool written = false;
        try {
            written = cv::imwrite(path, *img);
        } catch (const cv::Exception&) {
            written = false;
        }
        if (!written) {
            std::fclose(f);
            return kpn::Error(path + ": cannot write image");
        }
        std::fprintf(f, "%lld,%s\n", static_cast<long long>(seq.timestampNs(i)), name.c_str());
    }
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) return kpn::Error(csv + ": write error");

    const auto& gt = seq.groundTruth();
    if (!gt) return kpn::Status::success();
    // Ground truth is written at its own stamps; where those are the frames'
    // (synthetic, KITTI), the frames' exact nanoseconds are kept.
    std::vector<int64_t> stamps;
    std::vector<SE3> poses;
    const double t0 = seq.timestamp(first), t1 = seq.timestamp(end - 1);
    size_t frame = first;
    for (const StampedPose& p : *gt) {
        if (p.timestamp < t0 || p.timestamp > t1) continue;
        while (frame + 1 < end && seq.timestamp(frame) < p.timestamp) ++frame;
        const bool atFrame = seq.timestamp(frame) == p.timestamp;
        stamps.push_back(atFrame ? seq.timestampNs(frame) : std::llround(p.timestamp * 1e9));
        poses.push_back(p.Twc);
    }
    const fs::path gtDir = fs::path(root) / "mav0" / "state_groundtruth_estimate0";
    fs::create_directories(gtDir, ec);
    if (ec) return kpn::Error(gtDir.string() + ": cannot create: " + ec.message());
    return writeAslGroundTruth((gtDir / "data.csv").string(), stamps, poses);
}

}  // namespace slam
