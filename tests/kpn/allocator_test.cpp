// The allocator policy keeps large freed buffers in the process: the same
// allocation pattern that page-faults on every round under glibc's defaults
// faults only on the first round with the policy applied. Each case runs in a
// forked child, since the policy is process-wide.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "kpn/allocator.h"

namespace {

long minorFaults() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_minflt;
}

// Rounds of 48 buffers of 400 kB (below the mmap threshold even where glibc
// caps it at 512 kB), written and freed together: the 19 MB left free at the
// top of the heap exceed glibc's default trim threshold. Returns the faults
// taken after the first round, per round.
long faultsPerLaterRound() {
    constexpr size_t kBuffers = 48, kBytes = 400 * 1024;
    constexpr int kRounds = 6;
    long before = 0;
    for (int round = 0; round < kRounds; ++round) {
        if (round == 1) before = minorFaults();
        std::vector<char*> buffers;
        for (size_t i = 0; i < kBuffers; ++i) {
            auto* p = static_cast<char*>(std::malloc(kBytes));
            if (!p) std::_Exit(3);
            std::memset(p, round + 1, kBytes);
            buffers.push_back(p);
        }
        // Free in reverse, so the whole region coalesces into the heap's top.
        for (size_t i = kBuffers; i-- > 0;) std::free(buffers[i]);
    }
    return (minorFaults() - before) / (kRounds - 1);
}

// Runs `body` in a forked child (the policy is process-wide) and returns what
// it returned; kChildFailed when the child died or wrote nothing.
constexpr long kChildFailed = -1;
constexpr long kUnsupported = -2;  // the library says mallopt does nothing here
constexpr long kNotApplied = -3;   // another outcome than the one expected

long inChild(const std::function<long()>& body) {
    int fds[2];
    if (pipe(fds) != 0) return kChildFailed;
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        const long result = body();
        (void)!write(fds[1], &result, sizeof result);
        std::_Exit(0);
    }
    close(fds[1]);
    long result = kChildFailed;
    if (read(fds[0], &result, sizeof result) != sizeof result) result = kChildFailed;
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return result;
}

// A developer's own malloc tunables would keep the policy from applying.
void clearUserSettings() {
    unsetenv("GLIBC_TUNABLES");
    unsetenv("MALLOC_MMAP_THRESHOLD_");
    unsetenv("MALLOC_TRIM_THRESHOLD_");
}

// Applies `policy` in the child: 1 applied, 0 any other outcome, kUnsupported
// when the library reports that the allocator ignores mallopt (sanitizers).
long apply(const kpn::AllocatorPolicy& policy, kpn::AllocatorPolicyOutcome expected,
           size_t expectedMmapThreshold = 0) {
    auto s = kpn::applyAllocatorPolicy(policy);
    if (s && s->outcome == kpn::AllocatorPolicyOutcome::Unsupported) return kUnsupported;
    if (!s || s->outcome != expected) return 0;
    return expectedMmapThreshold == 0 || s->mmapThresholdBytes == expectedMmapThreshold ? 1 : 0;
}

TEST(AllocatorPolicy, LaterRoundsOfLargeBuffersTakeNoPageFaults) {
    const long policy = inChild([] {
        clearUserSettings();
        const long a = apply({}, kpn::AllocatorPolicyOutcome::Applied);
        return a == 1 ? faultsPerLaterRound() : (a == kUnsupported ? kUnsupported : kNotApplied);
    });
    if (policy == kUnsupported) GTEST_SKIP() << "this build's allocator ignores mallopt (a sanitizer)";
    ASSERT_GE(policy, 0) << "the policy was not applied in the child";
    const long defaults = inChild([] { return faultsPerLaterRound(); });
    ASSERT_GE(defaults, 0);
    // One round touches 4800 pages of 4 kB. Under qemu-user the guest's heap
    // is not handed back to the host, so there is nothing to observe.
    if (defaults < 1000)
        GTEST_SKIP() << "glibc's defaults took only " << defaults
                     << " page faults per round here (qemu-user keeps the guest heap): nothing to compare";
    EXPECT_LT(policy, defaults / 10) << "defaults: " << defaults << " faults per round, policy: " << policy;
}

TEST(AllocatorPolicy, UserSettingsWin) {
    const long r = inChild([] {
        setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=1048576", 1);
        return apply({}, kpn::AllocatorPolicyOutcome::KeptUserSettings);
    });
    if (r == kUnsupported) GTEST_SKIP() << "this build's allocator ignores mallopt (a sanitizer)";
    EXPECT_EQ(r, 1) << "GLIBC_TUNABLES named a threshold, yet the policy was applied";
}

TEST(AllocatorPolicy, MmapThresholdIsClampedToWhatGlibcAccepts) {
    const long r = inChild([] {
        clearUserSettings();
        kpn::AllocatorPolicy huge;
        huge.mmapThresholdBytes = size_t{1} << 30;
        return apply(huge, kpn::AllocatorPolicyOutcome::Applied, kpn::maxMmapThresholdBytes());
    });
    if (r == kUnsupported) GTEST_SKIP() << "this build's allocator ignores mallopt (a sanitizer)";
    EXPECT_EQ(r, 1);
}

}  // namespace
