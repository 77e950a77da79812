#pragma once
// Calibration of a PerformanceModel's free parameters against published or
// measured points by least squares over relative residuals (fps and watts
// weigh alike), minimised with Nelder-Mead inside box bounds. Every point's
// residual is reported, fitted or not; the fit is never forced.
// Free functions; not thread-safe on the same model.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dse/performance_model.h"
#include "kpn/result.h"

namespace dse {

// One observation: either a mapping run at frequencies (fps and/or power), or
// a board-level power anchor with `busyCores` per cluster fully loaded.
struct CalibrationPoint {
    std::string name;
    std::string mapping;                    // empty for a busy-cores anchor
    std::map<std::string, int> busyCores;   // used when mapping is empty
    std::map<std::string, int> freqMhz;
    std::optional<double> fps;
    std::optional<double> powerW;
    double weight = 1.0;
};

// A model parameter by dotted name: static_power_w, keyframe_ratio,
// core_types.<type>.{capacity,mem_fraction,dyn_scale,dyn_coeff_uw_per_mhz_v2},
// processes.<process>.{ms_per_frame,ms_per_keyframe}.
struct FreeParameter {
    std::string name;
    double min = 0.0;
    double max = 0.0;
};

struct Residual {
    std::string point;
    std::string quantity;  // "fps" or "power_w"
    double observed = 0.0;
    double predicted = 0.0;
    double weight = 1.0;  // 0: reported but not fitted

    bool fitted() const { return weight > 0.0; }

    double absolute() const { return predicted - observed; }
    double relative() const { return (predicted - observed) / observed; }
};

struct CalibrationResult {
    std::vector<std::pair<std::string, double>> values;  // fitted parameter values
    std::vector<Residual> residuals;
    double cost = 0.0;  // weighted sum of squared relative residuals
    int evaluations = 0;
};

kpn::Result<double*> parameterSlot(PerformanceModel& model, const std::string& name);

kpn::Result<std::vector<Residual>> evaluateResiduals(const PerformanceModel& model,
                                                     const std::vector<CalibrationPoint>& points);

// Fits `free` (starting from the model's current values, clamped into the
// bounds) and leaves the best values in `model`.
kpn::Result<CalibrationResult> calibrate(PerformanceModel& model,
                                         const std::vector<CalibrationPoint>& points,
                                         const std::vector<FreeParameter>& free);

}  // namespace dse
