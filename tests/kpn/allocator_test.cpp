// The allocator policy keeps large freed buffers in the process: the same
// allocation pattern that page-faults on every round under glibc's defaults
// faults only on the first round with the policy applied. Each case runs in a
// forked child, since the policy is process-wide.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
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

// Measures faultsPerLaterRound() in a forked child, with or without the
// policy; negative when the child could not measure.
long inChild(bool applyPolicy) {
    int fds[2];
    if (pipe(fds) != 0) return -1;
    const pid_t pid = fork();
    if (pid == 0) {
        close(fds[0]);
        long result = -2;
        if (applyPolicy) {
            auto s = kpn::applyAllocatorPolicy();
            if (!s || s->outcome != kpn::AllocatorPolicyOutcome::Applied) result = -3;
        }
        if (result == -2) result = faultsPerLaterRound();
        (void)!write(fds[1], &result, sizeof result);
        std::_Exit(0);
    }
    close(fds[1]);
    long result = -1;
    if (read(fds[0], &result, sizeof result) != sizeof result) result = -1;
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return result;
}

bool sanitized() {
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
    return true;
#else
    return false;
#endif
}

TEST(AllocatorPolicy, LaterRoundsOfLargeBuffersTakeNoPageFaults) {
    if (sanitized()) GTEST_SKIP() << "a sanitizer's allocator ignores mallopt";
    const long defaults = inChild(false);
    ASSERT_GE(defaults, 0);
    // One round touches 4800 pages of 4 kB. Under qemu-user the guest's heap
    // is not handed back to the host, so there is nothing to observe.
    if (defaults < 1000)
        GTEST_SKIP() << "glibc's defaults took only " << defaults
                     << " page faults per round here (qemu-user keeps the guest heap): nothing to compare";
    const long policy = inChild(true);
    ASSERT_GE(policy, 0) << "the policy was not applied in the child";
    EXPECT_LT(policy, defaults / 10) << "defaults: " << defaults << " faults per round, policy: " << policy;
}

TEST(AllocatorPolicy, UserSettingsWin) {
    if (sanitized()) GTEST_SKIP() << "a sanitizer's allocator ignores mallopt";
    const pid_t pid = fork();
    if (pid == 0) {
        setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=1048576", 1);
        auto s = kpn::applyAllocatorPolicy();
        std::_Exit(s && s->outcome == kpn::AllocatorPolicyOutcome::KeptUserSettings ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "GLIBC_TUNABLES named a threshold, yet the policy was applied";
}

TEST(AllocatorPolicy, MmapThresholdIsClampedToWhatGlibcAccepts) {
    if (sanitized()) GTEST_SKIP() << "a sanitizer's allocator ignores mallopt";
    const pid_t pid = fork();
    if (pid == 0) {
        unsetenv("GLIBC_TUNABLES");
        unsetenv("MALLOC_MMAP_THRESHOLD_");
        unsetenv("MALLOC_TRIM_THRESHOLD_");
        kpn::AllocatorPolicy huge;
        huge.mmapThresholdBytes = size_t{1} << 30;
        auto s = kpn::applyAllocatorPolicy(huge);
        std::_Exit(s && s->outcome == kpn::AllocatorPolicyOutcome::Applied &&
                           s->mmapThresholdBytes == kpn::maxMmapThresholdBytes()
                       ? 0
                       : 1);
    }
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
