#include "kpn/log.h"
#include "kpn/result.h"

#include <gtest/gtest.h>

#include <vector>

namespace kpn {
namespace {

TEST(Log, SinkReceivesLinesAtOrAboveLevel) {
    std::vector<std::string> lines;
    log::setSink([&](log::Level l, std::string_view c, std::string_view m) {
        lines.push_back(std::string(log::levelName(l)) + " " + std::string(c) + " " + std::string(m));
    });
    log::setLevel(log::Level::Info);
    KPN_LOG_DEBUG("test") << "hidden";
    KPN_LOG_WARN("test") << "value " << 42;
    log::setSink(nullptr);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0], "warning test value 42");
}

TEST(Result, CarriesValueOrError) {
    Result<int> a = 3;
    Result<int> b = Error("file.yaml: key 'x': expected an integer");
    ASSERT_TRUE(a.ok());
    EXPECT_EQ(*a, 3);
    ASSERT_FALSE(b.ok());
    b.error().context("loading");
    EXPECT_EQ(b.error().message, "loading: file.yaml: key 'x': expected an integer");
    Status s = Error("bad");
    EXPECT_FALSE(s.ok());
    EXPECT_TRUE(Status::success().ok());
}

}  // namespace
}  // namespace kpn
