#include "dse/performance_model.h"

#include <algorithm>

namespace dse {

PerformanceModel::PerformanceModel(PlatformModel platform, ServiceTimes times,
                                   MappingSet mappings)
    : platform_(std::move(platform)), times_(std::move(times)), mappings_(std::move(mappings)) {}

kpn::Result<PerformanceModel> PerformanceModel::create(PlatformModel platform,
                                                       ServiceTimes times,
                                                       MappingSet mappings) {
    for (const auto& [name, mapping] : mappings.mappings)
        for (const auto& inst : mapping.instances)
            if (!times.processes.count(inst.process))
                return kpn::Error("mapping '" + name + "': process '" + inst.process +
                                  "' has no service times (machine '" + times.referenceMachine +
                                  "')");
    return PerformanceModel(std::move(platform), std::move(times), std::move(mappings));
}

double PerformanceModel::serviceMs(const std::string& process, const CoreType& type,
                                   int mhz) const {
    const double ref = times_.averageMsPerFrame(times_.processes.at(process));
    const double m = type.memFraction;
    const double freqTerm = m + (1.0 - m) * static_cast<double>(times_.referenceMhz) / mhz;
    return ref * freqTerm / (type.capacity / times_.referenceCapacity);
}

kpn::Result<int> PerformanceModel::clusterMhz(const Cluster& cluster,
                                              const std::map<std::string, int>& freqMhz) const {
    auto it = freqMhz.find(cluster.name);
    if (it == freqMhz.end())
        return kpn::Error("no frequency given for cluster '" + cluster.name + "'");
    return it->second;
}

kpn::Result<Prediction> PerformanceModel::predict(const Configuration& config) const {
    const Mapping* mapping = mappings_.find(config.mapping);
    if (!mapping) return kpn::Error("unknown mapping '" + config.mapping + "'");
    std::map<int, double> msPerCpu;
    for (const auto& inst : mapping->instances) {
        const Cluster* cluster = platform_.clusterOfCpu(inst.cpu);
        auto mhz = clusterMhz(*cluster, config.freqMhz);
        if (!mhz) return mhz.error();
        const CoreType& type = platform_.coreTypeOf(*cluster);
        if (!type.voltsByMhz.count(*mhz))
            return kpn::Error("cluster '" + cluster->name + "' (" + type.name + "): " +
                              std::to_string(*mhz) + " MHz is not in its DVFS table");
        const double share = 1.0 / mapping->replicas(inst.process);
        msPerCpu[inst.cpu] += share * serviceMs(inst.process, type, *mhz);
    }
    Prediction p;
    double busiest = 0.0;
    for (const auto& [cpu, ms] : msPerCpu) {
        if (ms > busiest) {
            busiest = ms;
            p.busiestCpu = cpu;
        }
    }
    p.fps = 1000.0 / busiest;
    p.powerW = platform_.staticPowerW;
    for (const auto& [cpu, ms] : msPerCpu) {
        const double u = std::min(1.0, ms * p.fps / 1000.0);
        p.cores.push_back({cpu, ms, u});
        const Cluster* cluster = platform_.clusterOfCpu(cpu);
        auto busy = platform_.coreTypeOf(*cluster).busyPowerW(config.freqMhz.at(cluster->name));
        if (!busy) return busy.error();
        p.powerW += u * *busy;
    }
    return p;
}

kpn::Result<double> PerformanceModel::powerWithBusyCores(
    const std::map<std::string, int>& busy, const std::map<std::string, int>& freqMhz) const {
    double w = platform_.staticPowerW;
    for (const auto& [clusterName, count] : busy) {
        const Cluster* cluster = platform_.cluster(clusterName);
        if (!cluster) return kpn::Error("unknown cluster '" + clusterName + "'");
        if (count < 0 || count > static_cast<int>(cluster->cpus.size()))
            return kpn::Error("cluster '" + clusterName + "' has " +
                              std::to_string(cluster->cpus.size()) + " cpus, not " +
                              std::to_string(count));
        if (count == 0) continue;
        auto mhz = clusterMhz(*cluster, freqMhz);
        if (!mhz) return mhz.error();
        auto p = platform_.coreTypeOf(*cluster).busyPowerW(*mhz);
        if (!p) return p.error();
        w += count * *p;
    }
    return w;
}

}  // namespace dse
