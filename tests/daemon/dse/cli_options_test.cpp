#include "dse/cli_options.h"

#include <gtest/gtest.h>

#include <vector>

namespace dse {
namespace {

kpn::Result<CliOptions> parse(std::vector<const char*> args) {
    args.insert(args.begin(), "slam-dse");
    return parseCli(static_cast<int>(args.size()), const_cast<char**>(args.data()));
}

TEST(CliOptions, ParsesEachCommand) {
    auto p = parse({"predict", "--config", "c.yaml", "--out", "o.yaml", "--plot", "f.png"});
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_EQ(p->command, "predict");
    EXPECT_EQ(p->outProfiles, "o.yaml");
    EXPECT_EQ(p->plotPath, "f.png");
    auto m = parse({"measure", "--config", "c.yaml", "--results", "r.jsonl", "--warmup", "0.5",
                    "--duration", "2", "--sysfs-root", "/tmp/sys", "--no-pin"});
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_DOUBLE_EQ(*m->warmupS, 0.5);
    EXPECT_DOUBLE_EQ(*m->durationS, 2.0);
    EXPECT_EQ(*m->sysfsRoot, "/tmp/sys");
    EXPECT_TRUE(m->noPin);
    EXPECT_FALSE(m->allowThrottled);
    auto a = parse({"analyze", "--config", "c.yaml", "--results", "r.jsonl", "--allow-throttled"});
    ASSERT_TRUE(a.ok()) << a.error().message;
    EXPECT_TRUE(a->allowThrottled);
}

TEST(CliOptions, RejectsWhatItCannotRun) {
    EXPECT_FALSE(parse({}).ok());
    EXPECT_FALSE(parse({"explore", "--config", "c"}).ok());
    EXPECT_FALSE(parse({"predict"}).ok());
    EXPECT_FALSE(parse({"measure", "--config", "c"}).ok());  // no --results
    auto bad = parse({"predict", "--config", "c", "--frobnicate"});
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("--frobnicate"), std::string::npos);
    EXPECT_FALSE(parse({"measure", "--config", "c", "--results", "r", "--duration", "-1"}).ok());
    EXPECT_FALSE(parse({"predict", "--config"}).ok());
    EXPECT_FALSE(parse({"predict", "--config", "c", "--allow-throttled"}).ok());
}

}  // namespace
}  // namespace dse
