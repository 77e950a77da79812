#pragma once
// A small hand-checkable model for the tests: a15 (capacity 1024, m 0.25,
// 100 uW/MHz/V^2, 1.0 V @ 1000, 1.2 V @ 2000), a7 (512, m 0.5, 50, 1.0 V @
// 1000), static 1 W; reference 1024 @ 2000 MHz, keyframe ratio 0.5; processes
// A 10 ms/frame, B 20 ms/frame, K 40 ms/keyframe; mapping m: A cpu4, B cpu5,
// B2 (B) cpu0, K cpu6. At 1000/1000 MHz: A 17.5 ms, B 35/2, B2 60/2, K 35 ms,
// so fps = 1000/35 and P = 1 + 0.5*0.1 + 0.5*0.1 + 0.1 + (30/35)*0.05.

#include "dse/performance_model.h"

namespace dse {

inline kpn::Result<PerformanceModel> makeTestModel() {
    PlatformModel pm;
    pm.name = "test";
    pm.staticPowerW = 1.0;
    pm.coreTypes["a15"] = {"a15", 1024, 0.25, 100, 1.0, {{1000, 1.0}, {2000, 1.2}}};
    pm.coreTypes["a7"] = {"a7", 512, 0.5, 50, 1.0, {{1000, 1.0}}};
    pm.clusters = {{"big", "a15", {4, 5, 6, 7}, "policy4"}, {"little", "a7", {0, 1, 2, 3}, "policy0"}};
    ServiceTimes st;
    st.source = "slam-bench";
    st.referenceMachine = "test";
    st.referenceCapacity = 1024;
    st.referenceMhz = 2000;
    st.keyframeRatio = 0.5;
    st.processes = {{"A", {10, 0}}, {"B", {20, 0}}, {"K", {0, 40}}};
    MappingSet ms;
    ms.mappings["m"] = {"m", {{"A", "A", 4}, {"B", "B", 5}, {"B2", "B", 0}, {"K", "K", 6}}};
    return PerformanceModel::create(pm, st, ms);
}

}  // namespace dse
