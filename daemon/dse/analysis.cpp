#include "dse/analysis.h"

#include <algorithm>
#include <cstdio>

namespace dse {

Analysis analyse(std::vector<DesignPoint> points, const ConstraintBox& box,
                 const FlightBudget& budget, const ChoiceRule& rule,
                 const std::vector<std::string>& names) {
    Analysis a;
    a.points = std::move(points);
    for (const auto& p : a.points) a.flightS.push_back(flightTimeSeconds(budget, p.powerW));
    for (const auto& p : a.points) a.throttled += p.throttled ? 1 : 0;
    a.throttledAllowed = rule.allowThrottled;
    a.front = paretoFront(a.points, eligiblePoints(a.points, rule));
    a.frontInBox = insideBox(a.points, a.front, box);
    a.chosen = chooseProfiles(a.points, box, budget, rule);
    for (size_t i = 0; i < a.chosen.size() && i < names.size(); ++i)
        a.chosenNames.push_back(names[i]);
    return a;
}

namespace {

std::string freqText(const Configuration& c) {
    std::string s;
    for (const auto& [cluster, mhz] : c.freqMhz) {
        char buf[48];
        std::snprintf(buf, sizeof(buf), "%s%.1f", s.empty() ? "" : " / ", mhz / 1000.0);
        s += buf;
    }
    return s;
}

std::string clusterHeader(const Configuration& c) {
    std::string s;
    for (const auto& [cluster, mhz] : c.freqMhz) s += (s.empty() ? "f_" : " / f_") + cluster;
    return s + " (GHz)";
}

std::string chosenName(const Analysis& a, size_t index) {
    for (size_t k = 0; k < a.chosen.size(); ++k)
        if (a.chosen[k] == index && k < a.chosenNames.size()) return a.chosenNames[k];
    return "";
}

std::string row(const Analysis& a, size_t i, const ConstraintBox& box) {
    const auto& p = a.points[i];
    const bool onFront = std::find(a.front.begin(), a.front.end(), i) != a.front.end();
    char buf[256];
    std::snprintf(buf, sizeof(buf), "| %-6s | %-22s | %6.2f | %6.2f | %s | %-6s | %-6s | %-7s |\n",
                  p.config.mapping.c_str(), freqText(p.config).c_str(), p.fps, p.powerW,
                  formatFlightTime(a.flightS[i]).c_str(), onFront ? "yes" : "",
                  box.contains(p) ? "yes" : "", chosenName(a, i).c_str());
    std::string s = buf;
    if (a.throttled > 0) {
        s.pop_back();  // the newline
        s += p.throttled ? " yes       |\n" : "           |\n";
    }
    return s;
}

std::string header(const Analysis& a) {
    const std::string freq = a.points.empty() ? "freq" : clusterHeader(a.points[0].config);
    char buf[256];
    std::snprintf(buf, sizeof(buf), "| %-6s | %-22s | %6s | %6s | %-5s | %-6s | %-6s | %-7s |\n",
                  "map", freq.c_str(), "fps", "W", "fly", "pareto", "in box", "profile");
    std::string s = buf;
    std::string rule = "|--------|------------------------|--------|--------|-------|--------|"
                       "--------|---------|\n";
    if (a.throttled > 0) {
        s.pop_back();
        s += " throttled |\n";
        rule.pop_back();
        rule += "-----------|\n";
    }
    return s + rule;
}

}  // namespace

std::string formatAllPoints(const Analysis& a, const ConstraintBox& box) {
    std::string s = header(a);
    for (size_t i = 0; i < a.points.size(); ++i) s += row(a, i, box);
    return s;
}

std::string formatFront(const Analysis& a, const ConstraintBox& box) {
    std::string s = header(a);
    for (size_t i : a.front) s += row(a, i, box);
    return s;
}

std::string formatTableII(const Analysis& a) {
    std::string s =
        "| Profile | Mapping | f_big (GHz) | f_LITTLE (GHz) | fps   | Power (W) | Flight time |\n"
        "|---------|---------|-------------|----------------|-------|-----------|-------------|\n";
    for (size_t k = 0; k < a.chosen.size(); ++k) {
        const auto& p = a.points[a.chosen[k]];
        auto mhz = [&](const char* c) {
            auto it = p.config.freqMhz.find(c);
            return it == p.config.freqMhz.end() ? 0.0 : it->second / 1000.0;
        };
        char buf[256];
        std::snprintf(buf, sizeof(buf), "| %-7s | %-7s | %11.1f | %14.1f | %5.2f | %9.2f | %11s |\n",
                      k < a.chosenNames.size() ? a.chosenNames[k].c_str() : "?",
                      p.config.mapping.c_str(), mhz("big"), mhz("little"), p.fps, p.powerW,
                      formatFlightTime(a.flightS[a.chosen[k]]).c_str());
        s += buf;
    }
    return s;
}

}  // namespace dse
