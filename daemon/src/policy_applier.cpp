#include "policy_applier.h"

#include "kpn/log.h"

namespace slamd {

PolicyApplier::PolicyApplier(const PolicyConfig& config, std::vector<Cluster> clusters)
    : config_(config),
      clusters_(std::move(clusters)),
      cpuset_(config.cgroupRoot, config.cgroupPath, config.procSelfCgroup),
      writer_(config.dryRun) {
    for (const auto& c : clusters_) cpufreq_.emplace_back(config_.sysfsRoot, c.cpufreqPolicy);
    if (config_.cpuset && cpuset_.version() == "none")
        KPN_LOG_INFO("policy") << "cgroup cpuset not delegated under " << config_.cgroupRoot
                               << "; pinning threads only";
}

kpn::Status PolicyApplier::apply(const Profile& profile, const Mapping& mapping, const PinFn& pin) {
    const std::string what = "applying profile " + profile.name;
    failedStep_ = Step::None;
    if (cpusetActive()) {
        if (auto st = cpuset_.setCpus(mapping.allCpus(), writer_); !st) {
            KPN_LOG_ERROR("policy") << what << ": " << st.error().message;
            failedStep_ = Step::Cpuset;
            return kpn::Error(st.error()).context(what);
        }
    }
    if (pin) {
        if (auto st = pin(mapping); !st) {
            KPN_LOG_ERROR("policy") << what << ": pinning threads: " << st.error().message;
            failedStep_ = Step::Pinning;
            return kpn::Error(st.error()).context(what + ": pinning threads");
        }
    }
    if (cpufreqActive()) {
        for (std::size_t i = 0; i < clusters_.size(); ++i) {
            const long khz = profile.freqKhz.at(clusters_[i].name);
            if (auto st = cpufreq_[i].setFrequency(khz, writer_); !st) {
                if (writer_.dryRun()) {
                    // A dry run on a machine without these policies still runs the rest.
                    KPN_LOG_WARN("policy") << "dry-run: would fail: " << st.error().message;
                    continue;
                }
                KPN_LOG_ERROR("policy") << what << ": cluster " << clusters_[i].name << ": " << st.error().message;
                failedStep_ = Step::Cpufreq;
                return kpn::Error(st.error()).context(what + ": cluster " + clusters_[i].name);
            }
        }
    }
    KPN_LOG_INFO("policy") << (writer_.dryRun() ? "dry-run: " : "") << "profile " << profile.name
                           << " applied (mapping " << mapping.name << ")";
    return {};
}

void PolicyApplier::disableCpuset(std::string why) {
    cpusetError_ = why.empty() ? "disabled" : std::move(why);
    KPN_LOG_WARN("policy") << "cgroup cpuset " << cpuset_.file() << " no longer written: " << cpusetError_
                           << "; pinning threads only";
}

void PolicyApplier::disableCpufreq(std::string why) {
    cpufreqError_ = why.empty() ? "disabled" : std::move(why);
    KPN_LOG_WARN("policy") << "cpufreq no longer written: " << cpufreqError_
                           << "; the kernel's governor keeps the clocks";
}

std::vector<ClusterReading> PolicyApplier::readClusters() const {
    std::vector<ClusterReading> out;
    for (std::size_t i = 0; i < clusters_.size(); ++i) {
        ClusterReading r;
        r.cluster = clusters_[i].name;
        r.policyDir = cpufreq_[i].dir();
        r.method = cpufreq_[i].method();
        if (auto f = cpufreq_[i].currentKhz(); f) r.curKhz = *f;
        out.push_back(r);
    }
    return out;
}

}  // namespace slamd
