#include "slam/io/asl_sensor.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <yaml-cpp/yaml.h>

#include "text_table.h"

namespace slam {

namespace {

kpn::Error keyError(const std::string& path, const std::string& key, const std::string& what) {
    return kpn::Error(path + ": key '" + key + "': " + what);
}

std::string scalar(const YAML::Node& n) {
    return n && n.IsScalar() ? n.Scalar() : std::string();
}

kpn::Result<std::vector<double>> numbers(const YAML::Node& root, const std::string& path,
                                         const std::string& key, size_t minCount, size_t maxCount) {
    const YAML::Node n = root[key];
    if (!n) return keyError(path, key, "missing");
    if (!n.IsSequence()) return keyError(path, key, "expected a list of numbers");
    if (n.size() < minCount || n.size() > maxCount)
        return keyError(path, key,
                        "expected " + std::to_string(minCount) +
                            (minCount == maxCount ? "" : ".." + std::to_string(maxCount)) +
                            " numbers, found " + std::to_string(n.size()));
    std::vector<double> out;
    for (const auto& e : n) {
        try {
            out.push_back(e.as<double>());
        } catch (const YAML::Exception&) {
            return keyError(path, key, "expected numbers, found '" + e.Scalar() + "'");
        }
        if (!std::isfinite(out.back())) return keyError(path, key, "expected finite numbers");
    }
    return out;
}

kpn::Result<SE3> readTBS(const YAML::Node& root, const std::string& path) {
    const YAML::Node t = root["T_BS"];
    if (!t) return keyError(path, "T_BS", "missing");
    if (!t.IsMap()) return keyError(path, "T_BS", "expected a map with rows, cols and data");
    auto data = numbers(t, path, "data", 16, 16);
    if (!data) return keyError(path, "T_BS", data.error().message);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) T(r, c) = (*data)[static_cast<size_t>(4 * r + c)];
    if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
        return keyError(path, "T_BS.data", "last row must be 0 0 0 1");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
        return keyError(path, "T_BS.data", "top-left 3x3 block is not a rotation");
    return SE3::fromMatrix(T);
}

}  // namespace

kpn::Result<AslCameraSensor> readAslCameraSensor(const std::string& path) {
    YAML::Node root;
    try {
        root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
        return kpn::Error(path + ": cannot open for reading");
    } catch (const YAML::Exception& e) {
        return kpn::Error(path + ": not valid YAML: " + e.what());
    }
    if (!root.IsMap()) return kpn::Error(path + ": expected a YAML map of sensor keys");

    AslCameraSensor s;
    if (const YAML::Node model = root["camera_model"]; model && scalar(model) != "pinhole")
        return keyError(path, "camera_model",
                        "only 'pinhole' is supported, found '" + scalar(model) + "'");
    auto k = numbers(root, path, "intrinsics", 4, 4);
    if (!k) return k.error();
    s.camera.fx = (*k)[0];
    s.camera.fy = (*k)[1];
    s.camera.cx = (*k)[2];
    s.camera.cy = (*k)[3];
    auto res = numbers(root, path, "resolution", 2, 2);
    if (!res) return res.error();
    // The bound is readOrbSlamSettings()'s for Camera.width and height.
    constexpr double kMaxSide = 100000;
    if (!((*res)[0] >= 1 && (*res)[1] >= 1 && (*res)[0] <= kMaxSide && (*res)[1] <= kMaxSide) ||
        (*res)[0] != std::floor((*res)[0]) || (*res)[1] != std::floor((*res)[1]))
        return keyError(path, "resolution", "expected two integers [width, height] in [1, 100000]");
    s.camera.width = static_cast<int>((*res)[0]);
    s.camera.height = static_cast<int>((*res)[1]);

    const YAML::Node rate = root["rate_hz"];
    if (!rate) return keyError(path, "rate_hz", "missing");
    try {
        s.camera.fps = rate.as<double>();
    } catch (const YAML::Exception&) {
        return keyError(path, "rate_hz", "expected a number");
    }
    if (!(s.camera.fps > 0) || !std::isfinite(s.camera.fps))
        return keyError(path, "rate_hz", "expected a finite rate > 0");

    if (root["distortion_coefficients"]) {
        const std::string m = scalar(root["distortion_model"]);
        if (m != "radial-tangential" && m != "radtan")
            return keyError(path, "distortion_model",
                            "only 'radial-tangential' is supported, found '" + m + "'");
        auto d = numbers(root, path, "distortion_coefficients", 4, 5);
        if (!d) return d.error();
        for (size_t i = 0; i < d->size(); ++i) s.camera.distortion[i] = (*d)[i];
    }
    auto tbs = readTBS(root, path);
    if (!tbs) return tbs.error();
    s.T_BS = *tbs;

    if (auto cam = PinholeCamera::create(s.camera); !cam) return cam.error().context(path);
    return s;
}

