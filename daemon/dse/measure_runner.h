#pragma once
// The measurement loop of `slam-dse measure`: for each configuration not yet
// in the results log, apply it, start the workload, wait the warm-up, then
// for the set duration count frames and sample power, frequency and
// temperature; stop the workload and append the record. The log makes the
// exploration resumable. Borrowed collaborators must outlive the runner.
// Bound to one thread.

#include <vector>

#include "dse/board_monitor.h"
#include "dse/design_point.h"
#include "dse/policy_hook.h"
#include "dse/mapping_set.h"
#include "dse/power_source.h"
#include "dse/results_log.h"
#include "dse/workload.h"
#include "kpn/result.h"

namespace dse {

struct MeasureTiming {
    double warmupS = 10.0;
    double durationS = 60.0;
    double sampleIntervalS = 0.5;
};

class MeasureRunner {
public:
    MeasureRunner(ConfigurationApplier& applier, PowerSource& power, Workload& workload,
                  const BoardMonitor& monitor, const MappingSet& mappings, MeasureTiming timing);

    // Measures every configuration missing from `log`; returns how many it measured.
    kpn::Result<int> run(const std::vector<Configuration>& configs, ResultsLog& log);

    kpn::Result<MeasuredRecord> measureOne(const Configuration& config);

private:
    ConfigurationApplier& applier_;
    PowerSource& power_;
    Workload& workload_;
    const BoardMonitor& monitor_;
    const MappingSet& mappings_;
    MeasureTiming timing_;
};

}  // namespace dse
