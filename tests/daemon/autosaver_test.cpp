// The autosaver's schedule (a period after the last save began, only when
// frames were processed since, a failed save tried again), that a save runs
// off the caller's thread and one at a time, and what state() reports.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "autosaver.h"

namespace slamd {
namespace {

// A save that counts its calls and can be made to fail or to block.
struct FakeSave {
    std::atomic<int> calls{0};
    std::atomic<bool> fail{false};
    std::mutex m;
    std::condition_variable cv;
    bool hold = false;

    Autosaver::Save fn() {
        return [this]() -> kpn::Status {
            ++calls;
            std::unique_lock<std::mutex> lock(m);
            cv.wait(lock, [&] { return !hold; });
            if (fail) return kpn::Error("/var/lib/slam/map.kmap.tmp: write failed: No space left on device");
            return {};
        };
    }
    void release() {
        {
            std::lock_guard<std::mutex> lock(m);
            hold = false;
        }
        cv.notify_all();
    }
};

// Waits until the save in flight, if any, has finished.
void settle(const Autosaver& a) {
    for (int i = 0; i < 500 && a.state().writing; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ASSERT_FALSE(a.state().writing);
}

// Ticks at `nowS` with `processed` frames, lets a save it began finish, and
// returns how many saves were made so far.
int tickAndCount(Autosaver& a, const FakeSave& save, double nowS, uint64_t processed) {
    a.tick(nowS, processed);
    settle(a);
    return save.calls;
}

TEST(Autosaver, SavesAPeriodAfterTheLastSaveOnlyWhenFramesWereProcessed) {
    FakeSave save;
    Autosaver a(10.0, save.fn());
    a.tick(100.0, 5);  // the period counts from here
    EXPECT_EQ(tickAndCount(a, save, 109.0, 50), 0);
    EXPECT_EQ(tickAndCount(a, save, 110.0, 60), 1);
    auto st = a.state();
    EXPECT_EQ(st.saves, 1u);
    EXPECT_EQ(st.failures, 0u);
    ASSERT_TRUE(st.lastOkS);
    EXPECT_EQ(*st.lastOkS, 110.0);
    EXPECT_TRUE(st.lastError.empty());
    // Nothing processed since: nothing to write, however long it waits.
    a.tick(125.0, 60);
    EXPECT_EQ(tickAndCount(a, save, 500.0, 60), 1);
    EXPECT_EQ(tickAndCount(a, save, 501.0, 61), 2);
    EXPECT_EQ(tickAndCount(a, save, 505.0, 99), 2);  // within the period of the last save
}

TEST(Autosaver, AFailedSaveIsReportedAndTriedAgainAPeriodLaterEvenWithoutNewFrames) {
    FakeSave save;
    save.fail = true;
    Autosaver a(5.0, save.fn());
    a.tick(0.0, 0);
    EXPECT_EQ(tickAndCount(a, save, 5.0, 10), 1);
    auto st = a.state();
    EXPECT_EQ(st.saves, 1u);
    EXPECT_EQ(st.failures, 1u);
    EXPECT_FALSE(st.lastOkS);
    EXPECT_EQ(st.lastError, "/var/lib/slam/map.kmap.tmp: write failed: No space left on device");
    EXPECT_EQ(tickAndCount(a, save, 9.0, 10), 1);
    save.fail = false;
    EXPECT_EQ(tickAndCount(a, save, 10.0, 10), 2);
    st = a.state();
    EXPECT_EQ(st.failures, 1u);
    EXPECT_TRUE(st.lastError.empty());
    ASSERT_TRUE(st.lastOkS);
    EXPECT_EQ(*st.lastOkS, 10.0);
}

TEST(Autosaver, ASaveRunsOffTheCallersThreadOneAtATimeAndStopWaitsForIt) {
    FakeSave save;
    save.hold = true;
    Autosaver a(1.0, save.fn());
    a.tick(0.0, 0);
    a.tick(1.0, 1);  // returns while the save is held
    for (int i = 0; i < 500 && save.calls == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    EXPECT_EQ(save.calls, 1);
    EXPECT_TRUE(a.state().writing);
    a.tick(3.0, 2);  // due, but the first still writes: skipped
    a.tick(4.0, 3);
    EXPECT_EQ(save.calls, 1);
    std::thread releaser([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        save.release();
    });
    a.stop();  // returns only after the held save finished
    EXPECT_FALSE(a.state().writing);
    EXPECT_EQ(a.state().saves, 1u);
    releaser.join();
    a.tick(100.0, 50);  // stopped: no more saves
    EXPECT_EQ(save.calls, 1);
}

TEST(Autosaver, ANewPeriodTakesEffectFromTheLastSave) {
    FakeSave save;
    Autosaver a(0.0, save.fn());
    EXPECT_EQ(tickAndCount(a, save, 100.0, 10), 0);  // off
    a.setPeriod(30.0);
    EXPECT_EQ(a.state().periodS, 30.0);
    EXPECT_EQ(tickAndCount(a, save, 101.0, 11), 0);  // the first period counts from here
    EXPECT_EQ(tickAndCount(a, save, 120.0, 12), 0);
    EXPECT_EQ(tickAndCount(a, save, 131.0, 13), 1);
    a.setPeriod(5.0);
    EXPECT_EQ(tickAndCount(a, save, 134.0, 14), 1);
    EXPECT_EQ(tickAndCount(a, save, 136.0, 15), 2);  // 5 s after the last save
    a.setPeriod(0.0);
    EXPECT_EQ(tickAndCount(a, save, 500.0, 99), 2);
}

TEST(Autosaver, PeriodZeroNeverSaves) {
    FakeSave save;
    Autosaver a(0.0, save.fn());
    for (int i = 0; i < 10; ++i) a.tick(1000.0 * i, static_cast<uint64_t>(i));
    EXPECT_EQ(save.calls, 0);
    EXPECT_EQ(a.state().periodS, 0.0);
}

}  // namespace
}  // namespace slamd