kpn::Status writeAslCameraSensor(const std::string& path, const AslCameraSensor& s,
                                 const std::string& comment) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return kpn::Error(path + ": cannot open for writing");
    const Eigen::Matrix4d T = s.T_BS.matrix();
    const CameraIntrinsics& c = s.camera;
    std::fprintf(f,
                 "%%YAML:1.0\n# General sensor definitions.\nsensor_type: camera\ncomment: %s\n\n",
                 comment.c_str());
    std::fprintf(
        f, "# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n  data: [");
    for (int r = 0; r < 4; ++r)
        for (int col = 0; col < 4; ++col)
            std::fprintf(f, "%.17g%s", T(r, col),
                         r == 3 && col == 3 ? "]\n" : (col == 3 ? ",\n         " : ", "));
    std::fprintf(f, "\n# Camera specific definitions.\nrate_hz: %.17g\nresolution: [%d, %d]\n",
                 c.fps, c.width, c.height);
    std::fprintf(
        f, "camera_model: pinhole\nintrinsics: [%.17g, %.17g, %.17g, %.17g] #fu, fv, cu, cv\n",
        c.fx, c.fy, c.cx, c.cy);
    std::fprintf(
        f,
        "distortion_model: radial-tangential\ndistortion_coefficients: [%.17g, %.17g, %.17g, %.17g",
        c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]);
    if (c.distortion[4] != 0.0) std::fprintf(f, ", %.17g", c.distortion[4]);
    std::fprintf(f, "]\n");
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) return kpn::Error(path + ": write error");
    return kpn::Status::success();
}

kpn::Result<Trajectory> readAslGroundTruth(const std::string& path) {
    auto table = detail::TextTable::read(path, detail::TextTable::Separator::Comma);
    if (!table) return table.error();
    Trajectory out;
    out.reserve(table->rows());
    int64_t previous = 0;
    for (size_t r = 0; r < table->rows(); ++r) {
        if (auto st = table->expectFields(r, 8, true); !st) return st.error();
        auto ns = table->integer(r, 0);
        if (!ns) return ns.error();
        if (r > 0 && *ns <= previous)
            return table->error(r, "timestamp " + std::to_string(*ns) +
                                       " is not after the previous row's " +
                                       std::to_string(previous));
        previous = *ns;
        double v[7];
        for (size_t c = 0; c < 7; ++c) {
            auto x = table->number(r, c + 1);
            if (!x) return x.error();
            v[c] = *x;
        }
        const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
        if (q.norm() < 1e-6) return table->error(r, "quaternion q_RS_wxyz is zero");
        out.push_back({nanosecondsToSeconds(*ns), SE3(q, Eigen::Vector3d(v[0], v[1], v[2]))});
    }
    if (out.empty()) return kpn::Error(path + ": no ground-truth rows");
    return out;
}

kpn::Status writeAslGroundTruth(const std::string& path, const std::vector<int64_t>& stampsNs,
                                const std::vector<SE3>& Twb) {
    if (stampsNs.size() != Twb.size())
        return kpn::Error(path + ": " + std::to_string(stampsNs.size()) + " stamps for " +
                          std::to_string(Twb.size()) + " poses");
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return kpn::Error(path + ": cannot open for writing");
    std::fprintf(f,
                 "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                 "q_RS_y [], q_RS_z []\n");
    for (size_t i = 0; i < Twb.size(); ++i) {
        const auto& p = Twb[i].translation();
        const auto& q = Twb[i].rotation();
        std::fprintf(f, "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                     static_cast<long long>(stampsNs[i]), p.x(), p.y(), p.z(), q.w(), q.x(), q.y(),
                     q.z());
    }
    const bool ok = std::ferror(f) == 0;
    if (std::fclose(f) != 0 || !ok) return kpn::Error(path + ": write error");
    return kpn::Status::success();
}

}  // namespace slam
