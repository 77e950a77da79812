#pragma once
// The slam-dse configuration (config/platforms/<board>-dse.yaml): which model
// files to use, the flight budget, the constraint box, the explored space, the
// profile choice rule, the calibration points and free parameters, and how
// `measure` reaches the board (sysfs root, power source, thermal zones,
// workload). Parsed once into plain structs; unknown keys are errors.

#include <map>
#include <string>
#include <vector>

#include "dse/calibration.h"
#include "dse/design_point.h"
#include "dse/flight_time.h"
#include "dse/pareto.h"
#include "dse/profile_choice.h"
#include "kpn/result.h"

namespace dse {

// The most configurations an explored space may hold. The paper explored 84
// and measuring one takes a minute or more; a space the loader lets through
// must also fit in memory when configurations() lists it (a few lists of a
// few hundred frequencies would otherwise ask for billions).
inline constexpr long long kMaxExploreConfigurations = 100000;

struct ExploreSpace {
    std::vector<std::string> mappings;                // each once
    std::map<std::string, std::vector<int>> freqMhz;  // cluster -> frequencies, each once

    // Cartesian product: mapping-major, then clusters in name order.
    std::vector<Configuration> configurations() const;
};

struct PowerSourceConfig {
    // hwmon: power1_input-style file in microwatts; hwmon_vi: a current file
    // (mA) and a voltage file (mV); command: a shell command printing watts;
    // serial: a device or file printing CSV lines, watts in column `column`.
    std::string type;
    std::string path;
    std::string currentPath;
    std::string voltagePath;
    std::string command;
    int column = 0;
};

struct WorkloadConfig {
    std::string type = "burn";
    // Busy-loop iterations that take one millisecond on the service times'
    // reference core at its reference frequency (measure it once there).
    double iterationsPerMs = 100000.0;
    bool pin = true;
    int queueCapacity = 2;
};

struct MeasureConfig {
    std::string sysfsRoot = "/sys";
    double warmupS = 10.0;
    double durationS = 60.0;
    double sampleIntervalS = 0.5;
    std::vector<std::string> thermalZones;  // e.g. thermal_zone0
    PowerSourceConfig power;
    WorkloadConfig workload;
};

struct DseConfig {
    std::string file;
    std::string platformPath;  // resolved against the config file's folder
    std::string serviceTimesPath;
    std::string mappingsPath;
    FlightBudget flight;
    ConstraintBox box;
    ExploreSpace explore;
    ChoiceRule choice;
    std::vector<std::string> profileNames;
    std::vector<CalibrationPoint> calibrationPoints;
    std::vector<FreeParameter> freeParameters;
    MeasureConfig measure;
};

kpn::Result<DseConfig> loadDseConfig(const std::string& path);

}  // namespace dse
