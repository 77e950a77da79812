#include "dse/report.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "dse/fps_power_plot.h"

namespace dse {

std::string formatCalibration(const CalibrationResult& r) {
    std::string s = "| parameter | fitted value |\n|---|---|\n";
    char buf[256];
    for (const auto& [name, v] : r.values) {
        std::snprintf(buf, sizeof(buf), "| %s | %.4f |\n", name.c_str(), v);
        s += buf;
    }
    s += "\n| point | quantity | observed | model | residual | relative | fitted |\n"
         "|---|---|---|---|---|---|---|\n";
    for (const auto& x : r.residuals) {
        std::snprintf(buf, sizeof(buf), "| %s | %s | %.2f | %.2f | %+.2f | %+.1f %% | %s |\n",
                      x.point.c_str(), x.quantity.c_str(), x.observed, x.predicted, x.absolute(),
                      100.0 * x.relative(), x.fitted() ? "yes" : "no (reported only)");
        s += buf;
    }
    std::snprintf(buf, sizeof(buf),
                  "\nweighted sum of squared relative residuals: %.5f (%d model evaluations)\n",
                  r.cost, r.evaluations);
    return s + buf;
}

std::string formatReport(const Analysis& a, const DseConfig& config) {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "## All %zu points (battery %.0f mAh %.1f V, motors %.0f W)\n\n",
                  a.points.size(), config.flight.capacityAh * 1000.0, config.flight.voltageV,
                  config.flight.motorPowerW);
    std::string s = buf;
    s += formatAllPoints(a, config.box);
    std::snprintf(buf, sizeof(buf), "\n## Pareto front (%zu points, %zu inside %.0f-%.0f fps, "
                  "%.1f-%.1f W)\n\n", a.front.size(), a.frontInBox.size(), config.box.minFps,
                  config.box.maxFps, config.box.minPowerW, config.box.maxPowerW);
    s += buf;
    if (a.throttled > 0) {
        std::snprintf(buf, sizeof(buf),
                      a.throttledAllowed
                          ? "%zu of the points were measured throttled (the board did not hold "
                            "their frequencies); --allow-throttled lets them into the front and "
                            "the choice.\n\n"
                          : "%zu of the points were measured throttled (the board did not hold "
                            "their frequencies): they are left out of the front and the choice "
                            "(--allow-throttled keeps them).\n\n",
                      a.throttled);
        s += buf;
    }
    s += formatFront(a, config.box);
    std::snprintf(buf, sizeof(buf),
                  "\n## Chosen profiles (fastest in the box, then steps of >= %.0f s more flight)"
                  "\n\n", config.choice.minFlightGainS);
    s += buf;
    s += formatTableII(a);
    return s;
}

std::string formatCsv(const Analysis& a, const DseConfig& config) {
    std::string s = "mapping";
    if (!a.points.empty())
        for (const auto& [cluster, mhz] : a.points[0].config.freqMhz) {
            s += ',';
            s += cluster;
            s += "_mhz";
        }
    s += ",fps,power_w,flight_s,pareto,in_box,profile,throttled\n";
    for (size_t i = 0; i < a.points.size(); ++i) {
        const auto& p = a.points[i];
        s += p.config.mapping;
        for (const auto& [cluster, mhz] : p.config.freqMhz) {
            s += ',';
            s += std::to_string(mhz);
        }
        bool front = false;
        for (size_t j : a.front) front = front || j == i;
        std::string profile;
        for (size_t k = 0; k < a.chosen.size(); ++k)
            if (a.chosen[k] == i && k < a.chosenNames.size()) profile = a.chosenNames[k];
        char buf[160];
        std::snprintf(buf, sizeof(buf), ",%.4f,%.4f,%.1f,%d,%d,%s,%d\n", p.fps, p.powerW,
                      a.flightS[i], front ? 1 : 0, config.box.contains(p) ? 1 : 0,
                      profile.c_str(), p.throttled ? 1 : 0);
        s += buf;
    }
    return s;
}

ProfileSet chosenProfiles(const Analysis& a, const PlatformModel& platform) {
    ProfileSet set = profileSetFor(platform);
    for (size_t k = 0; k < a.chosen.size() && k < a.chosenNames.size(); ++k) {
        const auto& p = a.points[a.chosen[k]];
        Profile prof;
        prof.name = a.chosenNames[k];
        prof.mapping = p.config.mapping;
        for (const auto& [cluster, mhz] : p.config.freqMhz)
            prof.freqKhz[cluster] = static_cast<long long>(mhz) * 1000;
        prof.expectedFps = std::round(p.fps * 100.0) / 100.0;
        prof.expectedPowerW = std::round(p.powerW * 100.0) / 100.0;
        set.profiles.push_back(std::move(prof));
    }
    return set;
}

std::string profilesComment(const PlatformModel& platform, const DseConfig& config,
                            const Provenance& provenance) {
    std::string s = "Power profiles for " + platform.name + ", as slamd's governor chooses among them.\n"
                    "Format version 1 (docs/profiles.md). Written by slam-dse (" + provenance.how +
                    ") from\n" + config.file + " (exploration and choice rule: docs/dse.md).\n";
    if (!provenance.regenerate.empty())
        s += "Regenerate this file with\n  " + provenance.regenerate + "\n";
    return s + provenance.note;
}

std::string commandLine(const std::vector<std::string>& args) {
    static const std::string kPlain = "/._-+=:,@%";
    std::string s;
    for (const auto& a : args) {
        bool plain = !a.empty();
        for (char c : a)
            plain = plain && (std::isalnum(static_cast<unsigned char>(c)) ||
                              kPlain.find(c) != std::string::npos);
        if (!s.empty()) s += ' ';
        if (plain) {
            s += a;
            continue;
        }
        s += '\'';
        for (char c : a) {
            if (c == '\'')
                s += "'\\''";
            else
                s += c;
        }
        s += '\'';
    }
    return s;
}

kpn::Status writeOutputs(const Analysis& a, const DseConfig& config,
                         const PlatformModel& platform, const Provenance& provenance,
                         const std::string& profilesPath, const std::string& plotPath,
                         const std::string& csvPath) {
    if (!profilesPath.empty()) {
        if (a.chosen.empty())
            return kpn::Error(profilesPath + ": no Pareto point lies inside the constraint box of " +
                              config.file + "; no profiles to write" +
                              (a.throttled > 0 && !a.throttledAllowed
                                   ? " (" + std::to_string(a.throttled) +
                                         " throttled points left out; --allow-throttled keeps "
                                         "them)"
                                   : std::string()));
        if (auto s = writeProfiles(profilesPath, chosenProfiles(a, platform),
                                   profilesComment(platform, config, provenance));
            !s)
            return s;
    }
    if (!plotPath.empty()) {
        if (auto s = savePlot(a, config.box, platform.name + ": " + provenance.how, plotPath); !s) return s;
    }
    if (!csvPath.empty()) {
        std::ofstream out(csvPath, std::ios::trunc);
        if (!out) return kpn::Error(csvPath + ": cannot open for writing");
        out << formatCsv(a, config);
        if (!out) return kpn::Error(csvPath + ": write failed");
    }
    return kpn::Status::success();
}

}  // namespace dse
