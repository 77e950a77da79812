// Applying a profile on a fake sysfs/cgroup tree: userspace governor and
// min/max pinning, read-back verification, cpusets v2/v1, refused writes,
// dry run.
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <filesystem>

#include "policy_applier.h"
#include "sysfs_file.h"
#include "temp_dir.h"

namespace slamd {
namespace {

using test::TempDir;

// Makes a file unwritable even for root by dropping CAP_DAC_OVERRIDE from
// this thread's effective set while it lives (capabilities are per thread).
class NoDacOverride {
public:
    NoDacOverride() {
        hdr_.version = _LINUX_CAPABILITY_VERSION_3;
        ok_ = ::syscall(SYS_capget, &hdr_, saved_) == 0;
        if (!ok_) return;
        __user_cap_data_struct d[2] = {saved_[0], saved_[1]};
        d[0].effective &= ~((1u << CAP_DAC_OVERRIDE) | (1u << CAP_DAC_READ_SEARCH) | (1u << CAP_FOWNER));
        ok_ = ::syscall(SYS_capset, &hdr_, d) == 0;
    }
    ~NoDacOverride() {
        if (ok_) ::syscall(SYS_capset, &hdr_, saved_);
    }
    bool ok() const { return ok_; }

private:
    __user_cap_header_struct hdr_{};
    __user_cap_data_struct saved_[2]{};
    bool ok_ = false;
};

Profile profile(const std::string& name, long big, long little) {
    return {name, "map3", {{"big", big}, {"little", little}}, 15.0, 10.0};
}

std::vector<Cluster> clusters() { return {{"big", {4, 5, 6, 7}, "policy4"}, {"little", {0, 1, 2, 3}, "policy0"}}; }

Mapping mapping(std::vector<int> cpus) { return {"map3", "", {{"LI", 0, std::move(cpus)}}}; }

void userspacePolicy(const TempDir& t, const std::string& policy, long cur) {
    const std::string d = "devices/system/cpu/cpufreq/" + policy + "/";
    t.write(d + "scaling_available_governors", "ondemand userspace performance\n");
    t.write(d + "scaling_governor", "ondemand\n");
    t.write(d + "scaling_setspeed", "<unsupported>\n");
    t.write(d + "scaling_available_frequencies", "800000 1000000 1600000 1800000\n");
    t.write(d + "scaling_cur_freq", std::to_string(cur) + "\n");
}

void minmaxPolicy(const TempDir& t, const std::string& policy, long min, long max) {
    const std::string d = "devices/system/cpu/cpufreq/" + policy + "/";
    t.write(d + "scaling_available_governors", "schedutil performance\n");
    t.write(d + "scaling_governor", "schedutil\n");
    t.write(d + "scaling_min_freq", std::to_string(min) + "\n");
    t.write(d + "scaling_max_freq", std::to_string(max) + "\n");
}

// A pinning callback that succeeds and counts its calls.
PolicyApplier::PinFn countingPin(int& calls) {
    return [&calls](const Mapping&) {
        ++calls;
        return kpn::Status();
    };
}

PolicyConfig fakeRoots(const TempDir& t) {
    PolicyConfig c;
    c.sysfsRoot = t.path();
    c.cgroupRoot = t / "cgroup";
    c.procSelfCgroup = t.write("proc_self_cgroup", "0::/system.slice/slam.service\n");
    return c;
}

std::string attr(const TempDir& t, const std::string& rel) { return *readText(t / rel); }

TEST(Policy, UserspaceGovernorAndSetspeedPerCluster) {
    TempDir t;
    userspacePolicy(t, "policy4", 2000000);
    userspacePolicy(t, "policy0", 1400000);
    PolicyApplier a(fakeRoots(t), clusters());
    int pinned = 0;
    auto st = a.apply(profile("C", 1600000, 800000), mapping({4}), [&](const Mapping&) {
        ++pinned;
        return kpn::Status{};
    });
    ASSERT_TRUE(st) << st.error().message;
    EXPECT_EQ(pinned, 1);
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_governor"), "userspace");
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "1600000");
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy0/scaling_setspeed"), "800000");
    EXPECT_EQ(a.readClusters()[0].method, "userspace");
}

TEST(Policy, MinMaxPinningInTheOrderTheKernelAccepts) {
    TempDir t;
    minmaxPolicy(t, "policy4", 200000, 1000000);  // going up: max first
    minmaxPolicy(t, "policy0", 1200000, 1400000);  // going down: min first
    PolicyApplier a(fakeRoots(t), clusters());
    ASSERT_TRUE(a.apply(profile("A", 1800000, 1000000), mapping({4}), nullptr));
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_min_freq"), "1800000");
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_max_freq"), "1800000");
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy0/scaling_min_freq"), "1000000");
    const auto& j = a.writer().journal();
    ASSERT_EQ(j.size(), 4u);
    EXPECT_NE(j[0].find("policy4/scaling_max_freq <- 1800000"), std::string::npos) << j[0];
    EXPECT_NE(j[2].find("policy0/scaling_min_freq <- 1000000"), std::string::npos) << j[2];
}

TEST(Policy, FrequencyNotOfferedIsAnError) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    PolicyApplier a(fakeRoots(t), clusters());
    auto st = a.apply(profile("X", 1700000, 800000), mapping({4}), nullptr);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("policy4/scaling_available_frequencies: 1700000 kHz is not offered"),
              std::string::npos)
        << st.error().message;
}

