#pragma once
// Runs a whole sequence through SlamSystem and measures the result, for the
// end-to-end tests.

#include <cstdlib>
#include <string>

#include "slam/io/ate.h"
#include "slam/io/sequence.h"
#include "slam/pipeline/slam_system.h"
#include "slam/vocab/vocabulary.h"

namespace slam::test {

struct RunSummary {
    Trajectory trajectory;
    size_t frames = 0;
    size_t keyframes = 0;
    double ate = -1;
    double coverage = 0;
    int resets = 0;
    int loops = 0;
};

// The vocabulary the product ships (config/vocab), loaded once per process.
inline std::shared_ptr<const Vocabulary> shippedVocabulary() {
    static std::shared_ptr<const Vocabulary> v = [] {
        auto r = Vocabulary::load(defaultVocabularyPath());
        EXPECT_TRUE(r.ok()) << r.error().message;
        return r ? std::make_shared<const Vocabulary>(std::move(*r)) : nullptr;
    }();
    return v;
}

inline RunSummary runSequence(Sequence& seq, SlamConfig config, size_t maxFrames = 0,
                              std::shared_ptr<const Vocabulary> vocabulary = nullptr) {
    auto camera = PinholeCamera::create(seq.camera());
    EXPECT_TRUE(camera.ok());
    setCameraRate(config.tracking, seq.camera().fps);
    SlamSystem system(*camera, config, std::move(vocabulary));
    RunSummary s;
    s.frames = maxFrames ? std::min(maxFrames, seq.size()) : seq.size();
    std::vector<double> times;
    for (size_t i = 0; i < s.frames; ++i) {
        auto img = seq.image(i);
        EXPECT_TRUE(img.ok()) << img.error().message;
        times.push_back(seq.timestamp(i));
        auto out = system.processFrame(i, seq.timestamp(i), system.features(*img));
        if (out.mapReset) ++s.resets;
        s.loops += static_cast<int>(out.loops.size());
    }
    EXPECT_TRUE(system.finish().ok());
    s.trajectory = system.trajectory();
    s.keyframes = system.map().numKeyFrames();
    if (seq.groundTruth() && s.trajectory.size() >= 3) {
        auto ate = computeAte(s.trajectory, *seq.groundTruth(), AteOptions{}, times);
        if (ate) {
            s.ate = ate->rmse;
            s.coverage = ate->coverage;
        }
    }
    return s;
}

inline std::string dataDir() {
    const char* d = std::getenv("KPNSLAM_DATA");
    return d ? d : "../shared/data";
}

}  // namespace slam::test
