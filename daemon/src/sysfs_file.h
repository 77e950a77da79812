#pragma once
// Small helpers for sysfs/cgroupfs attribute files: one value per file,
// written with a single write(2) so the kernel sees the whole value at once.
// Errors name the file and carry strerror(errno). Reentrant.

#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

bool fileExists(const std::string& path);
// Whole file with trailing whitespace removed.
kpn::Result<std::string> readText(const std::string& path);
kpn::Result<long> readLong(const std::string& path);
// open(O_WRONLY|O_TRUNC) + one write; no O_CREAT: sysfs files must exist.
kpn::Status writeText(const std::string& path, const std::string& value);

// "0-3,6" <-> {0,1,2,3,6}; parse errors name `what`.
kpn::Result<std::vector<int>> parseCpuList(const std::string& text, const std::string& what);
std::string formatCpuList(const std::vector<int>& cpus);

}  // namespace slamd
