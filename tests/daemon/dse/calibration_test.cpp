#include "dse/calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dse/dse_config.h"
#include "dse/model_loader.h"
#include "test_model.h"

namespace dse {
namespace {

TEST(Calibration, RecoversKnownParametersFromExactSyntheticPoints) {
    auto truth = makeTestModel();
    ASSERT_TRUE(truth.ok());
    std::vector<CalibrationPoint> points;
    for (int big : {1000, 2000}) {
        CalibrationPoint p;
        p.name = "m@" + std::to_string(big);
        p.mapping = "m";
        p.freqMhz = {{"big", big}, {"little", 1000}};
        auto pred = truth->predict({"m", p.freqMhz});
        ASSERT_TRUE(pred.ok());
        p.fps = pred->fps;
        p.powerW = pred->powerW;
        points.push_back(p);
    }
    CalibrationPoint idle;
    idle.name = "idle";
    idle.powerW = 1.0;
    points.push_back(idle);

    auto model = makeTestModel();
    ASSERT_TRUE(model.ok());
    model->mutablePlatform().staticPowerW = 1.6;
    model->mutablePlatform().coreTypes["a15"].memFraction = 0.05;
    model->mutableServiceTimes().processes["K"].msPerKeyframe = 60.0;
    const std::vector<FreeParameter> free = {{"static_power_w", 0.5, 3.0},
                                             {"core_types.a15.mem_fraction", 0.0, 0.9},
                                             {"processes.K.ms_per_keyframe", 10.0, 200.0}};
    auto r = calibrate(*model, points, free);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_NEAR(model->platform().staticPowerW, 1.0, 1e-4);
    EXPECT_NEAR(model->platform().coreTypes.at("a15").memFraction, 0.25, 1e-4);
    EXPECT_NEAR(model->serviceTimes().processes.at("K").msPerKeyframe, 40.0, 1e-3);
    for (const auto& res : r->residuals) EXPECT_LT(std::abs(res.relative()), 1e-5) << res.point;
}

TEST(Calibration, UnknownParameterIsAnError) {
    auto model = makeTestModel();
    ASSERT_TRUE(model.ok());
    auto r = calibrate(*model, {}, {{"core_types.a15.speed", 0, 1}});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("core_types.a15.speed"), std::string::npos);
}

// The shipped XU4 calibration: the fitted model reproduces each published
// point exactly within the residual the calibration reports for it, the
// fitted values stay inside their bounds, and the frame rate of the map3
// points the profiles come from is within 5 %.
TEST(Calibration, Xu4ReproducesItsPointsWithinTheReportedResiduals) {
    auto cfg = loadDseConfig(std::string(KPNSLAM_SOURCE_DIR) +
                             "/config/platforms/odroid-xu4-dse.yaml");
    ASSERT_TRUE(cfg.ok()) << cfg.error().message;
    auto model = loadPerformanceModel(*cfg);
    ASSERT_TRUE(model.ok()) << model.error().message;
    auto r = calibrate(*model, cfg->calibrationPoints, cfg->freeParameters);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->values.size(), cfg->freeParameters.size());
    for (size_t i = 0; i < r->values.size(); ++i) {
        EXPECT_GE(r->values[i].second, cfg->freeParameters[i].min);
        EXPECT_LE(r->values[i].second, cfg->freeParameters[i].max);
    }
    size_t k = 0;
    for (const auto& pt : cfg->calibrationPoints) {
        double fps = 0, power = 0;
        if (pt.mapping.empty()) {
            auto w = model->powerWithBusyCores(pt.busyCores, pt.freqMhz);
            ASSERT_TRUE(w.ok());
            power = *w;
        } else {
            auto p = model->predict({pt.mapping, pt.freqMhz});
            ASSERT_TRUE(p.ok());
            fps = p->fps;
            power = p->powerW;
        }
        if (pt.fps) {
            ASSERT_LT(k, r->residuals.size());
            EXPECT_EQ(r->residuals[k].quantity, "fps");
            EXPECT_LE(std::abs(fps - *pt.fps), std::abs(r->residuals[k].absolute()) + 1e-9)
                << pt.name;
            if (pt.mapping == "map3") {
                EXPECT_LT(std::abs(r->residuals[k].relative()), 0.05) << pt.name;
            }
            ++k;
        }
        if (pt.powerW) {
            ASSERT_LT(k, r->residuals.size());
            EXPECT_EQ(r->residuals[k].quantity, "power_w");
            EXPECT_LE(std::abs(power - *pt.powerW), std::abs(r->residuals[k].absolute()) + 1e-9)
                << pt.name;
            ++k;
        }
    }
    EXPECT_EQ(k, r->residuals.size());
    // Deterministic: a second fit from the same start lands on the same values.
    auto again = loadPerformanceModel(*cfg);
    ASSERT_TRUE(again.ok());
    auto r2 = calibrate(*again, cfg->calibrationPoints, cfg->freeParameters);
    ASSERT_TRUE(r2.ok());
    for (size_t i = 0; i < r->values.size(); ++i)
        EXPECT_EQ(r->values[i].second, r2->values[i].second);
}

}  // namespace
}  // namespace dse
