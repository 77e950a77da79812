#include "dse/design_point.h"

namespace dse {

std::string Configuration::key() const {
    std::string k = mapping;
    for (const auto& [cluster, mhz] : freqMhz) k += "/" + cluster + "=" + std::to_string(mhz);
    return k;
}

}  // namespace dse
