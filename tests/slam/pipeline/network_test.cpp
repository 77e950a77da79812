// The KPN network gives exactly the sequential baseline's trajectory, on
// every mapping and channel capacity; faults stop it cleanly.
#include <gtest/gtest.h>

#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kpn/log.h"
#include "kpn/report.h"
#include "kpn/topology.h"
#include "run_helpers.h"
#include "slam/pipeline/slam_network.h"

namespace slam {
namespace {

constexpr size_t kFrames = 70;

std::string topologyText(int t, int lm, int capacity) {
    return "policy: fold\n"
           "defaults: {capacity: " + std::to_string(capacity) + ", wait: blocking}\n"
           "processes:\n"
           "  - {name: LI, type: load_images, cores: [4]}\n"
           "  - {name: T, type: tracking, replicas: " + std::to_string(t) + "}\n"
           "  - {name: LM, type: local_mapping, replicas: " + std::to_string(lm) + "}\n"
           "  - {name: LC, type: loop_closing, cores: [7]}\n"
           "channels:\n"
           "  - {from: LI.out, to: T.in}\n"
           "  - {from: T.out, to: LM.in}\n"
           "  - {from: LM.out, to: LC.in}\n";
}

struct Fixture {
    std::unique_ptr<Sequence> seq;
    std::optional<PinholeCamera> cam;
    SlamConfig config;
    Fixture() {
        auto s = openSequence("synthetic:room_short");
        EXPECT_TRUE(s.ok()) << s.error().message;
        seq = std::move(*s);
        cam = *PinholeCamera::create(seq->camera());
        setCameraRate(config.tracking, 20.0);
    }
};

Trajectory sequential(Fixture& f, size_t frames = kFrames) {
    SlamSystem sys(*f.cam, f.config);
    for (size_t i = 0; i < frames; ++i) {
        auto img = f.seq->image(i);
        EXPECT_TRUE(img.ok());
        sys.processFrame(i, f.seq->timestamp(i), sys.features(*img));
    }
    EXPECT_TRUE(sys.finish().ok());
    return sys.trajectory();
}

Trajectory network(Fixture& f, const kpn::Topology& topo, size_t* frames = nullptr) {
    SlamSystem sys(*f.cam, f.config);
    SlamNetwork net(sys, topo);
    auto src = makeSequenceSource(*f.seq, false, kFrames);
    size_t n = 0;
    uint64_t last = 0;
    kpn::Status s = net.run(*src, [&](const FrameOutcome& o) {
        if (n > 0) {
            EXPECT_EQ(o.frameId, last + 1) << "LC must see frames in order";
        }
        last = o.frameId;
        ++n;
    });
    EXPECT_TRUE(s.ok()) << s.error().message;
    if (frames) *frames = n;
    return sys.trajectory();
}

Trajectory network(Fixture& f, int t, int lm, int capacity, size_t* frames = nullptr) {
    auto topo = kpn::parseTopology(topologyText(t, lm, capacity), "test-topology");
    EXPECT_TRUE(topo.ok()) << topo.error().message;
    return network(f, *topo, frames);
}

void expectIdentical(const Trajectory& a, const Trajectory& b, const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].timestamp, b[i].timestamp) << what << " pose " << i;
        ASSERT_EQ(a[i].Twc.matrix(), b[i].Twc.matrix()) << what << " pose " << i;
    }
}

TEST(SlamNetwork, EveryMappingGivesTheSequentialTrajectoryBitForBit) {
    Fixture f;
    const Trajectory base = sequential(f);
    ASSERT_GT(base.size(), kFrames / 2);
    size_t frames = 0;
    expectIdentical(base, network(f, 1, 1, 8, &frames), "map1-like");
    EXPECT_EQ(frames, kFrames);  // end of stream drains every process
    expectIdentical(base, network(f, 2, 2, 8), "map2-like");
    expectIdentical(base, network(f, 3, 3, 8), "map3-like");
    // The shipped map3, folded onto this machine's cores: its replicas are
    // pinned; with serial_on: first their serial work moves to the first
    // replica's cores (as it does on the XU4 with the shipped `faster`).
    auto map3 = loadSlamTopology(std::string(KPNSLAM_SOURCE_DIR) + "/config/kpn/map3.yaml");
    ASSERT_TRUE(map3.ok()) << map3.error().message;
    map3->policy = kpn::CorePolicy::Fold;
    expectIdentical(base, network(f, *map3), "map3 as shipped");
    for (kpn::ProcessSpec& p : map3->processes)
        if (p.replicas > 1) p.serialOn = kpn::SerialPlacement::First;
    expectIdentical(base, network(f, *map3), "map3, serial work on the first replica's cores");
}

