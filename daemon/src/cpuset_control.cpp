#include "cpuset_control.h"

#include <fstream>
#include <sstream>

#include "kpn/log.h"
#include "sysfs_file.h"

namespace slamd {

namespace {

// Lines of /proc/self/cgroup: "hierarchy-ID:controller-list:path".
std::string cgroupOf(const std::string& procFile, bool v2) {
    std::ifstream in(procFile);
    std::string line;
    while (std::getline(in, line)) {
        const auto a = line.find(':');
        const auto b = line.find(':', a + 1);
        if (a == std::string::npos || b == std::string::npos) continue;
        const std::string ctrls = line.substr(a + 1, b - a - 1);
        const std::string path = line.substr(b + 1);
        if (v2 && line.substr(0, a) == "0" && ctrls.empty()) return path;
        if (!v2) {
            std::istringstream cs(ctrls);
            std::string c;
            while (std::getline(cs, c, ','))
                if (c == "cpuset") return path;
        }
    }
    return {};
}

}  // namespace

CpusetControl::CpusetControl(std::string cgroupRoot, std::string cgroupPath, std::string procSelfCgroup) {
    const bool automatic = cgroupPath == "auto";
    // The root cgroup is never ours to restrict: "/" counts as not delegated.
    auto usable = [](const std::string& p) { return !p.empty() && p != "/"; };
    auto join = [](const std::string& a, const std::string& b) {
        return a + (b.front() == '/' ? "" : "/") + b + (b.back() == '/' ? "" : "/") + "cpuset.cpus";
    };
    const std::string v2path = automatic ? cgroupOf(procSelfCgroup, true) : cgroupPath;
    const std::string v2 = usable(v2path) ? join(cgroupRoot, v2path) : "";
    if (!v2.empty() && fileExists(v2)) {
        file_ = v2;
        version_ = "v2";
        return;
    }
    const std::string v1path = automatic ? cgroupOf(procSelfCgroup, false) : cgroupPath;
    const std::string v1 = usable(v1path) ? join(cgroupRoot + "/cpuset", v1path) : "";
    if (!v1.empty() && fileExists(v1)) {
        file_ = v1;
        version_ = "v1";
    }
}

kpn::Status CpusetControl::setCpus(const std::vector<int>& cpus, SysfsWriter& writer) {
    if (file_.empty()) return {};
    const std::string want = formatCpuList(cpus);
    if (auto st = writer.write(file_, want); !st) return st;
    if (writer.dryRun()) return {};
    auto back = readText(file_);
    if (!back) return back.error();
    auto got = parseCpuList(*back, file_);
    if (!got) return got.error();
    if (formatCpuList(*got) != want)
        return kpn::Error(file_ + ": wrote '" + want + "' but reads back '" + *back + "'");
    return {};
}

}  // namespace slamd
