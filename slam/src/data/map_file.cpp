#include "slam/data/map_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <type_traits>
#include <vector>

#include "fnv1a.h"
#include "slam/data/durable_file.h"
#include "slam/feature/pyramid_geometry.h"

namespace slam {
namespace {

constexpr char kMagic[8] = {'K', 'P', 'N', 'S', 'M', 'A', 'P', '\0'};
// One feature of a keyframe: x, y, angle, size, response (float), octave
// (int32) and its 32-byte descriptor.
constexpr size_t kFeatureRecordBytes = 5 * sizeof(float) + sizeof(int32_t) + 32;

constexpr uint64_t kVersion1Basis = 1469598103934665603ull;
// The first version whose keypoints lie where their level's pixels do.
constexpr uint32_t kPixelCentreVersion = 3;

// A keyframe's features from a file before kPixelCentreVersion: a feature
// found at pixel x of level l was stored (undistorted) from x * scale^l;
// it moves to pyramidLevelToImage(x). Level 0 stays. The move is made on the
// distorted image, where the pyramid was, and carried over as the
// difference of two undistortions, so that the undistortion's round-trip
// error does not move a feature.
void moveToPixelCentres(std::vector<cv::KeyPoint>& keysUn, const PinholeCamera& camera, const ScaleLevels& levels) {
    std::vector<size_t> which;
    std::vector<cv::Point2f> un;
    for (size_t i = 0; i < keysUn.size(); ++i)
        if (keysUn[i].octave > 0) {
            which.push_back(i);
            un.push_back(keysUn[i].pt);
        }
    if (which.empty()) return;
    const int w = camera.width(), h = camera.height();
    std::vector<cv::Size> extent;  // per level, as the pyramid sized it
    for (const float inv : levels.invScale) extent.emplace_back(pyramidLevelExtent(w, inv), pyramidLevelExtent(h, inv));
    const std::vector<cv::Point2f> raw = camera.distortPoints(un);
    std::vector<cv::Point2f> moved(raw.size());
    for (size_t k = 0; k < raw.size(); ++k) {
        const auto l = static_cast<size_t>(keysUn[which[k]].octave);
        const float inv = levels.invScale[l];
        moved[k] = {pyramidLevelToImage(raw[k].x * inv, w, extent[l].width),
                    pyramidLevelToImage(raw[k].y * inv, h, extent[l].height)};
    }
    const std::vector<cv::Point2f> from = camera.undistortPoints(raw), to = camera.undistortPoints(moved);
    for (size_t k = 0; k < which.size(); ++k) keysUn[which[k]].pt += to[k] - from[k];
}

// Appends to a buffer it borrows (std::string), or only counts the bytes
// (ByteCount): the one encoding serves both, so the size can never disagree
// with what is written.
struct ByteCount {
    size_t n = 0;
    void append(const char*, size_t k) { n += k; }
    size_t hole(size_t k) {
        n += k;
        return 0;
    }
    void patch(size_t, const char*, size_t) {}
};

// Writes into a buffer from its start, growing it only when it is too
// small (a buffer sized beforehand is written in place, never filled with
// zeros first), and leaves holes to be written later; finish() cuts it to
// what was written.
class BufferOut {
public:
    BufferOut(std::string& s, size_t at) : s_(s), pos_(at) {}
    void append(const char* p, size_t k) {
        reserve(k);
        std::memcpy(s_.data() + pos_, p, k);
        pos_ += k;
    }
    size_t hole(size_t k) {
        reserve(k);
        const size_t at = pos_;
        pos_ += k;
        return at;
    }
    void patch(size_t at, const char* p, size_t k) { std::memcpy(s_.data() + at, p, k); }
    void finish() { s_.resize(pos_); }

private:
    void reserve(size_t k) {
        if (pos_ + k > s_.size()) s_.resize(std::max(2 * s_.size(), pos_ + k));
    }
    std::string& s_;
    size_t pos_;
};

template <typename Out>
class Writer {
public:
    explicit Writer(Out& out) : out_(out) {}
    template <typename T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
    }
    void bytes(const void* p, size_t n) { out_.append(static_cast<const char*>(p), n); }
    size_t hole(size_t n) { return out_.hole(n); }
    // Writes `v` at `offset`, in a hole left for it.
    template <typename T>
    void patch(size_t offset, const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        out_.patch(offset, reinterpret_cast<const char*>(&v), sizeof(T));
    }
    void pose(const SE3& T) {
        const auto& q = T.rotation();
        for (double v : {q.w(), q.x(), q.y(), q.z()}) put(v);
        for (int i = 0; i < 3; ++i) put(T.translation()[i]);
    }

private:
    Out& out_;
};

class Reader {
public:
    explicit Reader(std::string_view buf) : buf_(buf) {}
    template <typename T>
    bool get(T& v) {
        if (pos_ + sizeof(T) > buf_.size()) return false;
        std::memcpy(&v, buf_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return true;
    }
    bool bytes(void* p, size_t n) {
        if (pos_ + n > buf_.size()) return false;
        std::memcpy(p, buf_.data() + pos_, n);
        pos_ += n;
        return true;
    }
    // False when truncated; `valid` false when the numbers are no rigid
    // transformation (not finite, or the quaternion not of unit length).
    bool pose(SE3& T, bool& valid) {
        double q[4], t[3];
        for (double& v : q)
            if (!get(v)) return false;
        for (double& v : t)
            if (!get(v)) return false;
        valid = true;
        for (double v : q) valid = valid && std::isfinite(v);
        for (double v : t) valid = valid && std::isfinite(v);
        const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
        valid = valid && std::abs(norm2 - 1.0) <= 1e-6;
        if (valid) T = SE3(Eigen::Quaterniond(q[0], q[1], q[2], q[3]), Eigen::Vector3d(t[0], t[1], t[2]));
        return true;
    }
    size_t pos() const { return pos_; }

private:
    std::string_view buf_;
    size_t pos_ = 0;
};

}  // namespace

uint64_t mapFileChecksum(std::string_view payload, uint32_t version) {
    detail::Fnv1a64 h(version == 1 ? kVersion1Basis : detail::Fnv1a64::kBasis);
    h.update(reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
    return h.value();
}

std::string encodeMap(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels,
                      uint64_t vocabularyId) {
    std::string bytes;
    bytes.resize(encodedMapSize(map, camera));
    encodeMapPayload(map, camera, levels, vocabularyId, bytes);
    sealMap(bytes);
    return bytes;
}

void sealMap(std::string& payload) {
    const uint64_t sum = mapFileChecksum(payload, kMapFileVersion);
    payload.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
}

namespace {

template <typename Out>
void putFeatures(Writer<Out>& w, const std::vector<cv::KeyPoint>& keys, const cv::Mat& descriptors) {
    for (const auto& kp : keys) {
        w.put(kp.pt.x);
        w.put(kp.pt.y);
        w.put(kp.angle);
        w.put(kp.size);
        w.put(kp.response);
        w.put(static_cast<int32_t>(kp.octave));
    }
    for (int i = 0; i < static_cast<int>(keys.size()); ++i) w.bytes(descriptors.ptr<uint8_t>(i), 32);
}

// `features(w, kf)` writes the keyframe's features or leaves room for them.
template <typename Out, typename Features>
void encode(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels, uint64_t vocabularyId, Out& out,
            Features&& features) {
    Writer<Out> w(out);
    w.bytes(kMagic, sizeof(kMagic));
    w.put(kMapFileVersion);
    w.put(vocabularyId);
    const auto& in = camera.intrinsics();
    for (double v : {in.fx, in.fy, in.cx, in.cy}) w.put(v);
    w.put(static_cast<int32_t>(in.width));
    w.put(static_cast<int32_t>(in.height));
    for (double d : in.distortion) w.put(d);
    w.put(static_cast<int32_t>(levels.levels));
    w.put(levels.scaleFactor);
    w.put(map.peekNextKeyFrameId());
    w.put(map.peekNextMapPointId());

    // Keyframes culled but not purged yet stay out, as bad points do:
    // loading would bring them back to life.
    // Counts are written where they belong once known: the map is walked
    // once (a walk over a flight's points is most of the time it is held).
    const size_t keyFrameCountAt = w.hole(sizeof(uint64_t));
    uint64_t goodKeyFrames = 0;
    for (const auto& [id, kf] : map.keyframes()) {
        if (kf->isBad()) continue;
        ++goodKeyFrames;
        w.put(kf->id());
        w.put(kf->frameId());
        w.put(kf->timestamp());
        w.pose(kf->pose());
        w.put(static_cast<int64_t>(kf->parent() && !kf->parent()->isBad() ? static_cast<int64_t>(kf->parent()->id()) : -1));
        w.put(static_cast<uint32_t>(kf->loopEdges().size()));
        for (const auto& [lid, l] : kf->loopEdges()) w.put(lid);
        w.put(static_cast<uint32_t>(kf->numFeatures()));
        features(w, *kf);
    }
    w.patch(keyFrameCountAt, goodKeyFrames);
    const size_t pointCountAt = w.hole(sizeof(uint64_t));
    uint64_t goodPoints = 0;
    for (const auto& [id, mp] : map.mapPoints()) {
        if (mp->isBad()) continue;
        ++goodPoints;
        w.put(mp->id());
        for (int i = 0; i < 3; ++i) w.put(mp->position()[i]);
        w.put(static_cast<int64_t>(mp->referenceKeyFrame() ? static_cast<int64_t>(mp->referenceKeyFrame()->id()) : -1));
        w.put(mp->firstKeyFrameId());
        w.put(static_cast<int32_t>(mp->visible()));
        w.put(static_cast<int32_t>(mp->found()));
        w.put(static_cast<uint32_t>(mp->observations().size()));
        if constexpr (std::is_same_v<Out, ByteCount>) {
            w.hole(mp->observations().size() * (sizeof(uint64_t) + sizeof(int32_t)));  // no walk to count
        } else {
            for (const auto& [kid, o] : mp->observations()) {
                w.put(kid);
                w.put(static_cast<int32_t>(o.index));
            }
        }
    }
    w.patch(pointCountAt, goodPoints);
}

}  // namespace

size_t encodedMapSize(const Map& map, const PinholeCamera& camera) {
    ByteCount count;
    // The levels only give values, never sizes.
    encode(map, camera, ScaleLevels{}, 0, count, [](Writer<ByteCount>& w, const KeyFrame& kf) {
        w.hole(static_cast<size_t>(kf.numFeatures()) * kFeatureRecordBytes);
    });
    return count.n + sizeof(uint64_t);  // and the checksum
}

void encodeMapPayload(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels,
                      uint64_t vocabularyId, std::string& out) {
    BufferOut buffer(out, 0);
    encode(map, camera, levels, vocabularyId, buffer, [](Writer<BufferOut>& w, const KeyFrame& kf) {
        putFeatures(w, kf.keysUn(), kf.descriptors());
    });
    buffer.finish();
}

DeferredFeatures encodeMapPayloadDeferred(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels,
                                          uint64_t vocabularyId, std::string& out) {
    DeferredFeatures later;
    later.parts.reserve(map.numKeyFrames());
    BufferOut buffer(out, 0);
    encode(map, camera, levels, vocabularyId, buffer, [&](Writer<BufferOut>& w, const KeyFrame& kf) {
        const size_t at = w.hole(static_cast<size_t>(kf.numFeatures()) * kFeatureRecordBytes);
        later.parts.push_back({at, kf.sharedKeysUn(), kf.descriptors()});
    });
    buffer.finish();
    return later;
}

void fillMapFeatures(const DeferredFeatures& features, std::string& payload) {
    for (const DeferredFeatures::Part& p : features.parts) {
        BufferOut at(payload, p.offset);
        Writer<BufferOut> w(at);
        putFeatures(w, *p.keysUn, p.descriptors);
    }
}

kpn::Status saveMap(const std::string& path, const Map& map, const PinholeCamera& camera,
                    const ScaleLevels& levels, uint64_t vocabularyId) {
    return writeFileDurably(path, encodeMap(map, camera, levels, vocabularyId));
}

kpn::Result<MapFileInfo> loadMap(const std::string& path, Map& map, const PinholeCamera& camera,
                                 const ScaleLevels& levels, uint64_t expectedVocabularyId) {
    // One look at what the path is: a folder opens as a stream on Linux and
    // fails only when read; a regular file's size sizes the buffer.
    std::error_code ec;
    const auto kind = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(kind)) return kpn::Error(path + ": is a folder, not a map file");
    std::ifstream f(path, std::ios::binary);
    if (!f) return kpn::Error(path + ": cannot open map file");
    // Read at once into a buffer of the file's size: grown as it was read,
    // a large map's buffer was reallocated up to twice its size, the old
    // one still held while copied.
    std::string buf;
    const bool regular = std::filesystem::is_regular_file(kind);
    const std::uintmax_t size = regular ? std::filesystem::file_size(path, ec) : 0;
    if (regular && !ec) {
        buf.resize(static_cast<size_t>(size));
        if (!f.read(buf.data(), static_cast<std::streamsize>(size)))
            return kpn::Error(path + ": read failed (" + std::to_string(f.gcount()) + " of " +
                              std::to_string(size) + " bytes)");
    } else try {  // not a regular file (a pipe): as it comes
        buf.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
        if (f.bad()) return kpn::Error(path + ": read failed");
    } catch (const std::exception& e) {  // libstdc++'s stream buffer throws on a read error
        return kpn::Error(path + ": read failed: " + e.what());
    }
    return parseMap(buf, path, map, camera, levels, expectedVocabularyId);
}

kpn::Result<MapFileInfo> parseMap(const std::string& buf, const std::string& name, Map& map,
                                  const PinholeCamera& camera, const ScaleLevels& levels,
                                  uint64_t expectedVocabularyId) {
    auto bad = [&](const std::string& what) { return kpn::Error(name + ": " + what); };
    if (buf.size() < sizeof(kMagic) + 4 + 8) return bad("not a kpnslam map file (too short)");
    if (std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0) return bad("not a kpnslam map file (bad magic)");
    // The version first: a newer format's checksum may be another.
    uint32_t version = 0;
    std::memcpy(&version, buf.data() + sizeof(kMagic), sizeof(version));
    if (version < 1 || version > kMapFileVersion)
        return bad("unsupported map file version " + std::to_string(version) + " (this build reads 1 to " +
                   std::to_string(kMapFileVersion) + ")");
    uint64_t stored = 0;
    std::memcpy(&stored, buf.data() + buf.size() - 8, 8);
    // Read in place: a copy would double what a large map's load needs.
    const std::string_view payload(buf.data(), buf.size() - 8);
    if (mapFileChecksum(payload, version) != stored) return bad("checksum mismatch (file truncated or corrupt)");
    if (!map.keyframes().empty() || !map.mapPoints().empty()) return bad("refusing to load into a non-empty map");

    Reader r(payload);
    char magic[8];
    r.bytes(magic, 8);
    MapFileInfo info;
    const auto truncated = [&] { return bad("truncated at byte " + std::to_string(r.pos())); };
    if (!r.get(info.version)) return truncated();  // checked above
    if (!r.get(info.vocabularyId)) return truncated();
    if (expectedVocabularyId != 0 && info.vocabularyId != expectedVocabularyId)
        return bad("built with another vocabulary (id " + std::to_string(info.vocabularyId) + ", loaded vocabulary " +
                   std::to_string(expectedVocabularyId) + ")");
    CameraIntrinsics& c = info.camera;
    int32_t w = 0, h = 0, nl = 0;
    if (!r.get(c.fx) || !r.get(c.fy) || !r.get(c.cx) || !r.get(c.cy) || !r.get(w) || !r.get(h)) return truncated();
    c.width = w;
    c.height = h;
    for (double& d : c.distortion)
        if (!r.get(d)) return truncated();
    if (!r.get(nl) || !r.get(info.scaleFactor)) return truncated();
    info.levels = nl;
    const auto& cur = camera.intrinsics();
    auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(a)); };
    if (!close(c.fx, cur.fx) || !close(c.fy, cur.fy) || !close(c.cx, cur.cx) || !close(c.cy, cur.cy) ||
        c.width != cur.width || c.height != cur.height)
        return bad("made with another camera calibration (fx " + std::to_string(c.fx) + ", " + std::to_string(c.width) +
                   "x" + std::to_string(c.height) + ")");
    for (size_t i = 0; i < c.distortion.size(); ++i)
        if (!(std::abs(c.distortion[i] - cur.distortion[i]) <= 1e-9))
            return bad("made with another camera calibration (distortion coefficient " + std::to_string(i) + " " +
                       std::to_string(c.distortion[i]) + ", the camera's " + std::to_string(cur.distortion[i]) + ")");
    if (nl != levels.levels || !(std::abs(info.scaleFactor - levels.scaleFactor) <= 1e-6f))
        return bad("made with other ORB pyramid settings (" + std::to_string(nl) + " levels)");
    uint64_t nextKf = 0, nextMp = 0, nkf = 0;
    if (!r.get(nextKf) || !r.get(nextMp) || !r.get(nkf)) return truncated();

    // Built aside and handed over only when the whole file is consistent:
    // a refused file leaves `map` as it was.
    Map loaded;
    std::map<uint64_t, int64_t> parents;
    std::map<uint64_t, std::vector<uint64_t>> loops;
    for (uint64_t k = 0; k < nkf; ++k) {
        KeyFrameData d;
        int64_t parent = -1;
        uint32_t nloop = 0, n = 0;
        bool poseValid = false;
        if (!r.get(d.id) || !r.get(d.frameId) || !r.get(d.timestamp) || !r.pose(d.Tcw, poseValid) ||
            !r.get(parent) || !r.get(nloop))
            return truncated();
        const std::string kfName = "keyframe " + std::to_string(d.id);
        if (loaded.keyframes().count(d.id)) return bad(kfName + " appears twice");
        if (d.id >= nextKf)
            return bad(kfName + ": id not below the file's next keyframe id " + std::to_string(nextKf));
        if (!std::isfinite(d.timestamp)) return bad(kfName + ": timestamp is not a finite number");
        if (!poseValid) return bad(kfName + ": pose is not a finite rigid transformation");
        for (uint32_t i = 0; i < nloop; ++i) {
            uint64_t l = 0;
            if (!r.get(l)) return truncated();
            loops[d.id].push_back(l);
        }
        if (!r.get(n)) return truncated();
        if (static_cast<uint64_t>(n) * kFeatureRecordBytes > payload.size() - r.pos()) return truncated();
        d.keysUn.resize(n);
        for (uint32_t i = 0; i < n; ++i) {
            cv::KeyPoint& kp = d.keysUn[i];
            int32_t oct = 0;
            if (!r.get(kp.pt.x) || !r.get(kp.pt.y) || !r.get(kp.angle) || !r.get(kp.size) || !r.get(kp.response) ||
                !r.get(oct))
                return truncated();
            const auto feature = [&](const std::string& what) {
                return bad(kfName + " feature " + std::to_string(i) + ": " + what);
            };
            if (oct < 0 || oct >= levels.levels) return feature("bad pyramid level " + std::to_string(oct));
            if (!std::isfinite(kp.pt.x) || !std::isfinite(kp.pt.y) || !std::isfinite(kp.size) ||
                !std::isfinite(kp.response))
                return feature("position, size or response is not a finite number");
            if (!(kp.angle >= 0.f && kp.angle <= 360.f))
                return feature("orientation " + std::to_string(kp.angle) + " outside [0, 360] degrees");
            kp.octave = oct;
        }
        if (info.version < kPixelCentreVersion) {
            moveToPixelCentres(d.keysUn, camera, levels);
            // A finite position far outside the image can overflow on the way.
            for (uint32_t i = 0; i < n; ++i)
                if (!std::isfinite(d.keysUn[i].pt.x) || !std::isfinite(d.keysUn[i].pt.y))
                    return bad(kfName + " feature " + std::to_string(i) +
                               ": position is not finite once moved to where its level's pixels lie (version " +
                               std::to_string(info.version) + " file)");
        }
        d.descriptors = cv::Mat(static_cast<int>(n), 32, CV_8U);
        if (n && !r.bytes(d.descriptors.data, static_cast<size_t>(n) * 32)) return truncated();
        parents[d.id] = parent;
        loaded.addKeyFrame(std::make_shared<KeyFrame>(d, camera, levels));
    }
    uint64_t nmp = 0;
    if (!r.get(nmp)) return truncated();
    const auto& kfs = loaded.keyframes();
    for (uint64_t k = 0; k < nmp; ++k) {
        uint64_t id = 0, first = 0;
        double p[3];
        int64_t ref = -1;
        int32_t visible = 0, found = 0;
        uint32_t nobs = 0;
        if (!r.get(id) || !r.get(p[0]) || !r.get(p[1]) || !r.get(p[2]) || !r.get(ref) || !r.get(first) ||
            !r.get(visible) || !r.get(found) || !r.get(nobs))
            return truncated();
        const std::string mpName = "map point " + std::to_string(id);
        if (loaded.mapPoints().count(id)) return bad(mpName + " appears twice");
        if (id >= nextMp)
            return bad(mpName + ": id not below the file's next map point id " + std::to_string(nextMp));
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            return bad(mpName + ": position is not finite");
        if (visible < 0 || found < 0)
            return bad(mpName + ": negative visible or found count (" + std::to_string(visible) + ", " +
                       std::to_string(found) + ")");
        if (nobs == 0) return bad(mpName + ": no observation");
        std::vector<std::pair<KeyFramePtr, int>> seen;
        for (uint32_t i = 0; i < nobs; ++i) {
            uint64_t kid = 0;
            int32_t idx = 0;
            if (!r.get(kid) || !r.get(idx)) return truncated();
            auto it = kfs.find(kid);
            if (it == kfs.end() || idx < 0 || idx >= it->second->numFeatures())
                return bad(mpName + ": observation of unknown keyframe " + std::to_string(kid) + " feature " +
                           std::to_string(idx));
            const KeyFramePtr& kf = it->second;
            for (const auto& [okf, oidx] : seen)
                if (okf == kf) return bad(mpName + ": observed twice by keyframe " + std::to_string(kid));
            if (const MapPointPtr& other = kf->mapPoint(idx))
                return bad(mpName + ": keyframe " + std::to_string(kid) + " feature " + std::to_string(idx) +
                           " already belongs to map point " + std::to_string(other->id()));
            seen.emplace_back(kf, idx);
        }
        // A reference keyframe culled before the save (or one that does not
        // observe the point) falls back to the oldest observing keyframe, as
        // when a reference is erased at run time.
        KeyFramePtr reference;
        for (const auto& [kf, idx] : seen)
            if (ref >= 0 && kf->id() == static_cast<uint64_t>(ref)) reference = kf;
        if (!reference)
            for (const auto& [kf, idx] : seen)
                if (!reference || kf->id() < reference->id()) reference = kf;
        auto mp = std::make_shared<MapPoint>(id, Eigen::Vector3d(p[0], p[1], p[2]), reference);
        mp->restore(visible, found, first);
        for (const auto& [kf, idx] : seen) {
            mp->addObservation(kf, idx);
            kf->setMapPoint(idx, mp);
        }
        loaded.addMapPoint(mp);
    }
    if (r.pos() != payload.size()) return bad("unexpected data after the map points");
    // The oldest keyframe is the map's origin and the root of its spanning
    // tree: a parent saved for it is dropped (builds before the origin was
    // marked gave the first keyframe of a map re-initialised after a
    // rejected initial map a parent, its partner, and so a cycle of two).
    if (!kfs.empty()) parents[kfs.begin()->first] = -1;
    // The spanning tree must be a forest: every chain of parents ends (a
    // parent culled before the save makes its child a root).
    std::map<uint64_t, int> state;  // 1: on the chain being walked, 2: known to end
    for (const auto& [start, p0] : parents) {
        std::vector<uint64_t> chain;
        uint64_t at = start;
        while (true) {
            int& st = state[at];
            if (st == 2) break;
            if (st == 1) return bad("keyframe " + std::to_string(start) + ": its chain of parents loops");
            st = 1;
            chain.push_back(at);
            const int64_t up = parents[at];
            if (up < 0 || !kfs.count(static_cast<uint64_t>(up))) break;
            at = static_cast<uint64_t>(up);
        }
        for (uint64_t done : chain) state[done] = 2;
    }
    for (const auto& [id, mp] : loaded.mapPoints()) {
        mp->computeDistinctiveDescriptor();
        mp->updateNormalAndDepth(levels);
    }
    // The oldest keyframe is the origin (never culled, so the one the map
    // began with), before the covisibility graph would give it a parent.
    if (!kfs.empty()) loaded.setFirstKeyFrame(kfs.begin()->second);
    for (const auto& [id, kf] : kfs) {
        kf->updateConnections();
        const int64_t p = parents[id];
        auto it = p >= 0 ? kfs.find(static_cast<uint64_t>(p)) : kfs.end();
        kf->changeParent(it == kfs.end() ? nullptr : it->second);
        for (uint64_t l : loops[id]) {
            auto lt = kfs.find(l);
            if (lt != kfs.end() && l != id) kf->addLoopEdge(lt->second);
        }
    }
    loaded.setNextIds(nextKf, nextMp);
    map.swap(loaded);
    info.keyframes = map.numKeyFrames();
    info.points = map.numMapPoints();
    return info;
}

}  // namespace slam
