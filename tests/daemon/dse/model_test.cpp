#include "dse/performance_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "dse/dse_config.h"
#include "dse/model_loader.h"
#include "dse/platform_model.h"
#include "test_model.h"

namespace dse {
namespace {

TEST(PerformanceModel, ScalesServiceTimesAndTakesTheBusiestCore) {
    auto model = makeTestModel();
    ASSERT_TRUE(model.ok()) << model.error().message;
    auto p = model->predict({"m", {{"big", 1000}, {"little", 1000}}});
    ASSERT_TRUE(p.ok()) << p.error().message;
    // Hand-computed in test_model.h.
    EXPECT_NEAR(p->fps, 1000.0 / 35.0, 1e-12);
    EXPECT_EQ(p->busiestCpu, 6);
    EXPECT_NEAR(p->powerW, 1.2 + 30.0 / 35.0 * 0.05, 1e-12);
    ASSERT_EQ(p->cores.size(), 4u);
    for (const auto& c : p->cores) {
        if (c.cpu == 0) {
            EXPECT_NEAR(c.msPerFrame, 30.0, 1e-12);
        }
        if (c.cpu == 4) {
            EXPECT_NEAR(c.utilisation, 0.5, 1e-12);
        }
    }
}

TEST(PerformanceModel, HigherFrequencyIsFasterAndCostsMore) {
    auto model = makeTestModel();
    ASSERT_TRUE(model.ok());
    auto slow = model->predict({"m", {{"big", 1000}, {"little", 1000}}});
    auto fast = model->predict({"m", {{"big", 2000}, {"little", 1000}}});
    ASSERT_TRUE(slow.ok() && fast.ok());
    EXPECT_GT(fast->fps, slow->fps);
    EXPECT_GT(fast->powerW, slow->powerW);
    // At the reference frequency the A15 runs the reference time exactly.
    const CoreType& a15 = model->platform().coreTypes.at("a15");
    EXPECT_NEAR(model->serviceMs("A", a15, 2000), 10.0, 1e-12);
}

TEST(PerformanceModel, ErrorsNameWhatIsWrong) {
    auto model = makeTestModel();
    ASSERT_TRUE(model.ok());
    auto unknown = model->predict({"nope", {{"big", 1000}, {"little", 1000}}});
    ASSERT_FALSE(unknown.ok());
    EXPECT_NE(unknown.error().message.find("nope"), std::string::npos);
    auto badFreq = model->predict({"m", {{"big", 1500}, {"little", 1000}}});
    ASSERT_FALSE(badFreq.ok());
    EXPECT_NE(badFreq.error().message.find("1500 MHz"), std::string::npos);
    auto missing = model->predict({"m", {{"big", 1000}}});
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("little"), std::string::npos);
}

TEST(PerformanceModel, BusyCoreAnchors) {
    auto model = makeTestModel();
    ASSERT_TRUE(model.ok());
    auto idle = model->powerWithBusyCores({}, {});
    ASSERT_TRUE(idle.ok());
    EXPECT_DOUBLE_EQ(*idle, 1.0);
    auto two = model->powerWithBusyCores({{"big", 2}}, {{"big", 2000}});
    ASSERT_TRUE(two.ok());
    EXPECT_NEAR(*two, 1.0 + 2 * 100e-6 * 2000 * 1.2 * 1.2, 1e-12);
    EXPECT_FALSE(model->powerWithBusyCores({{"big", 5}}, {{"big", 2000}}).ok());
}

TEST(PlatformModel, ShippedXu4LoadsWithTheCheckedFacts) {
    auto pm = loadPlatformModel(std::string(KPNSLAM_SOURCE_DIR) + "/config/platforms/odroid-xu4.yaml");
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    const CoreType& a15 = pm->coreTypes.at("a15");
    const CoreType& a7 = pm->coreTypes.at("a7");
    EXPECT_EQ(a15.capacity, 1024);
    EXPECT_EQ(a7.capacity, 539);
    EXPECT_EQ(a15.dynCoeffUwPerMhzV2, 310);
    EXPECT_EQ(a7.dynCoeffUwPerMhzV2, 90);
    EXPECT_DOUBLE_EQ(*a15.voltage(2000), 1.3125);
    EXPECT_DOUBLE_EQ(*a15.voltage(800), 0.925);
    EXPECT_DOUBLE_EQ(*a7.voltage(1400), 1.25);
    EXPECT_EQ(a15.voltsByMhz.size(), 7u);  // 0.8 .. 2.0 step 0.2
    EXPECT_EQ(a7.voltsByMhz.size(), 4u);   // 0.8 .. 1.4 step 0.2
    ASSERT_NE(pm->clusterOfCpu(5), nullptr);
    EXPECT_EQ(pm->clusterOfCpu(5)->name, "big");
    EXPECT_EQ(pm->clusterOfCpu(2)->cpufreqPolicy, "policy0");
}

TEST(PlatformModel, BadValuesNameFileAndKey) {
    const std::string path = ::testing::TempDir() + "/bad_platform.yaml";
    std::ofstream(path) << "version: 1\nname: x\nstatic_power_w: 1\ncore_types:\n"
                           "  a: {capacity: 1024, mem_fraction: 1.5, dyn_coeff_uw_per_mhz_v2: 1,"
                           " dvfs_volts: {1000: 1.0}}\nclusters:\n"
                           "  big: {core_type: a, cpus: [0], cpufreq_policy: policy0}\n";
    auto pm = loadPlatformModel(path);
    ASSERT_FALSE(pm.ok());
    EXPECT_NE(pm.error().message.find(path), std::string::npos);
    EXPECT_NE(pm.error().message.find("core_types.a.mem_fraction"), std::string::npos)
        << pm.error().message;
    std::ofstream(path) << "version: 1\nname: x\nstatic_power_w: 1\nstatic_pwer: 2\n";
    auto typo = loadPlatformModel(path);
    ASSERT_FALSE(typo.ok());
    EXPECT_NE(typo.error().message.find("static_pwer': unknown key"), std::string::npos)
        << typo.error().message;
}

TEST(ModelLoader, ShippedXu4ConfigExploresEightyFourConfigurations) {
    auto cfg = loadDseConfig(std::string(KPNSLAM_SOURCE_DIR) +
                             "/config/platforms/odroid-xu4-dse.yaml");
    ASSERT_TRUE(cfg.ok()) << cfg.error().message;
    EXPECT_EQ(cfg->explore.configurations().size(), 84u);
    auto model = loadPerformanceModel(*cfg);
    ASSERT_TRUE(model.ok()) << model.error().message;
    for (const auto& c : cfg->explore.configurations()) {
        auto p = model->predict(c);
        ASSERT_TRUE(p.ok()) << c.key() << ": " << p.error().message;
        EXPECT_GT(p->fps, 0.0);
        EXPECT_GT(p->powerW, model->platform().staticPowerW - 1e-12);
    }
    EXPECT_EQ(model->mappings().find("map3")->replicas("T"), 3);
    EXPECT_EQ(model->mappings().find("map2")->replicas("LM"), 2);
    EXPECT_EQ(model->mappings().find("map1")->replicas("T"), 1);
}

// The explored space is listed in full by configurations(): one beyond
// kMaxExploreConfigurations (here 3 mappings x 300 x 300 x 2 frequencies) is
// refused at load instead of asking for the memory, and a mapping or a
// frequency listed twice (which would measure a configuration twice) too.
TEST(ModelLoader, AnExploredSpaceTooLargeOrWithRepeatsIsAnError) {
    const std::string src = std::string(KPNSLAM_SOURCE_DIR) + "/config/platforms/";
    std::string text;
    {
        std::ifstream in(src + "odroid-xu4-dse.yaml");
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    for (const char* k : {"platform: ", "service_times: ", "mappings: "}) {
        const auto at = text.find(std::string("\n") + k);
        ASSERT_NE(at, std::string::npos) << k;
        text.insert(at + 1 + std::string(k).size(), src);
    }
    const auto from = text.find("explore:\n"), to = text.find("\n\n", from);
    ASSERT_NE(from, std::string::npos);
    auto withExplore = [&](const std::string& explore) {
        const std::string path = ::testing::TempDir() + "/dse_explore.yaml";
        std::ofstream(path) << text.substr(0, from) << explore << text.substr(to);
        return std::make_pair(path, loadDseConfig(path));
    };
    auto [okPath, ok] = withExplore("explore:\n  mappings: [map1, map3]\n  freq_mhz: {big: [800, 2000]}\n");
    ASSERT_TRUE(ok.ok()) << ok.error().message;
    EXPECT_EQ(ok->explore.configurations().size(), 4u);

    std::string many = "[";
    for (int f = 1; f <= 300; ++f) many += (f > 1 ? ", " : "") + std::to_string(f);
    many += "]";
    auto [bigPath, big] = withExplore("explore:\n  mappings: [map1, map2, map3]\n  freq_mhz:\n    a: " + many +
                                      "\n    b: " + many + "\n    c: [800, 1000]\n");
    ASSERT_FALSE(big.ok());
    EXPECT_NE(big.error().message.find(bigPath + ": key 'explore': at most 100000 configurations"),
              std::string::npos)
        << big.error().message;
    EXPECT_NE(big.error().message.find("exceeds that at cluster 'b'"), std::string::npos) << big.error().message;

    auto [mapPath, twiceMap] = withExplore("explore:\n  mappings: [map1, map1]\n  freq_mhz: {big: [800]}\n");
    ASSERT_FALSE(twiceMap.ok());
    EXPECT_NE(twiceMap.error().message.find("key 'explore.mappings': each mapping once ('map1' is listed twice)"),
              std::string::npos)
        << twiceMap.error().message;
    auto [freqPath, twiceFreq] =
        withExplore("explore:\n  mappings: [map1]\n  freq_mhz: {big: [800, 1000, 800]}\n");
    ASSERT_FALSE(twiceFreq.ok());
    EXPECT_NE(twiceFreq.error().message.find("key 'explore.freq_mhz.big': each frequency once (800 MHz"),
              std::string::npos)
        << twiceFreq.error().message;
}

TEST(ModelLoader, MissingModelFileNamesTheConfigAndItsKey) {
    const std::string src = std::string(KPNSLAM_SOURCE_DIR) + "/config/platforms/";
    const std::string path = ::testing::TempDir() + "/dse_missing_times.yaml";
    std::ofstream(path) << "version: 1\nplatform: " << src << "odroid-xu4.yaml\n"
                        << "service_times: no-such-times.yaml\nmappings: " << src
                        << "odroid-xu4-mappings.yaml\n";
    auto cfg = loadDseConfig(path);
    ASSERT_FALSE(cfg.ok());
    EXPECT_NE(cfg.error().message.find(path + ": key 'service_times': no such file '" +
                                       ::testing::TempDir()),
              std::string::npos)
        << cfg.error().message;
    EXPECT_NE(cfg.error().message.find("no-such-times.yaml'"), std::string::npos)
        << cfg.error().message;
}

}  // namespace
}  // namespace dse
