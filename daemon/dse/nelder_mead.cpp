#include "dse/nelder_mead.h"

#include <algorithm>
#include <numeric>

namespace dse {

namespace {

std::vector<double> blend(const std::vector<double>& a, const std::vector<double>& b, double t) {
    // a + t * (b - a)
    std::vector<double> r(a.size());
    for (size_t i = 0; i < a.size(); ++i) r[i] = a[i] + t * (b[i] - a[i]);
    return r;
}

}  // namespace

NelderMeadResult minimizeNelderMead(const std::function<double(const std::vector<double>&)>& f,
                                    std::vector<double> x0, const NelderMeadOptions& options) {
    const size_t n = x0.size();
    std::vector<std::vector<double>> simplex(n + 1, x0);
    for (size_t i = 0; i < n; ++i) simplex[i + 1][i] += options.initialStep;
    std::vector<double> values(n + 1);
    int evals = 0;
    auto eval = [&](const std::vector<double>& x) {
        ++evals;
        return f(x);
    };
    for (size_t i = 0; i <= n; ++i) values[i] = eval(simplex[i]);

    std::vector<size_t> order(n + 1);
    while (evals < options.maxEvaluations) {
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(),
                         [&](size_t a, size_t b) { return values[a] < values[b]; });
        const size_t best = order.front(), worst = order.back(), second = order[n - 1];
        if (values[worst] - values[best] <= options.tolerance) break;

        std::vector<double> centroid(n, 0.0);
        for (size_t k = 0; k < n; ++k)
            for (size_t i = 0; i < n; ++i) centroid[i] += simplex[order[k]][i] / n;

        const std::vector<double> reflected = blend(centroid, simplex[worst], -1.0);
        const double fr = eval(reflected);
        if (fr < values[best]) {
            const std::vector<double> expanded = blend(centroid, simplex[worst], -2.0);
            const double fe = eval(expanded);
            if (fe < fr) {
                simplex[worst] = expanded;
                values[worst] = fe;
            } else {
                simplex[worst] = reflected;
                values[worst] = fr;
            }
            continue;
        }
        if (fr < values[second]) {
            simplex[worst] = reflected;
            values[worst] = fr;
            continue;
        }
        const bool outside = fr < values[worst];
        const std::vector<double> contracted =
            outside ? blend(centroid, reflected, 0.5) : blend(centroid, simplex[worst], 0.5);
        const double fc = eval(contracted);
        if (fc < (outside ? fr : values[worst])) {
            simplex[worst] = contracted;
            values[worst] = fc;
            continue;
        }
        for (size_t k = 1; k <= n; ++k) {
            const size_t idx = order[k];
            simplex[idx] = blend(simplex[best], simplex[idx], 0.5);
            values[idx] = eval(simplex[idx]);
        }
    }
    const size_t best =
        static_cast<size_t>(std::min_element(values.begin(), values.end()) - values.begin());
    return {simplex[best], values[best], evals};
}

}  // namespace dse
