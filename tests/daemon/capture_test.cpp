// Capture: the V4L2 source against a fake device (formats, strides,
// timestamps, ENODEV and resume), getting a lost camera back
// (ReacquiringSource, on a scripted camera and on V4L2), the pixel
// conversions, the newest-frame drop policy and the replay source feeding a
// backend.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "fake_v4l2_device.h"
#include "libcamera_source.h"
#include "frame_pump.h"
#include "newest_frame_slot.h"
#include "passthrough_backend.h"
#include "pixel_convert.h"
#include "reacquiring_source.h"
#include "replay_source.h"
#include "v4l2_source.h"

namespace slamd {
namespace {

using test::FakeV4l2Device;

V4l2Config cfg(int w, int h, std::vector<std::string> formats = {"GREY", "YUYV", "MJPG"}) {
    V4l2Config c;
    c.device = "/dev/fake-camera";
    c.width = w;
    c.height = h;
    c.formats = std::move(formats);
    c.reopenIntervalMs = 10;
    return c;
}

// Reads until a frame arrives or `tries` reads passed.
ReadResult readFrame(FrameSource& s, int tries = 50) {
    ReadResult r;
    for (int i = 0; i < tries; ++i) {
        r = s.read(5);
        if (r.status == ReadStatus::Frame) return r;
    }
    return r;
}

double meanAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total()); }

TEST(V4l2Source, GreyWithPaddedStrideAndDriverTimestamps) {
    FakeV4l2Device dev({V4L2_PIX_FMT_GREY}, 64, 48, /*stridePad=*/16);
    V4l2Source src(cfg(64, 48), dev);
    ASSERT_TRUE(src.start());
    EXPECT_EQ(src.format(), "GREY");
    ASSERT_EQ(dev.produce(3), 3);
    for (uint64_t k = 0; k < 3; ++k) {
        auto r = readFrame(src);
        ASSERT_EQ(r.status, ReadStatus::Frame);
        EXPECT_EQ(r.frame.sequence, k);
        EXPECT_DOUBLE_EQ(r.frame.timestamp, 1000.0 + 0.05 * static_cast<double>(k));
        ASSERT_EQ(r.frame.gray.type(), CV_8UC1);
        EXPECT_EQ(cv::norm(r.frame.gray, dev.expected(k), cv::NORM_INF), 0.0);
    }
    EXPECT_EQ(src.read(5).status, ReadStatus::Timeout);
}

TEST(V4l2Source, YuyvKeepsTheLuma) {
    FakeV4l2Device dev({V4L2_PIX_FMT_YUYV}, 40, 30, 8);
    V4l2Source src(cfg(40, 30), dev);  // GREY asked first, driver offers YUYV
    ASSERT_TRUE(src.start());
    EXPECT_EQ(src.format(), "YUYV");
    dev.produce(1);
    auto r = readFrame(src);
    ASSERT_EQ(r.status, ReadStatus::Frame);
    EXPECT_EQ(cv::norm(r.frame.gray, dev.expected(0), cv::NORM_INF), 0.0);
}

TEST(V4l2Source, MjpegDecodesToGray) {
    FakeV4l2Device dev({V4L2_PIX_FMT_MJPEG}, 64, 48);
    V4l2Source src(cfg(64, 48, {"MJPG"}), dev);
    ASSERT_TRUE(src.start());
    dev.produce(2);
    for (uint64_t k = 0; k < 2; ++k) {
        auto r = readFrame(src);
        ASSERT_EQ(r.status, ReadStatus::Frame);
        EXPECT_EQ(r.frame.gray.size(), cv::Size(64, 48));
        EXPECT_LT(meanAbsDiff(r.frame.gray, dev.expected(k)), 2.0);  // JPEG is lossy, quality 95
    }
}

TEST(V4l2Source, NoAcceptableFormatIsAClearError) {
    FakeV4l2Device dev({V4L2_PIX_FMT_RGB24}, 32, 32);
    V4l2Source src(cfg(32, 32), dev);
    auto st = src.start();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.error().message, "/dev/fake-camera: none of the formats GREY, YUYV, MJPG is offered");
}

TEST(V4l2Source, NotACaptureDeviceIsAClearError) {
    FakeV4l2Device dev({V4L2_PIX_FMT_GREY}, 32, 32);
    dev.setCaptureCapable(false);
    V4l2Source src(cfg(32, 32), dev);
    auto st = src.start();
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("not a video capture device"), std::string::npos);
}

