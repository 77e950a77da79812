#include "dse/policy_hook.h"

#include "policy_applier.h"  // slamd (daemon/src)

namespace dse {

namespace {

class DaemonPolicyAdapter : public ConfigurationApplier {
public:
    DaemonPolicyAdapter(const std::string& sysfsRoot, const PlatformModel& platform)
        : clusterNames_(namesOf(platform)), applier_(configFor(sysfsRoot), clustersOf(platform)) {}

    kpn::Status apply(const Mapping& mapping, const std::map<std::string, long long>& khz) override {
        slamd::Profile profile;
        profile.name = mapping.name;
        profile.mapping = mapping.name;
        for (const auto& name : clusterNames_) {
            auto it = khz.find(name);
            if (it == khz.end()) return kpn::Error("no frequency given for cluster '" + name + "'");
            profile.freqKhz[name] = static_cast<long>(it->second);
        }
        slamd::Mapping m;
        m.name = mapping.name;
        std::map<std::string, int> replica;
        for (const auto& inst : mapping.instances)
            m.pins.push_back({inst.process, replica[inst.process]++, {inst.cpu}});
        return applier_.apply(profile, m, nullptr);
    }

private:
    static slamd::PolicyConfig configFor(const std::string& sysfsRoot) {
        slamd::PolicyConfig c;
        c.sysfsRoot = sysfsRoot;
        c.cgroupRoot = sysfsRoot + "/fs/cgroup";
        return c;
    }
    static std::vector<slamd::Cluster> clustersOf(const PlatformModel& platform) {
        std::vector<slamd::Cluster> out;
        for (const auto& c : platform.clusters) out.push_back({c.name, c.cpus, c.cpufreqPolicy});
        return out;
    }
    static std::vector<std::string> namesOf(const PlatformModel& platform) {
        std::vector<std::string> out;
        for (const auto& c : platform.clusters) out.push_back(c.name);
        return out;
    }

    std::vector<std::string> clusterNames_;
    slamd::PolicyApplier applier_;
};

}  // namespace

std::unique_ptr<ConfigurationApplier> makeConfigurationApplier(const std::string& sysfsRoot,
                                                               const PlatformModel& platform) {
    return std::make_unique<DaemonPolicyAdapter>(sysfsRoot, platform);
}

}  // namespace dse
