// Conformance of Channel<T> with the KPN rules: blocking reads and writes,
// FIFO order, end of stream, cancellation, move-only tokens.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "kpn/endpoints.h"

namespace kpn {
namespace {

using namespace std::chrono_literals;

class ChannelRules : public ::testing::TestWithParam<WaitStrategy> {};

INSTANTIATE_TEST_SUITE_P(Strategies, ChannelRules,
                         ::testing::Values(WaitStrategy::Blocking, WaitStrategy::SpinYield),
                         [](const auto& p) { return std::string(toString(p.param)); });

TEST_P(ChannelRules, BlockingOnEmpty) {
    auto ends = makeChannel<int>("c", 4, GetParam());
    std::atomic<bool> done{false};
    std::atomic<std::int64_t> readAt{0};
    std::optional<int> got;
    std::thread reader([&] {
        readAt.store(std::chrono::steady_clock::now().time_since_epoch().count());
        got = ends.reader.read();
        done.store(true);
    });
    std::this_thread::sleep_for(50ms);
    EXPECT_FALSE(done.load()) << "read returned from an empty channel";
    const std::int64_t writeAt = std::chrono::steady_clock::now().time_since_epoch().count();
    ASSERT_EQ(ends.writer.write(7), ChannelStatus::Ok);
    reader.join();
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(*got, 7);
    // The reader was blocked from its read() to our write, less whatever
    // the scheduler kept it from starting to wait (25 ms of slack).
    const auto minBlocked =
        static_cast<std::uint64_t>(std::max<std::int64_t>(0, writeAt - readAt.load() - 25'000'000));
    EXPECT_GE(ends.channel->stats().readerBlockedNs, minBlocked);
    EXPECT_GT(ends.channel->stats().readerBlockedNs, 0u);
}

TEST_P(ChannelRules, BlockingOnFull) {
    auto ends = makeChannel<int>("c", 2, GetParam());
    ASSERT_EQ(ends.writer.write(1), ChannelStatus::Ok);
    ASSERT_EQ(ends.writer.write(2), ChannelStatus::Ok);
    std::atomic<bool> done{false};
    std::atomic<std::int64_t> writeAt{0};
    std::thread writer([&] {
        writeAt.store(std::chrono::steady_clock::now().time_since_epoch().count());
        EXPECT_EQ(ends.writer.write(3), ChannelStatus::Ok);
        done.store(true);
    });
    std::this_thread::sleep_for(50ms);
    EXPECT_FALSE(done.load()) << "write returned on a full channel";
    EXPECT_EQ(ends.channel->stats().fill, 2u);
    const std::int64_t readAt = std::chrono::steady_clock::now().time_since_epoch().count();
    EXPECT_EQ(ends.reader.read(), 1);
    writer.join();
    EXPECT_EQ(ends.reader.read(), 2);
    EXPECT_EQ(ends.reader.read(), 3);
    const auto minBlocked =
        static_cast<std::uint64_t>(std::max<std::int64_t>(0, readAt - writeAt.load() - 25'000'000));
    EXPECT_GE(ends.channel->stats().writerBlockedNs, minBlocked);
    EXPECT_GT(ends.channel->stats().writerBlockedNs, 0u);
}

TEST_P(ChannelRules, FifoOrder) {
    for (std::size_t capacity : {1u, 3u, 64u}) {
        auto ends = makeChannel<std::uint64_t>("c", capacity, GetParam());
        constexpr std::uint64_t kTokens = 50'000;
        std::thread writer([&] {
            for (std::uint64_t i = 0; i < kTokens; ++i)
                ASSERT_EQ(ends.writer.write(i), ChannelStatus::Ok);
            ends.writer.close();
        });
        std::uint64_t expect = 0;
        while (auto v = ends.reader.read()) {
            ASSERT_EQ(*v, expect) << "capacity " << capacity;
            ++expect;
        }
        writer.join();
        EXPECT_EQ(expect, kTokens);
        EXPECT_TRUE(ends.reader.endOfStream());
        const ChannelStats s = ends.channel->stats();
        EXPECT_EQ(s.tokens, kTokens);
        EXPECT_LE(s.highWater, capacity);
        EXPECT_GE(s.highWater, 1u);
    }
}

TEST_P(ChannelRules, EndOfStreamAfterDrain) {
    auto ends = makeChannel<int>("c", 8, GetParam());
    for (int i = 0; i < 3; ++i) ASSERT_EQ(ends.writer.write(i), ChannelStatus::Ok);
    ends.writer.close();
    for (int i = 0; i < 3; ++i) EXPECT_EQ(ends.reader.read(), i);
    int out = -1;
    EXPECT_EQ(ends.reader.read(out), ChannelStatus::EndOfStream);
    EXPECT_FALSE(ends.reader.read().has_value());
    EXPECT_TRUE(ends.reader.endOfStream());
    EXPECT_FALSE(ends.reader.cancelled());
    EXPECT_TRUE(ends.channel->stats().closed);
}

TEST_P(ChannelRules, CancelWakesBlockedReaderAndWriter) {
    auto empty = makeChannel<int>("empty", 1, GetParam());
    auto full = makeChannel<int>("full", 1, GetParam());
    ASSERT_EQ(full.writer.write(0), ChannelStatus::Ok);
    ChannelStatus readStatus = ChannelStatus::Ok;
    ChannelStatus writeStatus = ChannelStatus::Ok;
    std::thread reader([&] {
        int v = 0;
        readStatus = empty.reader.read(v);
    });
    std::thread writer([&] { writeStatus = full.writer.write(1); });
    std::this_thread::sleep_for(30ms);
    const auto t0 = std::chrono::steady_clock::now();
    empty.channel->cancel();
    full.channel->cancel();
    reader.join();
    writer.join();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 100ms);
    EXPECT_EQ(readStatus, ChannelStatus::Cancelled);
    EXPECT_EQ(writeStatus, ChannelStatus::Cancelled);
    // Cancelled is sticky and distinguishable from end of stream.
    EXPECT_FALSE(full.reader.read().has_value());
    EXPECT_TRUE(full.reader.cancelled());
    EXPECT_EQ(full.writer.write(2), ChannelStatus::Cancelled);
}

TEST_P(ChannelRules, AbandonedReaderReleasesBlockedWriter) {
    auto ends = makeChannel<int>("c", 1, GetParam());
    ASSERT_EQ(ends.writer.write(0), ChannelStatus::Ok);
    ChannelStatus s = ChannelStatus::Ok;
    std::thread writer([&] { s = ends.writer.write(1); });
    std::this_thread::sleep_for(20ms);
    ends.reader.abandon();
    writer.join();
    EXPECT_EQ(s, ChannelStatus::ReaderGone);
}

TEST_P(ChannelRules, MoveOnlyTokensArriveUncopied) {
    auto ends = makeChannel<std::unique_ptr<int>>("c", 2, GetParam());
    std::vector<const int*> sent;
    std::thread writer([&] {
        for (int i = 0; i < 1000; ++i) {
            auto p = std::make_unique<int>(i);
            sent.push_back(p.get());
            ASSERT_EQ(ends.writer.write(std::move(p)), ChannelStatus::Ok);
        }
        ends.writer.close();
    });
    std::vector<std::unique_ptr<int>> received;
    while (auto p = ends.reader.read()) received.push_back(std::move(*p));
    writer.join();
    ASSERT_EQ(received.size(), 1000u);
    for (int i = 0; i < 1000; ++i) {
        EXPECT_EQ(*received[static_cast<std::size_t>(i)], i);
        EXPECT_EQ(received[static_cast<std::size_t>(i)].get(), sent[static_cast<std::size_t>(i)]);
    }
}

TEST(Channel, EndpointsAreUniqueAndMoveOnly) {
    static_assert(!std::is_copy_constructible_v<Writer<int>>);
    static_assert(!std::is_copy_constructible_v<Reader<int>>);
    static_assert(!std::is_copy_assignable_v<Writer<int>>);
    auto ends = makeChannel<int>("c", 1);
    Writer<int> moved = std::move(ends.writer);
    EXPECT_FALSE(ends.writer.valid());
    EXPECT_TRUE(moved.valid());
    // Destroying the only writer is end of stream for the reader.
    { Writer<int> gone = std::move(moved); }
    EXPECT_FALSE(ends.reader.read().has_value());
    EXPECT_TRUE(ends.reader.endOfStream());
}

TEST(Channel, ZeroCapacityIsRejected) {
    EXPECT_THROW(makeChannel<int>("c", 0), std::invalid_argument);
}

}  // namespace
}  // namespace kpn
