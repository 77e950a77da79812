#include "slamd_options.h"

#include <map>

namespace slamd {

const char* slamdUsage() {
    return "usage: slamd [options]\n"
           "  --config PATH        configuration file (default /etc/kpnslam/slamd.conf)\n"
           "  --set SECTION.KEY=V  override one configuration key (repeatable)\n"
           "  --dry-run            write nothing to sysfs/cgroupfs, log what would be written\n"
           "  --backend NAME       daemon.backend (kpn = SLAM, the default; null = passthrough, NO SLAM)\n"
           "  --replay PATH        capture.source=replay with replay.path=PATH\n"
           "  --rate R             replay.rate (1 = camera rate, 0 = as fast as possible)\n"
           "  --socket PATH        control.socket\n"
           "  --state-dir DIR      daemon.state_dir (map and trajectory)\n"
           "  --sysfs-root DIR     policy.sysfs_root\n"
           "  --cgroup-root DIR    policy.cgroup_root\n"
           "  --check              validate the configuration and exit\n"
           "  --help\n";
}

kpn::Result<SlamdOptions> parseSlamdOptions(int argc, char** argv) {
    static const std::map<std::string, std::string> mirrors = {
        {"--backend", "daemon.backend"},       {"--rate", "replay.rate"},
        {"--socket", "control.socket"},        {"--state-dir", "daemon.state_dir"},
        {"--sysfs-root", "policy.sysfs_root"}, {"--cgroup-root", "policy.cgroup_root"},
    };
    SlamdOptions o;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i], v;
        const auto eq = a.find('=');
        const bool inlineValue = a.rfind("--", 0) == 0 && eq != std::string::npos;
        if (inlineValue) {
            v = a.substr(eq + 1);
            a = a.substr(0, eq);
        }
        auto value = [&]() -> kpn::Result<std::string> {
            if (inlineValue) return v;
            if (i + 1 >= argc) return kpn::Error("slamd: option " + a + " needs a value");
            return std::string(argv[++i]);
        };
        if (a == "--help" || a == "-h") {
            o.help = true;
        } else if (a == "--dry-run") {
            o.overrides.push_back("policy.dry_run=true");
        } else if (a == "--check") {
            o.checkOnly = true;
        } else if (a == "--config") {
            auto x = value();
            if (!x) return x.error();
            o.configPath = *x;
            o.configGiven = true;
        } else if (a == "--set") {
            auto x = value();
            if (!x) return x.error();
            o.overrides.push_back(*x);
        } else if (a == "--replay") {
            auto x = value();
            if (!x) return x.error();
            o.overrides.push_back("capture.source=replay");
            o.overrides.push_back("replay.path=" + *x);
        } else if (auto m = mirrors.find(a); m != mirrors.end()) {
            auto x = value();
            if (!x) return x.error();
            o.overrides.push_back(m->second + "=" + *x);
        } else {
            return kpn::Error("slamd: unknown option '" + std::string(argv[i]) + "' (see --help)");
        }
    }
    return o;
}

}  // namespace slamd