// Streams a frame from `src` on `dev`, then unplugs the device: the next
// read says so and the buffers are released.
void streamThenUnplug(FrameSource& src, FakeV4l2Device& dev) {
    dev.produce(1);
    ASSERT_EQ(readFrame(src).status, ReadStatus::Frame);
    dev.unplug();
    auto r = src.read(5);
    EXPECT_EQ(r.status, ReadStatus::Disconnected);
    EXPECT_EQ(r.detail, "device disappeared (ENODEV)");
    EXPECT_EQ(dev.mapped(), 0);
}

TEST(V4l2Source, EnodevReleasesTheBuffersAndAnAbsentDeviceSaysSo) {
    FakeV4l2Device dev({V4L2_PIX_FMT_GREY}, 32, 24);
    V4l2Source src(cfg(32, 24), dev);
    ASSERT_TRUE(src.start());
    EXPECT_FALSE(src.absent());
    ASSERT_NO_FATAL_FAILURE(streamThenUnplug(src, dev));
    src.stop();
    auto again = src.start();
    ASSERT_FALSE(again);
    EXPECT_TRUE(src.absent());
    EXPECT_EQ(again.error().message, "/dev/fake-camera: cannot open: No such file or directory");
}

// Through ReacquiringSource, as slamd runs it.
TEST(V4l2Source, EnodevThenResumeWhenTheDeviceReturns) {
    FakeV4l2Device dev({V4L2_PIX_FMT_GREY}, 32, 24);
    ReacquiringSource src(std::make_unique<V4l2Source>(cfg(32, 24), dev), 10);
    ASSERT_TRUE(src.start());
    ASSERT_NO_FATAL_FAILURE(streamThenUnplug(src, dev));
    EXPECT_EQ(src.disconnects(), 1u);
    for (int i = 0; i < 5; ++i) EXPECT_EQ(src.read(20).status, ReadStatus::Disconnected);
    EXPECT_EQ(dev.opens(), 1);  // reopen tried, device absent (ENOENT)
    dev.plug();
    ReadResult back;
    for (int i = 0; i < 20 && back.detail != "reconnected"; ++i) back = src.read(20);
    EXPECT_EQ(back.detail, "reconnected");
    EXPECT_EQ(dev.opens(), 2);
    EXPECT_EQ(dev.mapped(), 4);
    dev.produce(1);
    auto f = readFrame(src);
    ASSERT_EQ(f.status, ReadStatus::Frame);
    EXPECT_EQ(f.frame.sequence, 1u);  // the driver's counter continues
    EXPECT_EQ(src.disconnects(), 1u);
}

TEST(V4l2Source, AbsentAtStartWaitsForTheDevice) {
    FakeV4l2Device dev({V4L2_PIX_FMT_GREY}, 32, 24);
    dev.unplug();
    ReacquiringSource src(std::make_unique<V4l2Source>(cfg(32, 24), dev), 10);
    ASSERT_TRUE(src.start());
    auto r = src.read(20);
    EXPECT_EQ(r.status, ReadStatus::Disconnected);
    EXPECT_EQ(r.detail, "/dev/fake-camera: cannot open: No such file or directory");
    dev.plug();
    ReadResult back;
    for (int i = 0; i < 20 && back.detail != "reconnected"; ++i) back = src.read(20);
    EXPECT_EQ(back.detail, "reconnected");
    dev.produce(1);
    EXPECT_EQ(readFrame(src).status, ReadStatus::Frame);
    EXPECT_EQ(src.disconnects(), 0u);  // never lost while streaming
}

