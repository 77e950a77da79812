#include "sysfs_battery.h"

#include <cmath>
#include <optional>

#include "sysfs_file.h"

namespace slamd {

namespace {

// Reads an integer attribute; nullopt when the file is absent. A present file
// with garbage sets `bad` to a message naming it.
std::optional<double> attr(const std::string& dir, const char* name, std::string& bad) {
    const std::string path = dir + "/" + name;
    if (!fileExists(path)) return std::nullopt;
    auto v = readLong(path);
    if (!v) {
        if (bad.empty()) bad = v.error().message;
        return std::nullopt;
    }
    return static_cast<double>(*v);
}

}  // namespace

SysfsBattery::SysfsBattery(std::string sysfsRoot, std::string supplyName)
    : dir_(std::move(sysfsRoot) + "/class/power_supply/" + std::move(supplyName)) {}

std::string SysfsBattery::describe() const { return "sysfs " + dir_; }

BatterySample SysfsBattery::sample(double) {
    BatterySample s;
    if (!fileExists(dir_)) {
        s.problem = dir_ + ": no such power supply";
        return s;
    }
    std::string bad;
    const auto energyNow = attr(dir_, "energy_now", bad);
    const auto energyFull = attr(dir_, "energy_full", bad);
    const auto chargeNow = attr(dir_, "charge_now", bad);
    const auto chargeFull = attr(dir_, "charge_full", bad);
    const auto voltage = attr(dir_, "voltage_now", bad);
    const auto current = attr(dir_, "current_now", bad);
    const auto capacity = attr(dir_, "capacity", bad);
    auto status = readText(dir_ + "/status");
    if (status) s.status = *status;

    if (voltage) {
        if (*voltage <= 0 || *voltage > 1e9) {
            s.problem = dir_ + "/voltage_now: implausible value " + std::to_string(*voltage) + " uV";
            return s;
        }
        s.voltageV = *voltage * 1e-6;
    }
    if (current) s.currentA = std::abs(*current) * 1e-6;  // sign convention differs between drivers
    if (capacity) {
        if (*capacity < 0 || *capacity > 100) {
            s.problem = dir_ + "/capacity: " + std::to_string(static_cast<long>(*capacity)) + " is not a percentage 0..100";
            return s;
        }
        s.capacityPercent = *capacity;
    }

    if (energyNow) {
        s.remainingWh = *energyNow * 1e-6;
    } else if (chargeNow && s.voltageV) {
        s.remainingWh = *chargeNow * 1e-6 * *s.voltageV;
    } else if (s.capacityPercent && energyFull) {
        s.remainingWh = *energyFull * 1e-6 * *s.capacityPercent / 100.0;
    } else if (s.capacityPercent && chargeFull && s.voltageV) {
        s.remainingWh = *chargeFull * 1e-6 * *s.voltageV * *s.capacityPercent / 100.0;
    } else {
        s.problem = bad.empty() ? dir_ + ": no usable energy_now, charge_now+voltage_now or capacity+energy_full"
                                : bad;
        return s;
    }
    if (!(s.remainingWh >= 0.0) || s.remainingWh > 1e5) {
        s.problem = dir_ + ": implausible remaining energy " + std::to_string(s.remainingWh) + " Wh";
        return s;
    }
    s.valid = true;
    return s;
}

}  // namespace slamd
