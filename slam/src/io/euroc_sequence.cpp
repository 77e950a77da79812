#include "slam/io/euroc_sequence.h"

#include <filesystem>

#include "image_file.h"
#include "kpn/log.h"
#include "slam/io/asl_sensor.h"
#include "text_table.h"

namespace slam {

namespace fs = std::filesystem;

kpn::Result<std::unique_ptr<EurocSequence>> EurocSequence::open(const std::string& root) {
    std::error_code ec;
    fs::path mav0 = fs::path(root) / "mav0";
    if (!fs::is_directory(mav0, ec) && fs::is_directory(fs::path(root) / "cam0", ec)) mav0 = root;
    const fs::path cam0 = mav0 / "cam0";
    const std::string csv = (cam0 / "data.csv").string();

    std::unique_ptr<EurocSequence> seq(new EurocSequence());
    fs::path named = fs::path(root).lexically_normal();
    if (named.filename().empty()) named = named.parent_path();
    if (named.filename() == "mav0") named = named.parent_path();
    seq->name_ = named.filename().string();

    auto sensor = readAslCameraSensor((cam0 / "sensor.yaml").string());
    if (!sensor) return sensor.error();
    seq->camera_ = sensor->camera;
    seq->T_BS_ = sensor->T_BS;

    auto table = detail::TextTable::read(csv, detail::TextTable::Separator::Comma);
    if (!table) return table.error();
    for (size_t r = 0; r < table->rows(); ++r) {
        if (auto st = table->expectFields(r, 2); !st) return st.error();
        auto ns = table->integer(r, 0);
        if (!ns) return ns.error();
        if (!seq->stampsNs_.empty() && *ns <= seq->stampsNs_.back())
            return table->error(r, "timestamp " + std::to_string(*ns) +
                                       " is not after the previous row's " +
                                       std::to_string(seq->stampsNs_.back()));
        const std::string& file = table->field(r, 1);
        if (file.empty()) return table->error(r, "empty file name");
        const fs::path image = cam0 / "data" / file;
        if (!fs::is_regular_file(image, ec))
            return table->error(r, "image file missing: " + image.string());
        seq->stampsNs_.push_back(*ns);
        seq->files_.push_back(image.string());
    }
    if (seq->files_.empty()) return kpn::Error(csv + ": no image rows");

    const fs::path gt = mav0 / "state_groundtruth_estimate0" / "data.csv";
    if (fs::exists(gt, ec)) {
        auto body = readAslGroundTruth(gt.string());
        if (!body) return body.error();
        for (StampedPose& p : *body) p.Twc = p.Twc * seq->T_BS_;
        seq->groundTruth_ = std::move(*body);
    }
    KPN_LOG_INFO("io") << seq->name_ << ": EuRoC/ASL, " << seq->files_.size() << " frames, "
                       << (seq->groundTruth_ ? std::to_string(seq->groundTruth_->size()) : "no")
                       << " ground-truth poses";
    return seq;
}

kpn::Result<cv::Mat> EurocSequence::image(size_t i) const {
    if (i >= files_.size())
        return kpn::Error(name_ + ": frame " + std::to_string(i) + " out of range (size " +
                          std::to_string(files_.size()) + ")");
    return detail::readGrayImage(files_[i], camera_.width, camera_.height);
}

}  // namespace slam
