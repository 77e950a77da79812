#include "dse/dse_config.h"

#include <algorithm>
#include <filesystem>
#include <functional>

#include "dse/yaml_fields.h"

namespace dse {

std::vector<Configuration> ExploreSpace::configurations() const {
    std::vector<Configuration> out;
    for (const auto& m : mappings) {
        std::vector<Configuration> partial{{m, {}}};
        for (const auto& [cluster, freqs] : freqMhz) {
            std::vector<Configuration> next;
            for (const auto& c : partial)
                for (int f : freqs) {
                    Configuration x = c;
                    x.freqMhz[cluster] = f;
                    next.push_back(std::move(x));
                }
            partial = std::move(next);
        }
        out.insert(out.end(), partial.begin(), partial.end());
    }
    return out;
}

namespace {

using Reader = std::function<kpn::Status(const YAML::Node&, const YamlWhere&)>;

// Runs `read` on a required (or, when absent and optional, skipped) section.
kpn::Status section(const YAML::Node& parent, const YamlWhere& where, const char* key,
                    bool required, const Reader& read) {
    YAML::Node n = parent[key];
    if (!n) return required ? kpn::Status(where.child(key).error("missing")) : kpn::Status();
    return read(n, where.child(key));
}

kpn::Status readNumber(const YAML::Node& parent, const YamlWhere& where, const char* key,
                       double* dst, double lo, double hi, bool required) {
    return section(parent, where, key, required, [&](const YAML::Node& n, const YamlWhere& w) {
        auto v = readDoubleIn(n, w, lo, hi);
        if (!v) return kpn::Status(v.error());
        *dst = *v;
        return kpn::Status();
    });
}

kpn::Status readText(const YAML::Node& parent, const YamlWhere& where, const char* key,
                     std::string* dst, bool required) {
    return section(parent, where, key, required, [&](const YAML::Node& n, const YamlWhere& w) {
        auto v = readString(n, w);
        if (!v) return kpn::Status(v.error());
        *dst = *v;
        return kpn::Status();
    });
}

kpn::Status readRange(const YAML::Node& n, const YamlWhere& w, double* lo, double* hi) {
    if (!n.IsSequence() || n.size() != 2) return w.error("expected [min, max]");
    auto a = readDouble(n[0], w);
    if (!a) return a.error();
    auto b = readDouble(n[1], w);
    if (!b) return b.error();
    if (!(*a <= *b)) return w.error("expected min <= max");
    *lo = *a;
    *hi = *b;
    return kpn::Status();
}

kpn::Result<std::map<std::string, int>> readClusterInts(const YAML::Node& n, const YamlWhere& w,
                                                        long long lo, long long hi) {
    if (!n.IsMap()) return w.error("expected a map cluster -> integer");
    std::map<std::string, int> out;
    for (const auto& kv : n) {
        auto v = readInt(kv.second, w.child(kv.first.Scalar()), lo, hi);
        if (!v) return v.error();
        out[kv.first.Scalar()] = static_cast<int>(*v);
    }
    return out;
}

kpn::Status readFlight(const YAML::Node& n, const YamlWhere& w, FlightBudget* f) {
    auto k = checkKeys(n, w, {"battery_mah", "battery_v", "motor_power_w"});
    if (!k) return k;
    double mah = f->capacityAh * 1000.0;
    if (auto s = readNumber(n, w, "battery_mah", &mah, 1.0, 1e6, true); !s) return s;
    f->capacityAh = mah / 1000.0;
    if (auto s = readNumber(n, w, "battery_v", &f->voltageV, 0.1, 1000.0, true); !s) return s;
    return readNumber(n, w, "motor_power_w", &f->motorPowerW, 0.0, 1e5, true);
}

kpn::Status readExplore(const YAML::Node& n, const YamlWhere& w, ExploreSpace* e) {
    auto k = checkKeys(n, w, {"mappings", "freq_mhz"});
    if (!k) return k;
    auto maps = requireChild(n, w, "mappings");
    if (!maps) return maps.error();
    if (!maps->IsSequence() || maps->size() == 0)
        return w.child("mappings").error("expected a non-empty list of mapping names");
    for (const auto& m : *maps) {
        auto s = readString(m, w.child("mappings"));
        if (!s) return s.error();
        if (std::find(e->mappings.begin(), e->mappings.end(), *s) != e->mappings.end())
            return w.child("mappings").error("each mapping once ('" + *s + "' is listed twice)");
        e->mappings.push_back(*s);
    }
    auto freqs = requireChild(n, w, "freq_mhz");
    if (!freqs) return freqs.error();
    if (!freqs->IsMap() || freqs->size() == 0)
        return w.child("freq_mhz").error("expected a map cluster -> list of MHz");
    for (const auto& kv : *freqs) {
        const YamlWhere fw = w.child("freq_mhz").child(kv.first.Scalar());
        if (!kv.second.IsSequence() || kv.second.size() == 0)
            return fw.error("expected a non-empty list of MHz");
        std::vector<int>& list = e->freqMhz[kv.first.Scalar()];
        for (const auto& f : kv.second) {
            auto v = readInt(f, fw, 1, 100000);
            if (!v) return v.error();
            if (std::find(list.begin(), list.end(), static_cast<int>(*v)) != list.end())
                return fw.error("each frequency once (" + std::to_string(*v) + " MHz is listed twice)");
            list.push_back(static_cast<int>(*v));
        }
    }
    long long count = static_cast<long long>(e->mappings.size());
    for (const auto& [cluster, list] : e->freqMhz) {
        count *= static_cast<long long>(list.size());
        if (count > kMaxExploreConfigurations)
            return w.error("at most " + std::to_string(kMaxExploreConfigurations) +
                           " configurations (the mappings times each cluster's frequencies); this "
                           "space exceeds that at cluster '" + cluster + "'");
    }
    return kpn::Status();
}

kpn::Status readChoice(const YAML::Node& n, const YamlWhere& w, ChoiceRule* rule,
                       std::vector<std::string>* names) {
    auto k = checkKeys(n, w, {"names", "min_flight_gain_s"});
    if (!k) return k;
    auto ns = requireChild(n, w, "names");
    if (!ns) return ns.error();
    if (!ns->IsSequence() || ns->size() == 0)
        return w.child("names").error("expected a non-empty list of profile names");
    for (const auto& x : *ns) {
        auto s = readString(x, w.child("names"));
        if (!s) return s.error();
        names->push_back(*s);
    }
    rule->count = static_cast<int>(names->size());
    return readNumber(n, w, "min_flight_gain_s", &rule->minFlightGainS, 0.0, 1e5, false);
}

kpn::Status readCalibration(const YAML::Node& n, const YamlWhere& w, DseConfig* cfg) {
    auto k = checkKeys(n, w, {"points", "free"});
    if (!k) return k;
    auto pts = requireChild(n, w, "points");
    if (!pts) return pts.error();
    if (!pts->IsSequence()) return w.child("points").error("expected a list");
    for (size_t i = 0; i < pts->size(); ++i) {
        const YAML::Node p = (*pts)[i];
        const YamlWhere pw = w.child("points").child(std::to_string(i));
        auto pk = checkKeys(p, pw, {"name", "mapping", "busy_cores", "freq_mhz", "fps",
                                    "power_w", "weight"});
        if (!pk) return pk;
        CalibrationPoint cp;
        if (auto s = readText(p, pw, "name", &cp.name, true); !s) return s;
        if (auto s = readText(p, pw, "mapping", &cp.mapping, false); !s) return s;
        if (p["busy_cores"]) {
            if (!cp.mapping.empty()) return pw.error("give either mapping or busy_cores");
            auto b = readClusterInts(p["busy_cores"], pw.child("busy_cores"), 0, 1024);
            if (!b) return b.error();
            cp.busyCores = *b;
        } else if (cp.mapping.empty()) {
            return pw.error("expected mapping or busy_cores");
        }
        if (p["freq_mhz"]) {
            auto f = readClusterInts(p["freq_mhz"], pw.child("freq_mhz"), 1, 100000);
            if (!f) return f.error();
            cp.freqMhz = *f;
        }
        double v = 0.0;
        if (p["fps"]) {
            if (auto s = readNumber(p, pw, "fps", &v, 1e-6, 1e6, true); !s) return s;
            cp.fps = v;
        }
        if (p["power_w"]) {
            if (auto s = readNumber(p, pw, "power_w", &v, 1e-6, 1e6, true); !s) return s;
            cp.powerW = v;
        }
        if (!cp.fps && !cp.powerW) return pw.error("expected fps and/or power_w");
        if (auto s = readNumber(p, pw, "weight", &cp.weight, 0.0, 1e6, false); !s) return s;
        cfg->calibrationPoints.push_back(std::move(cp));
    }
    if (!n["free"]) return kpn::Status();
    if (!n["free"].IsSequence()) return w.child("free").error("expected a list");
    for (size_t i = 0; i < n["free"].size(); ++i) {
        const YAML::Node p = n["free"][i];
        const YamlWhere pw = w.child("free").child(std::to_string(i));
        auto pk = checkKeys(p, pw, {"name", "min", "max"});
        if (!pk) return pk;
        FreeParameter fp;
        if (auto s = readText(p, pw, "name", &fp.name, true); !s) return s;
        if (auto s = readNumber(p, pw, "min", &fp.min, -1e9, 1e9, true); !s) return s;
        if (auto s = readNumber(p, pw, "max", &fp.max, -1e9, 1e9, true); !s) return s;
        if (!(fp.max > fp.min)) return pw.error("expected min < max");
        cfg->freeParameters.push_back(std::move(fp));
    }
    return kpn::Status();
}

kpn::Status readPower(const YAML::Node& n, const YamlWhere& w, PowerSourceConfig* p) {
    auto k = checkKeys(n, w, {"type", "path", "current_path", "voltage_path", "command", "column"});
    if (!k) return k;
    if (auto s = readText(n, w, "type", &p->type, true); !s) return s;
    if (p->type == "hwmon" || p->type == "serial") {
        if (auto s = readText(n, w, "path", &p->path, true); !s) return s;
    } else if (p->type == "hwmon_vi") {
        if (auto s = readText(n, w, "current_path", &p->currentPath, true); !s) return s;
        if (auto s = readText(n, w, "voltage_path", &p->voltagePath, true); !s) return s;
    } else if (p->type == "command") {
        if (auto s = readText(n, w, "command", &p->command, true); !s) return s;
    } else {
        return w.child("type").error("expected hwmon, hwmon_vi, command or serial");
    }
    double col = 0.0;
    if (auto s = readNumber(n, w, "column", &col, 0.0, 1000.0, false); !s) return s;
    p->column = static_cast<int>(col);
    return kpn::Status();
}

kpn::Status readWorkload(const YAML::Node& n, const YamlWhere& w, WorkloadConfig* wl) {
    auto k = checkKeys(n, w, {"type", "iterations_per_ms", "pin", "queue_capacity"});
    if (!k) return k;
    if (auto s = readText(n, w, "type", &wl->type, false); !s) return s;
    if (wl->type != "burn") return w.child("type").error("expected 'burn'");
    if (auto s = readNumber(n, w, "iterations_per_ms", &wl->iterationsPerMs, 1.0, 1e12, false); !s)
        return s;
    if (n["pin"]) {
        try {
            wl->pin = n["pin"].as<bool>();
        } catch (const YAML::Exception&) {
            return w.child("pin").error("expected true or false");
        }
    }
    double cap = wl->queueCapacity;
    if (auto s = readNumber(n, w, "queue_capacity", &cap, 1.0, 1024.0, false); !s) return s;
    wl->queueCapacity = static_cast<int>(cap);
    return kpn::Status();
}

kpn::Status readMeasure(const YAML::Node& n, const YamlWhere& w, MeasureConfig* m) {
    auto k = checkKeys(n, w, {"sysfs_root", "warmup_s", "duration_s", "sample_interval_s",
                              "thermal_zones", "power", "workload"});
    if (!k) return k;
    if (auto s = readText(n, w, "sysfs_root", &m->sysfsRoot, false); !s) return s;
    if (auto s = readNumber(n, w, "warmup_s", &m->warmupS, 0.0, 3600.0, false); !s) return s;
    if (auto s = readNumber(n, w, "duration_s", &m->durationS, 0.01, 36000.0, false); !s) return s;
    if (auto s = readNumber(n, w, "sample_interval_s", &m->sampleIntervalS, 0.001, 60.0, false); !s)
        return s;
    if (n["thermal_zones"]) {
        if (!n["thermal_zones"].IsSequence())
            return w.child("thermal_zones").error("expected a list such as [thermal_zone0]");
        for (const auto& z : n["thermal_zones"]) {
            auto s = readString(z, w.child("thermal_zones"));
            if (!s) return s.error();
            m->thermalZones.push_back(*s);
        }
    }
    if (auto s = section(n, w, "power", true,
                         [&](const YAML::Node& x, const YamlWhere& xw) {
                             return readPower(x, xw, &m->power);
                         });
        !s)
        return s;
    return section(n, w, "workload", false, [&](const YAML::Node& x, const YamlWhere& xw) {
        return readWorkload(x, xw, &m->workload);
    });
}

}  // namespace

kpn::Result<DseConfig> loadDseConfig(const std::string& path) {
    auto root = loadYamlFile(path);
    if (!root) return root.error();
    if (auto v = checkVersion(*root, path); !v) return v.error();
    const YamlWhere top{path, ""};
    auto keys = checkKeys(*root, top, {"version", "platform", "service_times", "mappings",
                                       "flight", "constraints", "explore", "choice",
                                       "calibration", "measure"});
    if (!keys) return keys.error();
    DseConfig cfg;
    cfg.file = path;
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    auto resolve = [&](const std::string& p) {
        const std::filesystem::path fp(p);
        return (fp.is_absolute() ? fp : dir / fp).lexically_normal().string();
    };
    if (auto s = readText(*root, top, "platform", &cfg.platformPath, true); !s) return s.error();
    if (auto s = readText(*root, top, "service_times", &cfg.serviceTimesPath, true); !s)
        return s.error();
    if (auto s = readText(*root, top, "mappings", &cfg.mappingsPath, true); !s) return s.error();
    cfg.platformPath = resolve(cfg.platformPath);
    cfg.serviceTimesPath = resolve(cfg.serviceTimesPath);
    cfg.mappingsPath = resolve(cfg.mappingsPath);
    // A missing model file is this file's error: name the key that points at it.
    using KeyFile = std::pair<const char*, const std::string*>;
    for (const auto& [key, file] : {KeyFile{"platform", &cfg.platformPath},
                                    KeyFile{"service_times", &cfg.serviceTimesPath},
                                    KeyFile{"mappings", &cfg.mappingsPath}}) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(*file, ec))
            return top.child(key).error("no such file '" + *file + "'" +
                                        " (relative paths are taken from this file's folder)");
    }

    const std::pair<const char*, Reader> sections[] = {
        {"flight", [&](const YAML::Node& n, const YamlWhere& w) {
             return readFlight(n, w, &cfg.flight);
         }},
        {"constraints", [&](const YAML::Node& n, const YamlWhere& w) {
             auto k = checkKeys(n, w, {"fps", "power_w"});
             if (!k) return k;
             auto fps = requireChild(n, w, "fps");
             if (!fps) return kpn::Status(fps.error());
             if (auto s = readRange(*fps, w.child("fps"), &cfg.box.minFps, &cfg.box.maxFps); !s)
                 return s;
             auto pw = requireChild(n, w, "power_w");
             if (!pw) return kpn::Status(pw.error());
             return readRange(*pw, w.child("power_w"), &cfg.box.minPowerW, &cfg.box.maxPowerW);
         }},
        {"explore", [&](const YAML::Node& n, const YamlWhere& w) {
             return readExplore(n, w, &cfg.explore);
         }},
        {"choice", [&](const YAML::Node& n, const YamlWhere& w) {
             return readChoice(n, w, &cfg.choice, &cfg.profileNames);
         }},
    };
    for (const auto& [key, reader] : sections)
        if (auto s = section(*root, top, key, true, reader); !s) return s.error();
    if (auto s = section(*root, top, "calibration", false,
                         [&](const YAML::Node& n, const YamlWhere& w) {
                             return readCalibration(n, w, &cfg);
                         });
        !s)
        return s.error();
    if (auto s = section(*root, top, "measure", false,
                         [&](const YAML::Node& n, const YamlWhere& w) {
                             return readMeasure(n, w, &cfg.measure);
                         });
        !s)
        return s.error();
    return cfg;
}

}  // namespace dse
