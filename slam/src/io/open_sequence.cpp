// The factory behind slam/io/sequence.h: picks a reader from the path.
#include <filesystem>

#include "slam/io/euroc_sequence.h"
#include "slam/io/kitti_sequence.h"
#include "slam/io/sequence.h"
#include "slam/io/synthetic_sequence.h"

namespace slam {

namespace fs = std::filesystem;

kpn::Result<std::unique_ptr<Sequence>> openSequence(const std::string& path) {
    static const std::string kSynthetic = "synthetic:";
    auto up = [](auto r) -> kpn::Result<std::unique_ptr<Sequence>> {
        if (!r) return r.error();
        return std::unique_ptr<Sequence>(std::move(*r));
    };
    if (path.rfind(kSynthetic, 0) == 0)
        return up(SyntheticSequence::open(path.substr(kSynthetic.size())));
    std::error_code ec;
    const fs::path p(path);
    if (!fs::exists(p, ec)) return kpn::Error(path + ": no such file or directory");
    if (fs::exists(p / "mav0" / "cam0" / "data.csv", ec) || fs::exists(p / "cam0" / "data.csv", ec))
        return up(EurocSequence::open(path));
    if (fs::is_directory(p / "image_0", ec) && fs::exists(p / "times.txt", ec))
        return up(KittiSequence::open(path));
    return kpn::Error(path +
                      ": not a recognised sequence (expected an EuRoC/ASL folder with "
                      "mav0/cam0/data.csv, a KITTI odometry folder with image_0/ and "
                      "times.txt, or synthetic:<scene>)");
}

}  // namespace slam
