#pragma once
// Map persistence: the whole map (keyframes with their features and poses,
// map points with their observations, the spanning tree and loop edges, the
// id counters) in a versioned binary file with a checksum, plus the identity
// of the vocabulary it was built with. Covisibility is derived from the
// observations on load, not stored.
//
// saveMap() never destroys a previous file: it writes <path>.tmp, fsyncs it,
// renames it over <path> and fsyncs the folder (writeFileDurably). Errors name the file and what
// was wrong (truncated, bad magic, unsupported version, checksum mismatch,
// camera or vocabulary mismatch).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "kpn/result.h"
#include "slam/camera/pinhole_camera.h"
#include "slam/data/map.h"

namespace slam {

struct MapFileInfo {
    uint32_t version = 0;
    uint64_t vocabularyId = 0;  // 0: built without a vocabulary
    CameraIntrinsics camera;
    int levels = 0;
    float scaleFactor = 0;
    size_t keyframes = 0, points = 0;
};

// Written: 3. Read: 1 to 3. Version 1 differs from 2 only in the checksum
// (below). Versions 1 and 2 hold keypoints of pyramid level l > 0 where
// ORB-SLAM2 places them, at the level pixel times scaleFactor^l; loading
// moves them to where the level's pixels lie in the image
// (pyramidLevelToImage, slam/feature/pyramid_geometry.h), as the extractor
// places features since version 3, so that an old map's keyframes and new
// frames agree on where a feature is.
constexpr uint32_t kMapFileVersion = 3;

// The file's last 8 bytes: FNV-1a 64 of every byte before them. Version 1
// files were summed from a mistyped offset basis (the standard one with its
// last decimal digit dropped), version 2 from the standard one. For tools
// that write or patch map files (the fuzz target).
uint64_t mapFileChecksum(std::string_view payload, uint32_t version);

kpn::Status saveMap(const std::string& path, const Map& map, const PinholeCamera& camera,
                    const ScaleLevels& levels, uint64_t vocabularyId);
// The bytes saveMap() writes.
std::string encodeMap(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels,
                      uint64_t vocabularyId);
// encodeMap() in parts, for a running system that holds the map still with
// a lock for as short a time as it can: the size of encodeMap()'s result
// (to allocate and fault in its buffer before the encoding, outside the
// lock: a fresh 13 MB buffer took 35 ms to fault in here); the payload,
// which needs the map held still, written into `out` (cleared first; a
// buffer too small grows); and the checksum, appended to the payload by
// sealMap(), which needs the map no more.
size_t encodedMapSize(const Map& map, const PinholeCamera& camera);
void encodeMapPayload(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels,
                      uint64_t vocabularyId, std::string& out);
void sealMap(std::string& payload);

// The keyframes' features (keypoints and descriptors, 56 bytes each) are
// most of a map's bytes (a keyframe of 1000 features: 56 KB, against about
// 12 KB for the points it adds) and never change once a keyframe exists. So
// the payload can be written in two parts: encodeMapPayloadDeferred(), with
// the map held still, writes everything else and leaves room for them, which
// fillMapFeatures() writes afterwards, without the map, from the buffers the
// first part kept (shared with the keyframes, which may be culled or the map
// reset meanwhile). Together they give the bytes of encodeMapPayload().
struct DeferredFeatures {
    struct Part {
        size_t offset;  // in the payload
        std::shared_ptr<const std::vector<cv::KeyPoint>> keysUn;
        cv::Mat descriptors;
    };
    std::vector<Part> parts;
};
DeferredFeatures encodeMapPayloadDeferred(const Map& map, const PinholeCamera& camera, const ScaleLevels& levels,
                                          uint64_t vocabularyId, std::string& out);
void fillMapFeatures(const DeferredFeatures& features, std::string& payload);

// Loads into an empty `map`. `camera` and `levels` must match the file's
// (the keyframes borrow them); `expectedVocabularyId` 0 accepts any.
// Besides the framing, the content is checked before anything reaches
// `map` (which a refused file leaves empty): finite poses, positions and
// keypoints, unique ids below the file's id counters, observations of
// existing features that no other point claims, and a spanning tree
// without cycles. The error names the keyframe, point or feature.
kpn::Result<MapFileInfo> loadMap(const std::string& path, Map& map, const PinholeCamera& camera,
                                 const ScaleLevels& levels, uint64_t expectedVocabularyId);
// The same from the file's bytes; `name` prefixes the errors.
kpn::Result<MapFileInfo> parseMap(const std::string& bytes, const std::string& name, Map& map,
                                  const PinholeCamera& camera, const ScaleLevels& levels,
                                  uint64_t expectedVocabularyId);

}  // namespace slam
