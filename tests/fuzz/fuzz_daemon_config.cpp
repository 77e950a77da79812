// Fuzz target: slamd.conf, IniFile::parse() then parseDaemonConfig().
// Oracle: an error naming the file, or a configuration.

#include <cstdint>
#include <string>

#include "daemon_config.h"
#include "fuzz_check.h"
#include "ini_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto ini = slamd::IniFile::parse(text, "fuzz.conf");
    if (!ini) {
        FUZZ_CHECK(ini.error().message.find("fuzz.conf") != std::string::npos, "an error that does not name the file");
        return 0;
    }
    auto config = slamd::parseDaemonConfig(*ini);
    if (!config)
        FUZZ_CHECK(config.error().message.find("fuzz.conf") != std::string::npos,
                   "an error that does not name the file");
    return 0;
}
