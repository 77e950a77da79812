#pragma once
// The analytic model of `slam-dse predict`. A process's reference service time
// is scaled to the core and frequency it runs on,
//     t = t_ref * (m + (1 - m) * f_ref / f) / (capacity / capacity_ref),
// with m the core type's memory-bound fraction; replicas share the frames
// round-robin (1/N each); a core's time per frame is the sum over the
// processes pinned to it; fps = 1 / (busiest core's time per frame); each
// core's utilisation is its time per frame times fps, and
//     P = P_static + sum_cores u * dyn_scale * C_dyn * f * V(f)^2.
// Owns copies of its inputs so that calibration can adjust them. Const
// member functions are thread-safe; the mutators are not.

#include <map>
#include <string>
#include <vector>

#include "dse/design_point.h"
#include "dse/mapping_set.h"
#include "dse/platform_model.h"
#include "dse/service_times.h"
#include "kpn/result.h"

namespace dse {

struct CoreLoad {
    int cpu = 0;
    double msPerFrame = 0.0;
    double utilisation = 0.0;
};

struct Prediction {
    double fps = 0.0;
    double powerW = 0.0;
    int busiestCpu = -1;
    std::vector<CoreLoad> cores;  // only cores with work
};

class PerformanceModel {
public:
    // Fails when a mapping names a process without service times.
    static kpn::Result<PerformanceModel> create(PlatformModel platform, ServiceTimes times,
                                                MappingSet mappings);

    kpn::Result<Prediction> predict(const Configuration& config) const;

    // Power with `busy` cores of each cluster 100 % loaded and the rest idle:
    // for the board-level anchors (idle, four A15 cores busy).
    kpn::Result<double> powerWithBusyCores(const std::map<std::string, int>& busy,
                                           const std::map<std::string, int>& freqMhz) const;

    // Milliseconds one frame costs `process` on a core of `type` at `mhz`.
    double serviceMs(const std::string& process, const CoreType& type, int mhz) const;

    const PlatformModel& platform() const { return platform_; }
    const ServiceTimes& serviceTimes() const { return times_; }
    const MappingSet& mappings() const { return mappings_; }
    PlatformModel& mutablePlatform() { return platform_; }
    ServiceTimes& mutableServiceTimes() { return times_; }

private:
    PerformanceModel(PlatformModel platform, ServiceTimes times, MappingSet mappings);

    kpn::Result<int> clusterMhz(const Cluster& cluster,
                                const std::map<std::string, int>& freqMhz) const;

    PlatformModel platform_;
    ServiceTimes times_;
    MappingSet mappings_;
};

}  // namespace dse
