#include "kpn/allocator.h"

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <string>

#include "kpn/log.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace kpn {
namespace {

bool sanitizerAllocator() {
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
    return true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
    return true;
#else
    return false;
#endif
#else
    return false;
#endif
}

bool userSetThresholds() {
    if (std::getenv("MALLOC_MMAP_THRESHOLD_") || std::getenv("MALLOC_TRIM_THRESHOLD_")) return true;
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    return tunables && (std::strstr(tunables, "glibc.malloc.mmap_threshold") ||
                        std::strstr(tunables, "glibc.malloc.trim_threshold"));
}

}  // namespace

size_t maxMmapThresholdBytes() {
    // glibc's DEFAULT_MMAP_THRESHOLD_MAX: mallopt refuses more than half
    // the maximum heap size, which is twice this.
    return sizeof(long) == 4 ? size_t{512} << 10 : (size_t{4} << 20) * sizeof(long);
}

Result<AllocatorSettings> applyAllocatorPolicy(const AllocatorPolicy& policy) {
    AllocatorSettings settings;
#if defined(__GLIBC__)
    if (sanitizerAllocator()) return settings;
    if (userSetThresholds()) {
        settings.outcome = AllocatorPolicyOutcome::KeptUserSettings;
        return settings;
    }
    auto set = [](int param, size_t value, const char* name) -> Status {
        if (value > static_cast<size_t>(INT_MAX) || mallopt(param, static_cast<int>(value)) != 1)
            return Error(std::string("mallopt: glibc refused ") + name + " = " + std::to_string(value) + " bytes");
        return {};
    };
    const size_t mmapThreshold = std::min(policy.mmapThresholdBytes, maxMmapThresholdBytes());
    if (auto s = set(M_MMAP_THRESHOLD, mmapThreshold, "M_MMAP_THRESHOLD"); !s) return s.error();
    if (auto s = set(M_TRIM_THRESHOLD, policy.trimThresholdBytes, "M_TRIM_THRESHOLD"); !s) return s.error();
    settings.outcome = AllocatorPolicyOutcome::Applied;
    settings.mmapThresholdBytes = mmapThreshold;
#else
    (void)policy;
#endif
    return settings;
}

void applyAllocatorPolicyOrWarn(const char* program) {
    if (auto a = applyAllocatorPolicy(); !a) KPN_LOG_WARN(program) << a.error().message;
}

}  // namespace kpn