TEST(Policy, WriteThatDoesNotStickIsAnError) {
    TempDir t;
    minmaxPolicy(t, "policy4", 800000, 1800000);
    minmaxPolicy(t, "policy0", 800000, 1400000);
    // Like a driver that accepts the write and ignores it: the attribute
    // is /dev/null, so the read-back does not show the value.
    const std::string f = t / "devices/system/cpu/cpufreq/policy4/scaling_min_freq";
    std::filesystem::remove(f);
    std::filesystem::create_symlink("/dev/null", f);
    PolicyApplier a(fakeRoots(t), clusters());
    auto st = a.apply(profile("B", 1800000, 800000), mapping({4}), nullptr);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("applying profile B: cluster big: " + f + ": expected an integer, got ''"),
              std::string::npos)
        << st.error().message;
}

TEST(Policy, AttributeThatCannotBeOpenedIsAnError) {
    TempDir t;
    minmaxPolicy(t, "policy4", 800000, 1800000);
    minmaxPolicy(t, "policy0", 800000, 1400000);
    std::filesystem::remove(t / "devices/system/cpu/cpufreq/policy0/scaling_min_freq");
    std::filesystem::create_directories(t / "devices/system/cpu/cpufreq/policy0/scaling_min_freq");
    PolicyApplier a(fakeRoots(t), clusters());
    auto st = a.apply(profile("B", 1800000, 800000), mapping({4}), nullptr);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("applying profile B: cluster little"), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find("policy0/scaling_min_freq: cannot open for writing"), std::string::npos)
        << st.error().message;
}

TEST(Policy, RefusedWriteIsReportedWithTheFileAndErrno) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    const std::string file = t / "devices/system/cpu/cpufreq/policy4/scaling_setspeed";
    ASSERT_EQ(::chmod(file.c_str(), 0444), 0);
    NoDacOverride guard;
    if (!guard.ok() && ::geteuid() == 0) GTEST_SKIP() << "cannot drop CAP_DAC_OVERRIDE here";
    PolicyApplier a(fakeRoots(t), clusters());
    auto st = a.apply(profile("A", 1800000, 1000000), mapping({4}), nullptr);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find(file + ": cannot open for writing: Permission denied"), std::string::npos)
        << st.error().message;
}

TEST(Policy, CgroupV2CpusetWhereDelegated) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    t.write("cgroup/system.slice/slam.service/cpuset.cpus", "\n");
    PolicyApplier a(fakeRoots(t), clusters());
    EXPECT_EQ(a.cpuset().version(), "v2");
    ASSERT_TRUE(a.apply(profile("A", 1800000, 1000000), {"map3", "", {{"LI", 0, {4}}, {"T", 0, {5, 6}}, {"T", 1, {0}}}},
                        nullptr));
    EXPECT_EQ(attr(t, "cgroup/system.slice/slam.service/cpuset.cpus"), "0,4-6");
}

TEST(Policy, CgroupV1FallbackAndNotDelegated) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    PolicyConfig c = fakeRoots(t);
    c.procSelfCgroup = t.write("v1_cgroup", "3:cpuset:/slam\n2:cpu,cpuacct:/\n0::/\n");
    t.write("cgroup/cpuset/slam/cpuset.cpus", "0-7\n");
    PolicyApplier v1(c, clusters());
    EXPECT_EQ(v1.cpuset().version(), "v1");
    ASSERT_TRUE(v1.apply(profile("A", 1800000, 1000000), mapping({4, 5}), nullptr));
    EXPECT_EQ(attr(t, "cgroup/cpuset/slam/cpuset.cpus"), "4-5");

    c.procSelfCgroup = t.write("root_cgroup", "0::/\n");
    PolicyApplier none(c, clusters());
    EXPECT_EQ(none.cpuset().version(), "none");  // the root cgroup is never written
    EXPECT_TRUE(none.apply(profile("A", 1800000, 1000000), mapping({4}), nullptr));
}