TEST(SlamNetwork, ChannelCapacitiesDoNotChangeTheResult) {
    Fixture f;
    const Trajectory base = network(f, 3, 3, 8);
    expectIdentical(base, network(f, 3, 2, 1), "capacity 1");
    expectIdentical(base, network(f, 2, 3, 64), "capacity 64");
}

// The monitor sees where the network waits outside its channels: LoadImages
// for the camera's pace (not work), tracking for the adjustments.
TEST(SlamNetwork, WaitsForInputAndForAdjustmentsAreDeclared) {
    Fixture f;
    SlamSystem sys(*f.cam, f.config);
    auto topo = kpn::parseTopology(topologyText(2, 2, 8), "test-topology");
    ASSERT_TRUE(topo.ok()) << topo.error().message;
    SlamNetwork net(sys, *topo);
    constexpr size_t kPaced = 40;  // 2 s at the sequence's 20 Hz
    auto src = makeSequenceSource(*f.seq, true, kPaced);
    ASSERT_TRUE(net.run(*src, {}).ok());
    const kpn::GraphSnapshot s = net.snapshot();
    const kpn::ProcessStats* li = nullptr;
    int tracking = 0;
    for (const auto& p : s.processes) {
        if (p.name == "LI") li = &p;
        if (p.name == "T#0" || p.name == "T#1") {
            ++tracking;
            ASSERT_EQ(p.waits.size(), 2u) << p.name;
            EXPECT_EQ(p.waits[0].what, "adjustments");
            EXPECT_EQ(p.waits[0].producer, "LM");
            EXPECT_EQ(p.waits[1].producer, "LC");
        }
    }
    EXPECT_EQ(tracking, 2);
    ASSERT_NE(li, nullptr);
    ASSERT_EQ(li->waits.size(), 1u);
    EXPECT_EQ(li->waits[0].what, "frames");
    EXPECT_EQ(li->waits[0].producer, "input");
    // Paced, LoadImages sleeps until each frame is due: most of its run
    // (39 intervals of 50 ms) unless the network fell behind the pace.
    EXPECT_GT(li->waits[0].blockedNs, 0u);
    EXPECT_LE(li->waits[0].blockedNs, li->blockedNs);
    const kpn::Report r = kpn::makeReport(s);
    EXPECT_NE(r.bottleneck, "");
}

// Frames 0..k-1 fine, then an unreadable frame.
class FailingSource final : public FrameSource {
public:
    FailingSource(const Sequence& s, size_t failAt) : seq_(s), failAt_(failAt) {}
    std::optional<kpn::Result<SourceFrame>> next() override {
        if (i_ == failAt_) return kpn::Result<SourceFrame>(kpn::Error("frames/000042.png: cannot decode image"));
        auto img = seq_.image(i_);
        SourceFrame f{i_, seq_.timestamp(i_), *img};
        ++i_;
        return kpn::Result<SourceFrame>(std::move(f));
    }

private:
    const Sequence& seq_;
    size_t failAt_;
    size_t i_ = 0;
};

TEST(SlamNetwork, CorruptFrameStopsTheNetworkAndKeepsTheTrajectory) {
    Fixture f;
    // Every frame read before the bad one drains through and is kept, as if
    // the sequence had ended there.
    const Trajectory upToTheBadFrame = sequential(f, 42);
    SlamSystem sys(*f.cam, f.config);
    auto topo = kpn::parseTopology(topologyText(3, 2, 4), "test-topology");
    ASSERT_TRUE(topo.ok());
    SlamNetwork net(sys, *topo);
    FailingSource src(*f.seq, 42);
    kpn::Status s = net.run(src);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("LI"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("000042.png"), std::string::npos) << s.error().message;
    ASSERT_GT(upToTheBadFrame.size(), 15u);
    expectIdentical(upToTheBadFrame, sys.trajectory(), "stopped at frame 42");
}

