#pragma once
// Loads the three model files a DseConfig names into a PerformanceModel.

#include "dse/dse_config.h"
#include "dse/performance_model.h"
#include "kpn/result.h"

namespace dse {

kpn::Result<PerformanceModel> loadPerformanceModel(const DseConfig& config);

}  // namespace dse