TEST(Policy, RefusedCpusetIsNamedAsSuchAndCanBeLeftOut) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    // A directory in place of cpuset.cpus: refused for root too.
    std::filesystem::create_directories(t / "cgroup/system.slice/slam.service/cpuset.cpus");
    PolicyApplier a(fakeRoots(t), clusters());
    EXPECT_EQ(a.cpuset().version(), "v2");
    int pinned = 0;
    const auto pin = countingPin(pinned);
    auto st = a.apply(profile("A", 1800000, 1000000), mapping({4}), pin);
    ASSERT_FALSE(st);
    EXPECT_EQ(a.failedStep(), PolicyApplier::Step::Cpuset);
    EXPECT_NE(st.error().message.find("cpuset.cpus: cannot open for writing"), std::string::npos) << st.error().message;
    EXPECT_EQ(pinned, 0);
    EXPECT_TRUE(a.cpusetActive());
    a.disableCpuset(st.error().message);
    EXPECT_FALSE(a.cpusetActive());
    EXPECT_EQ(a.cpusetError(), st.error().message);
    ASSERT_TRUE(a.apply(profile("A", 1800000, 1000000), mapping({4}), pin));
    EXPECT_EQ(a.failedStep(), PolicyApplier::Step::None);
    EXPECT_EQ(pinned, 1);
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "1800000");
    // Other steps are named too.
    EXPECT_FALSE(a.apply(profile("A", 1800000, 1000000), mapping({4}),
                         [](const Mapping&) { return kpn::Status(kpn::Error("no")); }));
    EXPECT_EQ(a.failedStep(), PolicyApplier::Step::Pinning);
}

TEST(Policy, AbsentCpufreqPolicyIsNamedAndCanBeLeftOut) {
    TempDir t;
    userspacePolicy(t, "policy0", 800000);  // policy4 (big) is missing
    PolicyApplier a(fakeRoots(t), clusters());
    int pinned = 0;
    const auto pin = countingPin(pinned);
    auto st = a.apply(profile("A", 1800000, 1000000), mapping({4}), pin);
    ASSERT_FALSE(st);
    EXPECT_EQ(a.failedStep(), PolicyApplier::Step::Cpufreq);
    EXPECT_NE(st.error().message.find("policy4: no such cpufreq policy"), std::string::npos) << st.error().message;
    EXPECT_TRUE(a.cpufreqActive());
    a.disableCpufreq(st.error().message);
    EXPECT_FALSE(a.cpufreqActive());
    EXPECT_EQ(a.cpufreqError(), st.error().message);
    // Without frequencies the rest still applies, and nothing is written.
    ASSERT_TRUE(a.apply(profile("B", 1800000, 800000), mapping({4}), pin));
    EXPECT_EQ(a.failedStep(), PolicyApplier::Step::None);
    EXPECT_EQ(pinned, 2);
    EXPECT_NE(attr(t, "devices/system/cpu/cpufreq/policy0/scaling_setspeed").find("unsupported"), std::string::npos);
}

TEST(Policy, PinningFailureStopsBeforeFrequencies) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    PolicyApplier a(fakeRoots(t), clusters());
    auto st = a.apply(profile("A", 1800000, 1000000), mapping({4}),
                      [](const Mapping&) { return kpn::Status(kpn::Error("CPU 9 does not exist")); });
    ASSERT_FALSE(st);
    EXPECT_EQ(st.error().message, "applying profile A: pinning threads: CPU 9 does not exist");
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_governor"), "ondemand");
}

TEST(Policy, DryRunWritesNothingAndJournalsEverything) {
    TempDir t;
    userspacePolicy(t, "policy4", 800000);
    userspacePolicy(t, "policy0", 800000);
    PolicyConfig c = fakeRoots(t);
    c.dryRun = true;
    t.write("cgroup/system.slice/slam.service/cpuset.cpus", "0-7\n");
    PolicyApplier a(c, clusters());
    ASSERT_TRUE(a.apply(profile("A", 1800000, 1000000), mapping({4}), nullptr));
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_governor"), "ondemand");
    EXPECT_EQ(attr(t, "devices/system/cpu/cpufreq/policy4/scaling_setspeed"), "<unsupported>");
    EXPECT_EQ(attr(t, "cgroup/system.slice/slam.service/cpuset.cpus"), "0-7");
    EXPECT_EQ(a.writer().journal().size(), 5u);  // cpuset, 2x governor, 2x setspeed
}

TEST(SysfsFile, CpuListRoundTrip) {
    auto l = parseCpuList("0-3,6,8-9", "x");
    ASSERT_TRUE(l);
    EXPECT_EQ(*l, (std::vector<int>{0, 1, 2, 3, 6, 8, 9}));
    EXPECT_EQ(formatCpuList(*l), "0-3,6,8-9");
    EXPECT_FALSE(parseCpuList("3-1", "x"));
    EXPECT_FALSE(parseCpuList("a", "x"));
}

}  // namespace
}  // namespace slamd
