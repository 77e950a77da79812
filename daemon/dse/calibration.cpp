#include "dse/calibration.h"

#include <algorithm>
#include <cmath>

#include "dse/nelder_mead.h"

namespace dse {

namespace {

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> parts;
    size_t start = 0;
    for (size_t dot = s.find('.'); dot != std::string::npos; dot = s.find('.', start)) {
        parts.push_back(s.substr(start, dot - start));
        start = dot + 1;
    }
    parts.push_back(s.substr(start));
    return parts;
}

// Box bounds through x = lo + (hi - lo) * (sin(u) + 1) / 2, so the simplex
// moves freely in u and never leaves [lo, hi].
double toBounded(double u, const FreeParameter& p) {
    return p.min + (p.max - p.min) * (std::sin(u) + 1.0) / 2.0;
}
double toFree(double x, const FreeParameter& p) {
    const double t = std::clamp(2.0 * (x - p.min) / (p.max - p.min) - 1.0, -1.0, 1.0);
    return std::asin(t);
}

}  // namespace

kpn::Result<double*> parameterSlot(PerformanceModel& model, const std::string& name) {
    const auto parts = split(name);
    PlatformModel& pm = model.mutablePlatform();
    ServiceTimes& st = model.mutableServiceTimes();
    if (parts.size() == 1 && parts[0] == "static_power_w") return &pm.staticPowerW;
    if (parts.size() == 1 && parts[0] == "keyframe_ratio") return &st.keyframeRatio;
    if (parts.size() == 3 && parts[0] == "core_types") {
        auto it = pm.coreTypes.find(parts[1]);
        if (it == pm.coreTypes.end())
            return kpn::Error("parameter '" + name + "': unknown core type '" + parts[1] + "'");
        CoreType& t = it->second;
        if (parts[2] == "capacity") return &t.capacity;
        if (parts[2] == "mem_fraction") return &t.memFraction;
        if (parts[2] == "dyn_scale") return &t.dynScale;
        if (parts[2] == "dyn_coeff_uw_per_mhz_v2") return &t.dynCoeffUwPerMhzV2;
    }
    if (parts.size() == 3 && parts[0] == "processes") {
        auto it = st.processes.find(parts[1]);
        if (it == st.processes.end())
            return kpn::Error("parameter '" + name + "': unknown process '" + parts[1] + "'");
        if (parts[2] == "ms_per_frame") return &it->second.msPerFrame;
        if (parts[2] == "ms_per_keyframe") return &it->second.msPerKeyframe;
    }
    return kpn::Error("parameter '" + name + "': not a model parameter (expected static_power_w, "
                      "keyframe_ratio, core_types.<t>.<field> or processes.<p>.<field>)");
}

kpn::Result<std::vector<Residual>> evaluateResiduals(
    const PerformanceModel& model, const std::vector<CalibrationPoint>& points) {
    std::vector<Residual> out;
    for (const auto& pt : points) {
        if (pt.mapping.empty()) {
            auto w = model.powerWithBusyCores(pt.busyCores, pt.freqMhz);
            if (!w) return kpn::Error(w.error()).context("calibration point '" + pt.name + "'");
            if (pt.powerW) out.push_back({pt.name, "power_w", *pt.powerW, *w, pt.weight});
            continue;
        }
        auto p = model.predict({pt.mapping, pt.freqMhz});
        if (!p) return kpn::Error(p.error()).context("calibration point '" + pt.name + "'");
        if (pt.fps) out.push_back({pt.name, "fps", *pt.fps, p->fps, pt.weight});
        if (pt.powerW) out.push_back({pt.name, "power_w", *pt.powerW, p->powerW, pt.weight});
    }
    return out;
}

kpn::Result<CalibrationResult> calibrate(PerformanceModel& model,
                                         const std::vector<CalibrationPoint>& points,
                                         const std::vector<FreeParameter>& free) {
    std::vector<double*> slots;
    std::vector<double> u0;
    for (const auto& p : free) {
        if (!(p.max > p.min))
            return kpn::Error("parameter '" + p.name + "': expected min < max");
        auto slot = parameterSlot(model, p.name);
        if (!slot) return slot.error();
        slots.push_back(*slot);
        u0.push_back(toFree(**slot, p));
    }
    auto apply = [&](const std::vector<double>& u) {
        for (size_t i = 0; i < slots.size(); ++i) *slots[i] = toBounded(u[i], free[i]);
    };
    auto cost = [&](const std::vector<double>& u) {
        apply(u);
        auto r = evaluateResiduals(model, points);
        if (!r) return 1e30;
        double c = 0.0;
        for (const auto& res : *r) c += res.weight * res.relative() * res.relative();
        return std::isfinite(c) ? c : 1e30;
    };
    // Check the points once before fitting so a bad point is an error, not 1e30.
    {
        auto r = evaluateResiduals(model, points);
        if (!r) return r.error();
    }
    CalibrationResult result;
    std::vector<double> u = u0;
    double best = cost(u);
    // Restarts rebuild a collapsed simplex around the best point so far.
    for (int round = 0; round < 6 && !free.empty(); ++round) {
        NelderMeadOptions opt;
        opt.initialStep = round == 0 ? 0.4 : 0.15;
        auto nm = minimizeNelderMead(cost, u, opt);
        result.evaluations += nm.evaluations;
        const bool improved = nm.value < best - 1e-15;
        if (nm.value <= best) {
            best = nm.value;
            u = nm.x;
        }
        if (!improved && round > 0) break;
    }
    apply(u);
    result.cost = best;
    for (size_t i = 0; i < free.size(); ++i) result.values.emplace_back(free[i].name, *slots[i]);
    auto r = evaluateResiduals(model, points);
    if (!r) return r.error();
    result.residuals = std::move(*r);
    return result;
}

}  // namespace dse
