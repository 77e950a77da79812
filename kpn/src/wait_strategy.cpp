#include "kpn/wait_strategy.h"

namespace kpn {

const char* toString(WaitStrategy strategy) {
    switch (strategy) {
        case WaitStrategy::Blocking:
            return "blocking";
        case WaitStrategy::SpinYield:
            return "spin";
    }
    return "?";
}

std::optional<WaitStrategy> parseWaitStrategy(std::string_view text) {
    if (text == "blocking") return WaitStrategy::Blocking;
    if (text == "spin" || text == "spin_yield") return WaitStrategy::SpinYield;
    return std::nullopt;
}

}  // namespace kpn
