#include "slam/io/orbslam_settings.h"

#include <cmath>
#include <set>

#include <yaml-cpp/yaml.h>

namespace slam {

namespace {

class Reader {
public:
    Reader(const YAML::Node& root, const std::string& path) : root_(root), path_(path) {}

    kpn::Error error(const std::string& key, const std::string& what) const {
        return kpn::Error(path_ + ": key '" + key + "': " + what);
    }

    // A number in [lo, hi]; nullopt-with-ok for an absent optional key.
    kpn::Result<std::optional<double>> number(const std::string& key, double lo, double hi,
                                              bool required) const {
        const YAML::Node n = root_[key];
        if (!n || n.IsNull()) {
            if (required) return error(key, "missing");
            return std::optional<double>();
        }
        double v = 0;
        try {
            if (!n.IsScalar()) return error(key, "expected a number");
            v = n.as<double>();
        } catch (const YAML::Exception&) {
            return error(key, "expected a number, found '" + n.Scalar() + "'");
        }
        if (!std::isfinite(v) || v < lo || v > hi)
            return error(key,
                         "expected a value in [" + fmt(lo) + ", " + fmt(hi) + "], found " + fmt(v));
        return std::optional<double>(v);
    }

    kpn::Result<int> integer(const std::string& key, int lo, int hi) const {
        auto v = number(key, lo, hi, true);
        if (!v) return v.error();
        if (**v != std::floor(**v)) return error(key, "expected an integer, found " + fmt(**v));
        return static_cast<int>(**v);
    }

private:
    static std::string fmt(double v) {
        std::string s = std::to_string(v);
        while (s.size() > 1 && s.back() == '0') s.pop_back();
        if (!s.empty() && s.back() == '.') s.pop_back();
        return s;
    }
    const YAML::Node& root_;
    const std::string& path_;
};

const std::set<std::string> kCameraKeys = {
    "Camera.fx",    "Camera.fy",     "Camera.cx",  "Camera.cy", "Camera.k1",
    "Camera.k2",    "Camera.p1",     "Camera.p2",  "Camera.k3", "Camera.fps",
    "Camera.width", "Camera.height", "Camera.RGB", "Camera.bf", "Camera.type"};
const std::set<std::string> kOrbKeys = {"ORBextractor.nFeatures", "ORBextractor.scaleFactor",
                                        "ORBextractor.nLevels", "ORBextractor.iniThFAST",
                                        "ORBextractor.minThFAST"};

}  // namespace

kpn::Result<OrbSlamSettings> readOrbSlamSettings(
    const std::string& path, const std::optional<CameraIntrinsics>& sequenceCamera) {
    // yaml-cpp, as every other YAML file here: OpenCV 4.6's FileStorage
    // loops forever on some malformed files (tests/fuzz/fuzz_dataset_files
    // found one of 88 bytes). yaml-cpp takes ORB-SLAM2's "%YAML:1.0" line as
    // a directive and ignores it, so the files are read as they are.
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        return kpn::Error(path + ": cannot open for reading");
    } catch (const YAML::Exception& e) {
        return kpn::Error(path + ": not a valid ORB-SLAM2 settings file (" + e.what() + ")");
    }
    if (!root.IsMap()) return kpn::Error(path + ": expected a map of settings");
    for (const auto& entry : root) {
        if (!entry.first.IsScalar()) return kpn::Error(path + ": expected setting names as keys");
        const std::string& key = entry.first.Scalar();
        if (key.rfind("Camera.", 0) == 0 && !kCameraKeys.count(key))
            return kpn::Error(path + ": key '" + key + "': unknown Camera setting");
        if (key.rfind("ORBextractor.", 0) == 0 && !kOrbKeys.count(key))
            return kpn::Error(path + ": key '" + key + "': unknown ORBextractor setting");
    }

    const Reader r(root, path);
    OrbSlamSettings s;
    CameraIntrinsics& c = s.camera;
    struct Field {
        const char* key;
        double* out;
        double lo, hi;
        bool required;
    };
    double width = 0, height = 0, rgb = 1;
    const Field fields[] = {
        {"Camera.fx", &c.fx, 1e-3, 1e6, true},
        {"Camera.fy", &c.fy, 1e-3, 1e6, true},
        {"Camera.cx", &c.cx, 0, 1e6, true},
        {"Camera.cy", &c.cy, 0, 1e6, true},
        {"Camera.k1", &c.distortion[0], -10, 10, true},
        {"Camera.k2", &c.distortion[1], -10, 10, true},
        {"Camera.p1", &c.distortion[2], -1, 1, true},
        {"Camera.p2", &c.distortion[3], -1, 1, true},
        {"Camera.k3", &c.distortion[4], -10, 10, false},
        {"Camera.fps", &c.fps, 0.1, 1000, true},
        {"Camera.width", &width, 1, 100000, false},
        {"Camera.height", &height, 1, 100000, false},
        {"Camera.RGB", &rgb, 0, 1, false},
    };
    for (const Field& f : fields) {
        auto v = r.number(f.key, f.lo, f.hi, f.required);
        if (!v) return v.error();
        if (*v) *f.out = **v;
    }
    if (rgb != 0 && rgb != 1) return r.error("Camera.RGB", "expected 0 or 1");
    s.rgb = rgb == 1;
    if (width != std::floor(width) || height != std::floor(height))
        return r.error(width != std::floor(width) ? "Camera.width" : "Camera.height",
                       "expected an integer");
    if (width > 0 && height > 0) {
        c.width = static_cast<int>(width);
        c.height = static_cast<int>(height);
    } else if (width > 0 || height > 0) {
        return r.error(width > 0 ? "Camera.height" : "Camera.width",
                       "missing (the other image dimension is given)");
    } else if (sequenceCamera) {
        c.width = sequenceCamera->width;
        c.height = sequenceCamera->height;
    } else {
        return r.error("Camera.width", "missing, and no sequence to take the image size from");
    }
    if (!(c.cx < c.width))
        return r.error("Camera.cx", "must lie inside the image width " + std::to_string(c.width));
    if (!(c.cy < c.height))
        return r.error("Camera.cy", "must lie inside the image height " + std::to_string(c.height));

    auto nFeatures = r.integer("ORBextractor.nFeatures", 1, 100000);
    if (!nFeatures) return nFeatures.error();
    auto scale = r.number("ORBextractor.scaleFactor", 1.001, 4.0, true);
    if (!scale) return scale.error();
    auto nLevels = r.integer("ORBextractor.nLevels", 1, 32);
    if (!nLevels) return nLevels.error();
    auto ini = r.integer("ORBextractor.iniThFAST", 1, 255);
    if (!ini) return ini.error();
    auto min = r.integer("ORBextractor.minThFAST", 1, 255);
    if (!min) return min.error();
    if (*min > *ini)
        return r.error("ORBextractor.minThFAST",
                       "must not exceed ORBextractor.iniThFAST (" + std::to_string(*ini) + ")");
    s.orb.nFeatures = *nFeatures;
    s.orb.scaleFactor = static_cast<float>(**scale);
    s.orb.nLevels = *nLevels;
    s.orb.iniThFAST = *ini;
    s.orb.minThFAST = *min;

    if (auto cam = PinholeCamera::create(c); !cam) return cam.error().context(path);
    return s;
}

}  // namespace slam
