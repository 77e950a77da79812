#pragma once
// Writes attribute files, or, in dry-run mode, only logs and records what it
// would write. Everything that changes sysfs/cgroupfs goes through one of
// these so --dry-run is honoured everywhere. Thread-compatible.

#include <string>
#include <vector>

#include "kpn/result.h"

namespace slamd {

class SysfsWriter {
public:
    explicit SysfsWriter(bool dryRun) : dryRun_(dryRun) {}

    bool dryRun() const { return dryRun_; }
    kpn::Status write(const std::string& path, const std::string& value);
    // "path <- value" for every write (performed or, in dry-run, intended).
    const std::vector<std::string>& journal() const { return journal_; }
    void clearJournal() { journal_.clear(); }

private:
    bool dryRun_;
    std::vector<std::string> journal_;
};

}  // namespace slamd
