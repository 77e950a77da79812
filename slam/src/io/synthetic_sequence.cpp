#include "slam/io/synthetic_sequence.h"

#include <charconv>
#include <cmath>

#include "split_mix.h"

namespace slam {

namespace {

constexpr int64_t kFrameNs = 50'000'000;  // 20 Hz

kpn::Error specError(const std::string& spec, const std::string& what) {
    return kpn::Error("synthetic spec '" + spec + "': " + what);
}

template <typename T>
bool parseNumber(const std::string& s, T& out) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

}  // namespace

kpn::Result<SyntheticOptions> parseSyntheticSpec(const std::string& spec) {
    SyntheticOptions o;
    const size_t q = spec.find('?');
    o.scene = spec.substr(0, q);
    if (o.scene != "room_loop" && o.scene != "room_short")
        return specError(spec,
                         "unknown scene '" + o.scene + "' (expected room_loop or room_short)");
    if (q == std::string::npos) return o;
    size_t start = q + 1;
    while (start <= spec.size()) {
        const size_t amp = std::min(spec.find('&', start), spec.size());
        const std::string item = spec.substr(start, amp - start);
        start = amp + 1;
        if (item.empty()) continue;
        const size_t eq = item.find('=');
        if (eq == std::string::npos)
            return specError(spec, "expected key=value, found '" + item + "'");
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        auto bad = [&](const std::string& expected) {
            return specError(spec,
                             "key '" + key + "': expected " + expected + ", found '" + value + "'");
        };
        if (key == "seed") {
            if (!parseNumber(value, o.seed)) return bad("an unsigned integer");
        } else if (key == "frames") {
            if (!parseNumber(value, o.frames) || o.frames < 2) return bad("an integer >= 2");
        } else if (key == "distort") {
            if (value != "0" && value != "1") return bad("0 or 1");
            o.distort = value == "1";
        } else if (key == "noise") {
            if (!parseNumber(value, o.noise) || !(o.noise >= 0 && o.noise <= 50))
                return bad("a number in [0, 50]");
        } else if (key == "light") {
            if (!parseNumber(value, o.light) || !(o.light >= 0 && o.light < 1))
                return bad("a number in [0, 1)");
        } else if (key == "blank") {
            const size_t dash = value.find('-');
            if (dash == std::string::npos || !parseNumber(value.substr(0, dash), o.blankFirst) ||
                !parseNumber(value.substr(dash + 1), o.blankLast) || o.blankFirst < 0 ||
                o.blankLast < o.blankFirst)
                return bad("a frame range A-B with 0 <= A <= B");
        } else {
            return specError(spec, "unknown key '" + key +
                                       "' (expected seed, frames, distort, noise, light or blank)");
        }
    }
    return o;
}

CameraIntrinsics SyntheticSequence::defaultCamera(bool distort) {
    CameraIntrinsics c;
    c.fx = 458.654;
    c.fy = 457.296;
    c.cx = 367.215;
    c.cy = 248.375;
    c.width = 752;
    c.height = 480;
    c.fps = 20.0;
    if (distort) c.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0};
    return c;
}

kpn::Result<std::unique_ptr<SyntheticSequence>> SyntheticSequence::create(
    const SyntheticOptions& o) {
    size_t frames = o.scene == "room_short" ? 200 : 600;
    if (o.scene != "room_loop" && o.scene != "room_short")
        return kpn::Error("synthetic scene '" + o.scene +
                          "': unknown (expected room_loop or room_short)");
    if (o.frames > 0) frames = o.frames;
    if (frames > 100000)
        return kpn::Error("synthetic scene '" + o.scene + "': at most 100000 frames");
    return std::unique_ptr<SyntheticSequence>(
        new SyntheticSequence(o, SyntheticScene::room(o.seed), SyntheticTrajectory(), frames));
}

kpn::Result<std::unique_ptr<SyntheticSequence>> SyntheticSequence::open(const std::string& spec) {
    auto o = parseSyntheticSpec(spec);
    if (!o) return o.error();
    return create(*o);
}

SyntheticSequence::SyntheticSequence(const SyntheticOptions& options, SyntheticScene scene,
                                     const SyntheticTrajectory& trajectory, size_t frames)
    : options_(options),
      name_("synthetic_" + options.scene + "_seed" + std::to_string(options.seed)),
      camera_(defaultCamera(options.distort)),
      frames_(frames),
      scene_(std::move(scene)),
      renderer_(scene_, camera_) {
    Trajectory gt;
    gt.reserve(frames_);
    for (size_t i = 0; i < frames_; ++i) {
        const double t = static_cast<double>(i) * static_cast<double>(kFrameNs) * 1e-9;
        gt.push_back({timestamp(i), trajectory.Twc(t)});
    }
    groundTruth_ = std::move(gt);
}

int64_t SyntheticSequence::timestampNs(size_t i) const {
    return kEpochNs + static_cast<int64_t>(i) * kFrameNs;
}

kpn::Result<cv::Mat> SyntheticSequence::image(size_t i) const {
    if (i >= frames_)
        return kpn::Error(name_ + ": frame " + std::to_string(i) + " out of range (size " +
                          std::to_string(frames_) + ")");
    const long k = static_cast<long>(i);
    if (k >= options_.blankFirst && k <= options_.blankLast && options_.blankFirst >= 0)
        return cv::Mat(camera_.height, camera_.width, CV_8UC1, cv::Scalar(0));
    // A slow gain wave (period 10 s) and a slower one (37 s) for the light.
    const double t = static_cast<double>(i) / camera_.fps;
    const float gain =
        1.0f + options_.light * static_cast<float>(0.6 * std::sin(2 * M_PI * t / 10.0) +
                                                   0.4 * std::sin(2 * M_PI * t / 37.0 + 1.0));
    return renderer_.render(Twc(i), gain, options_.noise, detail::mixSeed(options_.seed, i));
}

cv::Mat SyntheticSequence::depth(size_t i) const {
    return renderer_.depth(Twc(i));
}

}  // namespace slam
