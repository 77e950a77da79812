#pragma once
// Running the real slamd/slamctl binaries from a test: a stand-in for
// systemd's notify socket, spawning slamd with its stderr in a log file,
// waiting for its exit, running slamctl, and reading a thread's CPU affinity
// from /proc. Needs SLAMD_BIN and SLAMCTL_BIN defined by the build.
// (The same helpers as slamd_e2e_test.cpp, shared for further end-to-end tests.)

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace slamd::test {

// A datagram socket standing in for systemd's notify socket. Like PID 1 it
// reads all the time (a full datagram queue would block sd_notify).
class NotifySocket {
public:
    explicit NotifySocket(const std::string& path) {
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
        EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
        reader_ = std::thread([this] {
            while (!stop_) {
                pollfd p{fd_, POLLIN, 0};
                if (::poll(&p, 1, 20) <= 0) continue;
                char buf[4096];
                const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
                if (n <= 0) continue;
                std::lock_guard<std::mutex> lock(mutex_);
                messages_.emplace_back(buf, static_cast<std::size_t>(n));
            }
        });
    }
    ~NotifySocket() {
        stop_ = true;
        reader_.join();
        ::close(fd_);
    }
    NotifySocket(const NotifySocket&) = delete;
    NotifySocket& operator=(const NotifySocket&) = delete;

    // True once a message containing `what` arrived, within the timeout.
    bool waitFor(const std::string& what, int timeoutMs) {
        for (int waited = 0; waited <= timeoutMs; waited += 10) {
            if (count(what) > 0) return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return false;
    }
    int count(const std::string& what) {
        std::lock_guard<std::mutex> lock(mutex_);
        int n = 0;
        for (const auto& m : messages_) n += m.find(what) != std::string::npos;
        return n;
    }

private:
    int fd_;
    std::atomic<bool> stop_{false};
    std::thread reader_;
    std::mutex mutex_;
    std::vector<std::string> messages_;
};

// slamd with `args`, the test's environment minus any systemd variables plus
// `extraEnv`, stderr to `log`.
inline pid_t spawnSlamd(const std::vector<std::string>& args, const std::vector<std::string>& extraEnv,
                        const std::string& log) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "NOTIFY_SOCKET=", 14) && std::strncmp(*e, "WATCHDOG_", 9) && std::strncmp(*e, "LISTEN_", 7))
            env.emplace_back(*e);
    env.insert(env.end(), extraEnv.begin(), extraEnv.end());
    std::vector<char*> argv{const_cast<char*>(SLAMD_BIN)}, envp;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    EXPECT_EQ(posix_spawn(&pid, SLAMD_BIN, &fa, nullptr, argv.data(), envp.data()), 0);
    posix_spawn_file_actions_destroy(&fa);
    return pid;
}

// Exit code (128 + signal when killed), or -1 after killing it on timeout.
inline int waitExit(pid_t pid, int timeoutMs) {
    for (int waited = 0; waited < timeoutMs; waited += 10) {
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return -1;
}

// Kills and reaps the slamd it holds when the test leaves early (a failed
// ASSERT returns from the test body before its SIGTERM), so that no daemon
// outlives its test. One already reaped by waitExit() is left alone.
struct ReapOnExit {
    pid_t pid;
    ~ReapOnExit() {
        if (pid <= 0 || ::waitpid(pid, nullptr, WNOHANG) != 0) return;  // reaped, gone or not ours
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
    }
};

struct CtlRun {
    int rc;
    std::string out;
};

inline CtlRun slamctl(const std::string& socket, const std::string& args) {
    const std::string cmd = std::string(SLAMCTL_BIN) + " --socket " + socket + " " + args + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int st = ::pclose(p);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// `slamctl --json status` every `intervalMs` until `done` holds or
// `timeoutS` passed: the last status that came back, {} when none did. A
// call that fails (the socket not there yet) is tried again.
template <typename Pred>
nlohmann::json waitStatus(const std::string& sock, double timeoutS, Pred done, int intervalMs = 100) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutS);
    nlohmann::json st = nlohmann::json::object();
    do {
        const CtlRun r = slamctl(sock, "--json status");
        if (r.rc == 0) {
            st = nlohmann::json::parse(r.out)["result"];
            if (done(st)) return st;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(intervalMs));
    } while (std::chrono::steady_clock::now() < until);
    return st;
}

// Cpus_allowed_list of every thread of `pid`, by thread id.
inline std::map<int, std::string> taskCpus(pid_t pid) {
    std::map<int, std::string> out;
    const std::string base = "/proc/" + std::to_string(pid) + "/task";
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(base, ec)) {
        std::ifstream in(e.path().string() + "/status");
        std::string line;
        while (std::getline(in, line))
            if (line.rfind("Cpus_allowed_list:", 0) == 0) {
                out[std::stoi(e.path().filename().string())] = line.substr(line.find_first_not_of(" \t", 18));
                break;
            }
    }
    return out;
}

}  // namespace slamd::test
