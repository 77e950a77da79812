#pragma once
// A small, deterministic Nelder-Mead minimiser (standard coefficients 1, 2,
// 0.5, 0.5) for the few-parameter calibration fits. Derivative-free because
// the model's fps is a max() over cores, which has kinks. Reentrant.

#include <functional>
#include <vector>

namespace dse {

struct NelderMeadOptions {
    double initialStep = 0.1;  // per coordinate, in the caller's units
    int maxEvaluations = 20000;
    double tolerance = 1e-12;  // on the spread of f over the simplex
};

struct NelderMeadResult {
    std::vector<double> x;
    double value = 0.0;
    int evaluations = 0;
};

NelderMeadResult minimizeNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    std::vector<double> x0, const NelderMeadOptions& options);

}  // namespace dse