// A camera whose start() and read() answers are scripted, to drive
// ReacquiringSource through what V4L2 and libcamera do (libcamera's own
// removal path needs a camera, which this machine has not).
class ScriptedCamera : public FrameSource {
public:
    struct Log {
        int starts = 0, stops = 0;
    };
    // Each start() takes the next answer: "" streams, "absent:..." fails
    // as absent, anything else fails for good; the last answer repeats.
    ScriptedCamera(std::vector<std::string> starts, Log& log) : starts_(std::move(starts)), log_(log) {}
    std::string describe() const override { return "scripted camera"; }
    bool live() const override { return true; }
    kpn::Status start() override {
        const std::string a = starts_.at(std::min<std::size_t>(static_cast<std::size_t>(log_.starts), starts_.size() - 1));
        ++log_.starts;
        absent_ = a.rfind("absent:", 0) == 0;
        if (a.empty()) {
            streaming_ = true;
            return {};
        }
        return kpn::Error(absent_ ? a.substr(7) : a);
    }
    ReadResult read(int) override {
        EXPECT_TRUE(streaming_) << "read() of a camera that is not streaming";
        if (removeNext.exchange(false)) {
            return {ReadStatus::Disconnected, {}, "camera removed"};
        }
        ReadResult r;
        r.status = ReadStatus::Frame;
        r.frame.gray = cv::Mat(2, 2, CV_8UC1, cv::Scalar(7));
        r.frame.sequence = ++sequence_;
        return r;
    }
    void stop() override {
        ++log_.stops;
        streaming_ = false;
    }
    bool absent() const override { return absent_; }

    std::atomic<bool> removeNext{false};  // the next read reports the camera removed

private:
    std::vector<std::string> starts_;
    Log& log_;
    bool absent_ = false, streaming_ = false;
    uint64_t sequence_ = 0;
};

ReadResult readUntil(ReacquiringSource& s, const std::string& detail, int tries = 50) {
    ReadResult r;
    for (int i = 0; i < tries; ++i) {
        r = s.read(20);
        if (r.detail == detail) return r;
    }
    return r;
}

TEST(ReacquiringSource, ARemovedCameraIsStoppedAndStartedAgainUntilItStreams) {
    ScriptedCamera::Log log;
    auto owned = std::make_unique<ScriptedCamera>(
        std::vector<std::string>{"", "absent:libcamera: no camera found", "absent:libcamera: no camera found",
                                 "libcamera: camera usb-1 is in use by another process", ""},
        log);
    ScriptedCamera& cam = *owned;
    ReacquiringSource src(std::move(owned), 10);
    ASSERT_TRUE(src.start());
    ASSERT_EQ(src.read(20).status, ReadStatus::Frame);
    cam.removeNext = true;
    auto gone = src.read(20);
    EXPECT_EQ(gone.status, ReadStatus::Disconnected);
    EXPECT_EQ(gone.detail, "camera removed");
    EXPECT_EQ(log.stops, 1);  // stopped at once: its buffers go back
    EXPECT_EQ(src.disconnects(), 1u);
    // Until it is back every read says why: how it was lost, then why the
    // latest try failed, a busy camera included (after it once streamed,
    // nothing is given up on).
    std::vector<std::string> seen;
    ReadResult r;
    for (int i = 0; i < 50 && r.detail != "reconnected"; ++i) {
        r = src.read(20);
        EXPECT_NE(r.status, ReadStatus::Frame);
        if (seen.empty() || seen.back() != r.detail) seen.push_back(r.detail);
    }
    if (!seen.empty() && seen.front() == "camera removed") seen.erase(seen.begin());  // read before the first try
    EXPECT_EQ(seen, (std::vector<std::string>{"libcamera: no camera found",
                                              "libcamera: camera usb-1 is in use by another process", "reconnected"}));
    EXPECT_EQ(log.starts, 5);
    EXPECT_EQ(src.read(20).status, ReadStatus::Frame);
    EXPECT_EQ(src.disconnects(), 1u);
    src.stop();
    EXPECT_EQ(src.read(20).status, ReadStatus::EndOfStream);
}

TEST(ReacquiringSource, RetriesNoFasterThanItsInterval) {
    ScriptedCamera::Log log;
    ReacquiringSource src(std::make_unique<ScriptedCamera>(std::vector<std::string>{"absent:no camera"}, log), 200);
    ASSERT_TRUE(src.start());
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(500)) {
        const ReadResult r = src.read(1);
        EXPECT_EQ(r.status, ReadStatus::Disconnected);
        EXPECT_EQ(r.detail, "no camera");  // between tries too, the reads say why
    }
    // The start() at 0 and tries at about 200 and 400 ms: never one per read.
    EXPECT_GE(log.starts, 2);
    EXPECT_LE(log.starts, 4);
}

