#pragma once
// Process-wide policy for glibc's allocator, for programs that run a network
// for a long time: keep freed memory in the process instead of handing it
// back to the kernel at once.
//
// glibc serves an allocation above its mmap threshold with a fresh mapping
// and unmaps it on free, and trims the top of a heap once more than its trim
// threshold lies free there. A network that allocates and frees the same
// large buffers for every token (an image pyramid per frame, a bundle
// adjustment's Jacobian and Schur complement per keyframe) then takes a page
// fault for every page of them, every time. Measured on this project's
// sequential slam-run (x86-64 virtual machine, Debian 12, two runs of each
// binary alternated): page faults 245 k -> 21 k on the EuRoC MH05 segment and
// 107 k -> 24 k on KITTI-200; system time 1.5 -> 0.3 s and 0.8 -> 0.2 s;
// wall time 8-10 % lower on MH05 (KITTI within the host's noise);
// trajectories byte-identical. The default thresholds hold the largest
// per-keyframe buffers of those runs (a 4 MB mmap threshold still let 203 k
// faults through on MH05).
//
// On 32-bit targets (armhf) glibc caps the mmap threshold at 512 kB
// (half its maximum heap size); the policy is clamped there, so larger
// buffers are still mapped per allocation, and only trimming is avoided.
//
// The price is memory that stays resident after its peak: at most the trim
// threshold above the peak per glibc arena, in practice a few MB of peak RSS
// (MH05 129 -> 133 MB, KITTI-200 141 -> 144 MB).
//
// Call once, early in main(), before threads start. Not thread-safe.

#include <cstddef>

#include "kpn/result.h"

namespace kpn {

struct AllocatorPolicy {
    size_t mmapThresholdBytes = size_t{16} << 20;
    size_t trimThresholdBytes = size_t{32} << 20;
};

enum class AllocatorPolicyOutcome {
    Applied,
    KeptUserSettings,  // GLIBC_TUNABLES or MALLOC_*_THRESHOLD_ name a threshold: the user's choice stands
    Unsupported,       // not glibc, or a sanitizer's allocator
};

// What applyAllocatorPolicy() did. When it applied the policy, the mmap
// threshold in force: the policy's, clamped to the platform's maximum (the
// trim threshold is the policy's as given).
struct AllocatorSettings {
    AllocatorPolicyOutcome outcome = AllocatorPolicyOutcome::Unsupported;
    size_t mmapThresholdBytes = 0;
};

// The largest mmap threshold glibc accepts on this target.
size_t maxMmapThresholdBytes();

// Applies the policy with mallopt(3); an error names the setting glibc refused.
Result<AllocatorSettings> applyAllocatorPolicy(const AllocatorPolicy& policy = {});

// What a program's main() calls: the default policy, a refusal logged as a
// warning under `program` (the program runs on with glibc's defaults).
void applyAllocatorPolicyOrWarn(const char* program);

}  // namespace kpn
