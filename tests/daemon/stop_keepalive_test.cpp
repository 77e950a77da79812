// The stop keepalive asks for more time only while its progress count moves,
// stops asking once it stalls, and never holds up the stop's end.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "stop_keepalive.h"

namespace slamd {
namespace {

using namespace std::chrono_literals;

struct Counts {
    std::atomic<uint64_t> progress{0};
    std::atomic<int> extends{0};
    std::atomic<double> lastSeconds{0.0};
    StopKeepalive::Progress progressFn() {
        return [this] { return progress.load(); };
    }
    StopKeepalive::Extend extendFn() {
        return [this](double s) {
            lastSeconds = s;
            ++extends;
        };
    }
};

TEST(StopKeepalive, ExtendsWhileProgressMovesAndStopsWhenItStalls) {
    Counts c;
    StopKeepalive k(c.progressFn(), c.extendFn(), 0.01, 30.0);
    // A write that goes on: its count moves between every look (until three
    // looks saw it move; a loaded machine may take its time to look).
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (c.extends.load() < 3 && std::chrono::steady_clock::now() < deadline) {
        c.progress += 8u << 20;
        std::this_thread::sleep_for(2ms);
    }
    const int whileMoving = c.extends.load();
    ASSERT_GE(whileMoving, 3);
    EXPECT_EQ(c.lastSeconds.load(), 30.0);
    // It stalls: at most the look already under way extends once more.
    std::this_thread::sleep_for(30ms);
    const int afterStall = c.extends.load();
    EXPECT_LE(afterStall, whileMoving + 1);
    std::this_thread::sleep_for(150ms);
    EXPECT_EQ(c.extends.load(), afterStall);
    EXPECT_EQ(k.extensions(), afterStall);
}

TEST(StopKeepalive, AStopThatNeverMovesGetsNoExtension) {
    Counts c;
    c.progress = 12345;  // whatever was written before the stop
    StopKeepalive k(c.progressFn(), c.extendFn(), 0.01, 30.0);
    std::this_thread::sleep_for(150ms);
    EXPECT_EQ(c.extends.load(), 0);
}

TEST(StopKeepalive, EndsAtOnceWithoutWaitingOutItsPeriod) {
    Counts c;
    const auto t0 = std::chrono::steady_clock::now();
    {
        StopKeepalive k(c.progressFn(), c.extendFn(), 60.0, 30.0);
        c.progress = 1;
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
    EXPECT_EQ(c.extends.load(), 0);
}

}  // namespace
}  // namespace slamd