TEST(ReacquiringSource, AbsentAtStartIsWaitedForButOtherStartFailuresAreErrors) {
    ScriptedCamera::Log log;
    ReacquiringSource waits(std::make_unique<ScriptedCamera>(std::vector<std::string>{"absent:no camera", ""}, log), 10);
    ASSERT_TRUE(waits.start());
    EXPECT_EQ(readUntil(waits, "reconnected").detail, "reconnected");
    EXPECT_EQ(waits.read(20).status, ReadStatus::Frame);
    EXPECT_EQ(waits.disconnects(), 0u);

    ScriptedCamera::Log log2;
    ReacquiringSource fails(
        std::make_unique<ScriptedCamera>(std::vector<std::string>{"libcamera: camera x offers none of R8/YUV420/NV12"}, log2),
        10);
    auto st = fails.start();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.error().message, "libcamera: camera x offers none of R8/YUV420/NV12");
    EXPECT_EQ(fails.read(20).status, ReadStatus::EndOfStream);
    EXPECT_EQ(log2.starts, 1);
}

TEST(PixelConvert, RejectsShortAndCorruptBuffers) {
    std::vector<uint8_t> buf(100, 7);
    auto g = grayFromGrey(buf.data(), buf.size(), 20, 10, 20);
    ASSERT_FALSE(g);
    EXPECT_EQ(g.error().message, "GREY: buffer holds 100 bytes, 20x10 needs 200");
    EXPECT_FALSE(grayFromYuyv(buf.data(), buf.size(), 10, 10, 10));  // stride < 2 * width
    auto j = grayFromMjpeg(buf.data(), buf.size(), 10, 10);
    ASSERT_FALSE(j);
    EXPECT_NE(j.error().message.find("not a JPEG"), std::string::npos);
    std::vector<uint8_t> jpg;
    cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC1, cv::Scalar(99)), jpg);
    jpg.resize(jpg.size() / 3);  // truncated
    auto t = grayFromMjpeg(jpg.data(), jpg.size(), 8, 8);
    if (t) {
        EXPECT_EQ(t->size(), cv::Size(8, 8));  // libjpeg may pad a truncated stream; size still checked
    }
    std::vector<uint8_t> big;
    cv::imencode(".jpg", cv::Mat(16, 16, CV_8UC1, cv::Scalar(99)), big);
    auto wrong = grayFromMjpeg(big.data(), big.size(), 8, 8);
    ASSERT_FALSE(wrong);
    EXPECT_EQ(wrong.error().message, "MJPEG: decoded 16x16, negotiated 8x8");
}

TEST(NewestFrameSlot, KeepsNewestAndCountsDrops) {
    NewestFrameSlot s;
    EXPECT_TRUE(s.empty());
    EXPECT_FALSE(s.offer({1.0, 1, {}}));
    EXPECT_TRUE(s.offer({2.0, 2, {}}));
    EXPECT_TRUE(s.offer({3.0, 3, {}}));
    EXPECT_EQ(s.peek().sequence, 3u);
    EXPECT_EQ(s.dropped(), 2u);
    s.clear();
    EXPECT_FALSE(s.offer({4.0, 4, {}}));
    s.dropPending();
    EXPECT_EQ(s.dropped(), 3u);
    EXPECT_TRUE(s.empty());
}

SequenceAdapter memorySequence(std::size_t n, double hz) {
    SequenceAdapter a;
    a.name = "memory";
    a.size = n;
    a.fps = hz;
    a.timestamp = [hz](std::size_t i) { return 100.0 + static_cast<double>(i) / hz; };
    a.image = [](std::size_t i) -> kpn::Result<cv::Mat> {
        return cv::Mat(8, 8, CV_8UC1, cv::Scalar(static_cast<double>(i % 256)));
    };
    return a;
}

Mapping oneProcess() { return {"m", "", {{"P", 0, {0}}}}; }

