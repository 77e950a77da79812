#include "slam/io/kitti_sequence.h"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "image_file.h"
#include "kpn/log.h"
#include "text_table.h"

namespace slam {

namespace fs = std::filesystem;
using detail::TextTable;

namespace {

kpn::Status readCalib(const std::string& path, CameraIntrinsics& camera) {
    auto table = TextTable::read(path, TextTable::Separator::Whitespace);
    if (!table) return table.error();
    for (size_t r = 0; r < table->rows(); ++r) {
        if (table->field(r, 0) != "P0:") continue;
        if (auto st = table->expectFields(r, 13); !st) return st.error();
        double P[12];
        for (size_t c = 0; c < 12; ++c) {
            auto v = table->number(r, c + 1);
            if (!v) return v.error();
            P[c] = *v;
        }
        if (P[1] != 0.0 || P[4] != 0.0 || P[8] != 0.0 || P[9] != 0.0 || P[10] != 1.0)
            return table->error(r, "P0 is not of the form [fx 0 cx tx; 0 fy cy ty; 0 0 1 tz]");
        camera.fx = P[0];
        camera.cx = P[2];
        camera.fy = P[5];
        camera.cy = P[6];
        return kpn::Status::success();
    }
    return kpn::Error(path + ": no 'P0:' line");
}

kpn::Result<Trajectory> readPoses(const std::string& path, const std::vector<double>& stamps) {
    auto table = TextTable::read(path, TextTable::Separator::Whitespace);
    if (!table) return table.error();
    if (table->rows() < stamps.size())
        return kpn::Error(path + ": " + std::to_string(table->rows()) + " poses for " +
                          std::to_string(stamps.size()) + " frames (expected one per frame)");
    Trajectory out;
    for (size_t r = 0; r < stamps.size(); ++r) {
        if (auto st = table->expectFields(r, 12); !st) return st.error();
        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
        for (size_t c = 0; c < 12; ++c) {
            auto v = table->number(r, c);
            if (!v) return v.error();
            T(static_cast<int>(c / 4), static_cast<int>(c % 4)) = *v;
        }
        const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
        if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0)
            return table->error(r, "rotation part is not a rotation matrix");
        out.push_back({stamps[r], SE3::fromMatrix(T)});
    }
    if (table->rows() > stamps.size())
        KPN_LOG_INFO("io") << path << ": using the first " << stamps.size() << " of "
                           << table->rows() << " poses";
    return out;
}

}  // namespace

kpn::Result<std::unique_ptr<KittiSequence>> KittiSequence::open(const std::string& dir) {
    std::unique_ptr<KittiSequence> seq(new KittiSequence());
    fs::path d = fs::path(dir).lexically_normal();
    if (d.filename().empty()) d = d.parent_path();
    seq->name_ = "kitti" + d.filename().string();

    const std::string times = (d / "times.txt").string();
    auto table = TextTable::read(times, TextTable::Separator::Whitespace);
    if (!table) return table.error();
    for (size_t r = 0; r < table->rows(); ++r) {
        if (auto st = table->expectFields(r, 1); !st) return st.error();
        auto t = table->number(r, 0);
        if (!t) return t.error();
        if (!seq->stamps_.empty() && *t <= seq->stamps_.back())
            return table->error(r, "time is not after the previous row's");
        seq->stamps_.push_back(*t);
    }
    if (seq->stamps_.size() < 2) return kpn::Error(times + ": expected at least two frames");

    std::error_code ec;
    for (size_t i = 0; i < seq->stamps_.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%06zu.png", i);
        const fs::path image = d / "image_0" / name;
        if (!fs::is_regular_file(image, ec))
            return kpn::Error(image.string() + ": image file missing (" + times + " lists " +
                              std::to_string(seq->stamps_.size()) + " frames)");
        seq->files_.push_back(image.string());
    }

    if (auto st = readCalib((d / "calib.txt").string(), seq->camera_); !st) return st.error();
    const cv::Mat first = cv::imread(seq->files_[0], cv::IMREAD_GRAYSCALE);
    if (first.empty()) return kpn::Error(seq->files_[0] + ": cannot decode image");
    seq->camera_.width = first.cols;
    seq->camera_.height = first.rows;
    seq->camera_.fps =
        static_cast<double>(seq->stamps_.size() - 1) / (seq->stamps_.back() - seq->stamps_.front());
    if (auto cam = PinholeCamera::create(seq->camera_); !cam)
        return cam.error().context((d / "calib.txt").string());

    for (const fs::path& poses :
         {d.parent_path().parent_path() / "poses" / (d.filename().string() + ".txt"),
          d / "poses.txt"}) {
        if (!fs::is_regular_file(poses, ec)) continue;
        auto gt = readPoses(poses.string(), seq->stamps_);
        if (!gt) return gt.error();
        seq->groundTruth_ = std::move(*gt);
        break;
    }
    KPN_LOG_INFO("io") << seq->name_ << ": KITTI odometry, " << seq->files_.size() << " frames, "
                       << (seq->groundTruth_ ? "with" : "no") << " ground truth";
    return seq;
}

kpn::Result<cv::Mat> KittiSequence::image(size_t i) const {
    if (i >= files_.size())
        return kpn::Error(name_ + ": frame " + std::to_string(i) + " out of range (size " +
                          std::to_string(files_.size()) + ")");
    return detail::readGrayImage(files_[i], camera_.width, camera_.height);
}

}  // namespace slam
