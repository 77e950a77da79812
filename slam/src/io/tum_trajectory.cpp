#include "slam/io/tum_trajectory.h"

#include <algorithm>
#include <cstdio>

#include "slam/data/durable_file.h"
#include "slam/io/asl_sensor.h"
#include "text_table.h"

namespace slam {

using detail::TextTable;

std::string formatTumTrajectory(const Trajectory& trajectory) {
    std::string out;
    out.reserve(trajectory.size() * 96);
    char line[256];
    for (const StampedPose& p : trajectory) {
        const auto& t = p.Twc.translation();
        const auto& q = p.Twc.rotation();
        const int n = std::snprintf(line, sizeof line, "%.9f %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", p.timestamp,
                                    t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
        out.append(line, static_cast<size_t>(std::clamp(n, 0, static_cast<int>(sizeof line) - 1)));
    }
    return out;
}

kpn::Status writeTumTrajectory(const std::string& path, const Trajectory& trajectory) {
    return writeFileDurably(path, formatTumTrajectory(trajectory));
}

kpn::Result<Trajectory> readTumTrajectory(const std::string& path) {
    auto table = TextTable::read(path, TextTable::Separator::Whitespace);
    if (!table) return table.error();
    Trajectory out;
    out.reserve(table->rows());
    for (size_t r = 0; r < table->rows(); ++r) {
        if (auto st = table->expectFields(r, 8); !st) return st.error();
        double v[8];
        for (size_t c = 0; c < 8; ++c) {
            auto x = table->number(r, c);
            if (!x) return x.error();
            v[c] = *x;
        }
        if (!out.empty() && v[0] <= out.back().timestamp)
            return table->error(r, "timestamp is not after the previous line's");
        const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
        if (q.norm() < 1e-6) return table->error(r, "quaternion qx qy qz qw is zero");
        out.push_back({v[0], SE3(q, Eigen::Vector3d(v[1], v[2], v[3]))});
    }
    return out;
}

kpn::Result<Trajectory> readReferenceTrajectory(const std::string& path) {
    auto table = TextTable::read(path, TextTable::Separator::Whitespace);
    if (!table) return table.error();
    if (table->rows() == 0) return kpn::Error(path + ": no poses");
    auto first = table->number(0, 0);
    if (!first) return first.error();
    if (*first > 1e12) return readAslGroundTruth(path);

    // TUM, possibly unsorted as ate.py allows; stamps must still be distinct.
    Trajectory out;
    for (size_t r = 0; r < table->rows(); ++r) {
        if (auto st = table->expectFields(r, 8); !st) return st.error();
        double v[8];
        for (size_t c = 0; c < 8; ++c) {
            auto x = table->number(r, c);
            if (!x) return x.error();
            v[c] = *x;
        }
        const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
        if (q.norm() < 1e-6) return table->error(r, "quaternion qx qy qz qw is zero");
        out.push_back({v[0], SE3(q, Eigen::Vector3d(v[1], v[2], v[3]))});
    }
    std::stable_sort(out.begin(), out.end(), [](const StampedPose& a, const StampedPose& b) {
        return a.timestamp < b.timestamp;
    });
    for (size_t i = 1; i < out.size(); ++i)
        if (out[i].timestamp == out[i - 1].timestamp)
            return kpn::Error(path + ": two poses at time " + std::to_string(out[i].timestamp));
    return out;
}

}  // namespace slam