void waitEnded(FramePump& pump) {
    for (int i = 0; i < 1000 && !pump.stats().ended; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

TEST(FramePump, FastReplayLosesNothingAndKeepsOrder) {
    PassthroughBackend backend(1.0);
    ASSERT_TRUE(backend.start(oneProcess()));
    ReplaySource src(memorySequence(60, 20.0), {0.0});
    FramePump pump(src, backend);
    ASSERT_TRUE(pump.start());
    waitEnded(pump);
    ASSERT_TRUE(pump.stats().ended);
    pump.stop();
    ASSERT_TRUE(backend.drainAndStop());
    const auto ts = backend.processedTimestamps();
    ASSERT_EQ(ts.size(), 60u);
    for (std::size_t i = 0; i < ts.size(); ++i) EXPECT_DOUBLE_EQ(ts[i], 100.0 + static_cast<double>(i) / 20.0);
    EXPECT_EQ(pump.stats().dropped, 0u);
}

TEST(FramePump, LiveSourceFasterThanTheBackendDropsOlderFrames) {
    PassthroughBackend backend(25.0);  // 40 fps at most
    ASSERT_TRUE(backend.start(oneProcess()));
    ReplaySource src(memorySequence(80, 200.0), {1.0});  // paced at 200 Hz: live
    ASSERT_TRUE(src.live());
    FramePump pump(src, backend);
    ASSERT_TRUE(pump.start());
    waitEnded(pump);
    pump.stop();
    ASSERT_TRUE(backend.drainAndStop());
    const PumpStats ps = pump.stats();
    const BackendStats bs = backend.stats();
    EXPECT_EQ(ps.captured, 80u);
    EXPECT_GT(ps.dropped, 30u);
    EXPECT_EQ(ps.submitted + ps.dropped, ps.captured);
    EXPECT_EQ(bs.framesProcessed, ps.submitted);
    // Latency stays at about one processing step, it does not pile up.
    EXPECT_LT(bs.latencyS, 0.2);
    // The last frame of the recording always gets through.
    EXPECT_DOUBLE_EQ(backend.processedTimestamps().back(), 100.0 + 79.0 / 200.0);
}

// capture.disconnects counts cameras lost after they streamed: one not
// there yet at start is waited for, not lost.
TEST(FramePump, CountsALossOnlyOfACameraThatStreamed) {
    PassthroughBackend backend(0.0);
    ASSERT_TRUE(backend.start(oneProcess()));
    ScriptedCamera::Log log;
    auto owned = std::make_unique<ScriptedCamera>(std::vector<std::string>{"absent:no camera", ""}, log);
    ScriptedCamera& cam = *owned;
    ReacquiringSource src(std::move(owned), 10);
    FramePump pump(src, backend);
    ASSERT_TRUE(pump.start());
    auto waitFor = [&](auto done) {
        for (int i = 0; i < 500 && !done(pump.stats()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        return pump.stats();
    };
    PumpStats ps = waitFor([](const PumpStats& p) { return p.captured >= 5; });
    EXPECT_GE(ps.captured, 5u);
    EXPECT_EQ(ps.disconnects, 0u);  // absent at first, then streaming: nothing lost
    EXPECT_EQ(ps.state, "streaming");
    cam.removeNext = true;
    ps = waitFor([](const PumpStats& p) { return p.disconnects >= 1 && p.state == "streaming"; });
    EXPECT_EQ(ps.disconnects, 1u);
    EXPECT_EQ(ps.state, "streaming");  // back
    const uint64_t back = ps.captured;
    ps = waitFor([&](const PumpStats& p) { return p.captured > back + 5; });
    EXPECT_GT(ps.captured, back + 5);
    EXPECT_EQ(ps.disconnects, 1u);
    pump.stop();
    ASSERT_TRUE(backend.drainAndStop());
}

TEST(LibcameraSource, NoCameraOrBadFormatIsAClearError) {
    LibcameraConfig bad;
    bad.formats = {"RGB888"};
    LibcameraSource b(bad);
    auto st = b.start();
    ASSERT_FALSE(st);
    EXPECT_EQ(st.error().message, "libcamera: format 'RGB888' not supported (expected R8, YUV420 or NV12)");

    LibcameraSource src(LibcameraConfig{});
    auto r = src.start();
    if (r) GTEST_SKIP() << "a camera is attached to this machine";
    EXPECT_TRUE(r.error().message == "libcamera: no camera found" ||
                r.error().message.rfind("libcamera: CameraManager::start failed", 0) == 0)
        << r.error().message;
    // No camera is what waiting can fix (slamd then waits for one); a
    // CameraManager that cannot start is not.
    EXPECT_EQ(src.absent(), r.error().message == "libcamera: no camera found");
    EXPECT_EQ(src.read(1).status, ReadStatus::EndOfStream);
    // Started again, it enumerates again and says the same.
    auto again = src.start();
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error().message, r.error().message);
}

}  // namespace
}  // namespace slamd