TEST(SlamNetwork, ExceptionInAProcessIsNamed) {
    Fixture f;
    SlamSystem sys(*f.cam, f.config);
    auto topo = kpn::parseTopology(topologyText(2, 2, 4), "test-topology");
    ASSERT_TRUE(topo.ok());
    SlamNetwork net(sys, *topo);
    auto src = makeSequenceSource(*f.seq, false, 30);
    kpn::Status s = net.run(*src, [](const FrameOutcome& o) {
        if (o.frameId == 20) throw std::runtime_error("sink failure at frame 20");
    });
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("LC"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("sink failure"), std::string::npos) << s.error().message;
}

TEST(SlamNetwork, TopologyWithoutMappingIsRejected) {
    auto topo = kpn::parseTopology(
        "processes:\n  - {name: LI, type: load_images}\n  - {name: T, type: tracking}\n"
        "  - {name: LC, type: loop_closing}\nchannels:\n  - {from: LI.out, to: T.in}\n  - {from: T.out, to: LC.in}\n",
        "bad.yaml");
    ASSERT_TRUE(topo.ok()) << topo.error().message;
    kpn::Status s = checkSlamTopology(*topo);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("bad.yaml"), std::string::npos);
    EXPECT_NE(s.error().message.find("local_mapping"), std::string::npos);
}

// At a lag longer than the keyframe gap, several adjustments are solved at
// once; moving LM's solves onto one replica's cores would serialise them, so
// a run says so (docs/determinism.md). Tracking's serial_on is no concern.
TEST(SlamNetwork, SerialPlacementOfMappingAtALongLagIsWarnedAbout) {
    auto map3 = loadSlamTopology(std::string(KPNSLAM_SOURCE_DIR) + "/config/kpn/map3.yaml");
    ASSERT_TRUE(map3.ok()) << map3.error().message;
    map3->policy = kpn::CorePolicy::Fold;
    std::mutex mutex;
    std::vector<std::string> warnings;
    kpn::log::setSink([&](kpn::log::Level level, std::string_view, std::string_view message) {
        std::lock_guard lock(mutex);
        if (level == kpn::log::Level::Warning) warnings.emplace_back(message);
    });
    auto runWithLag = [&](int lag) {
        Fixture f;
        f.config.baLagFrames = lag;
        SlamSystem sys(*f.cam, f.config);
        SlamNetwork net(sys, *map3);
        auto src = makeSequenceSource(*f.seq, false, 3);
        EXPECT_TRUE(net.run(*src, nullptr).ok());
        std::lock_guard lock(mutex);
        return std::exchange(warnings, {});
    };
    const std::vector<std::string> atDefault = runWithLag(2), atFour = runWithLag(4);
    kpn::log::setSink(nullptr);
    EXPECT_TRUE(atDefault.empty()) << atDefault.front();
    ASSERT_EQ(atFour.size(), 1u);
    EXPECT_NE(atFour[0].find("map3.yaml: process 'LM' has serial_on: faster"), std::string::npos) << atFour[0];
    EXPECT_NE(atFour[0].find("lag of 4 frames (more than the keyframe gap of 3)"), std::string::npos) << atFour[0];
}

TEST(SlamNetwork, ShippedMappingsLoad) {
    for (const char* m : {"map1", "map2", "map3"}) {
        auto t = loadSlamTopology(std::string(KPNSLAM_SOURCE_DIR) + "/config/kpn/" + m + ".yaml");
        ASSERT_TRUE(t.ok()) << t.error().message;
        EXPECT_EQ(t->mapping().size(), std::string(m) == "map1" ? 4u : (std::string(m) == "map2" ? 6u : 8u));
        // Replicated tracking and mapping keep their serial work on the
        // first replica's core when it is the faster (big) one.
        for (const kpn::ProcessSpec& p : t->processes)
            EXPECT_EQ(p.serialOn, p.replicas > 1 ? kpn::SerialPlacement::Faster : kpn::SerialPlacement::Own)
                << m << " " << p.name;
    }
}

}  // namespace
}  // namespace slam
