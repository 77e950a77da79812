#include "sysfs_writer.h"

#include "kpn/log.h"
#include "sysfs_file.h"

namespace slamd {

kpn::Status SysfsWriter::write(const std::string& path, const std::string& value) {
    journal_.push_back(path + " <- " + value);
    if (dryRun_) {
        KPN_LOG_INFO("policy") << "dry-run: would write '" << value << "' to " << path;
        return {};
    }
    return writeText(path, value);
}

}  // namespace slamd
