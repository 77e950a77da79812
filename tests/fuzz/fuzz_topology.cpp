// Fuzz target: kpn::parseTopology(), the network and mapping files
// (config/kpn/*.yaml, slam-bench --config, slamd's profiles). Oracle: an
// error naming the source, or a topology whose mapping can be formed.

#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "kpn/topology.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto topology = kpn::parseTopology(text, "fuzz.yaml");
    if (!topology) {
        FUZZ_CHECK(topology.error().message.rfind("fuzz.yaml", 0) == 0, "an error that does not name the file");
        return 0;
    }
    const kpn::Mapping mapping = topology->mapping();
    for (const auto& p : topology->processes) {
        FUZZ_CHECK(p.replicas >= 1, "a process without replicas");
        for (const auto& [key, value] : p.params) {
            (void)p.intParam(key, 0);
            (void)p.doubleParam(key, 0.0);
        }
    }
    (void)mapping;
    return 0;
}
