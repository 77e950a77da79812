#include "dse/power_source.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "sysfs_file.h"  // slamd (daemon/src)

namespace dse {

namespace {

kpn::Result<double> parseWatts(const std::string& text, const std::string& where) {
    char* end = nullptr;
    const double w = std::strtod(text.c_str(), &end);
    while (end && (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n')) ++end;
    if (end == text.c_str() || (end && *end != '\0') || !(w >= 0.0))
        return kpn::Error(where + ": expected watts >= 0, got '" + text + "'");
    return w;
}

class HwmonPowerSource : public PowerSource {
public:
    explicit HwmonPowerSource(std::string path) : path_(std::move(path)) {}
    kpn::Result<double> readWatts() override {
        auto uw = slamd::readLong(path_);
        if (!uw) return uw.error();
        return static_cast<double>(*uw) * 1e-6;
    }

private:
    std::string path_;
};

class HwmonViPowerSource : public PowerSource {
public:
    HwmonViPowerSource(std::string current, std::string voltage)
        : current_(std::move(current)), voltage_(std::move(voltage)) {}
    kpn::Result<double> readWatts() override {
        auto ma = slamd::readLong(current_);
        if (!ma) return ma.error();
        auto mv = slamd::readLong(voltage_);
        if (!mv) return mv.error();
        return static_cast<double>(*ma) * static_cast<double>(*mv) * 1e-6;
    }

private:
    std::string current_;
    std::string voltage_;
};

class CommandPowerSource : public PowerSource {
public:
    explicit CommandPowerSource(std::string command) : command_(std::move(command)) {}
    kpn::Result<double> readWatts() override {
        FILE* pipe = ::popen(command_.c_str(), "r");
        if (!pipe) return kpn::Error("power command '" + command_ + "': cannot start");
        std::string out;
        char buf[256];
        while (std::fgets(buf, sizeof(buf), pipe)) out += buf;
        const int status = ::pclose(pipe);
        if (status != 0)
            return kpn::Error("power command '" + command_ + "': exited with status " +
                              std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1));
        const size_t nl = out.find('\n');
        return parseWatts(out.substr(0, nl), "power command '" + command_ + "'");
    }

private:
    std::string command_;
};

// Keeps the device open and reads whatever arrived since the last call; the
// newest complete line is the reading. Configure a tty's speed beforehand
// (stty -F /dev/ttyUSB0 115200 raw).
class SerialPowerSource : public PowerSource {
public:
    SerialPowerSource(std::string path, int column) : path_(std::move(path)), column_(column) {}
    ~SerialPowerSource() override {
        if (fd_ >= 0) ::close(fd_);
    }
    SerialPowerSource(const SerialPowerSource&) = delete;
    SerialPowerSource& operator=(const SerialPowerSource&) = delete;

    kpn::Result<double> readWatts() override {
        if (fd_ < 0) {
            fd_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
            if (fd_ < 0)
                return kpn::Error(path_ + ": cannot open power meter: " + std::strerror(errno));
        }
        char buf[4096];
        for (;;) {
            const ssize_t n = ::read(fd_, buf, sizeof(buf));
            if (n > 0) {
                pending_.append(buf, static_cast<size_t>(n));
                continue;
            }
            if (n < 0 && errno == EINTR) continue;
            if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK)
                return kpn::Error(path_ + ": read failed: " + std::strerror(errno));
            break;
        }
        for (size_t nl = pending_.find('\n'); nl != std::string::npos; nl = pending_.find('\n')) {
            const std::string line = pending_.substr(0, nl);
            pending_.erase(0, nl + 1);
            if (line.empty() || line[0] == '#') continue;
            auto w = columnWatts(line);
            if (!w) return w.error();
            last_ = *w;
            haveLast_ = true;
        }
        if (!haveLast_) return kpn::Error(path_ + ": no complete CSV line from the power meter yet");
        return last_;
    }

private:
    kpn::Result<double> columnWatts(const std::string& line) const {
        std::istringstream is(line);
        std::string field;
        for (int i = 0; std::getline(is, field, ','); ++i)
            if (i == column_) return parseWatts(field, path_ + ": column " + std::to_string(column_));
        return kpn::Error(path_ + ": line '" + line + "' has no column " + std::to_string(column_));
    }

    std::string path_;
    int column_;
    int fd_ = -1;
    std::string pending_;
    double last_ = 0.0;
    bool haveLast_ = false;
};

}  // namespace

kpn::Result<std::unique_ptr<PowerSource>> makePowerSource(const PowerSourceConfig& c) {
    std::unique_ptr<PowerSource> p;
    if (c.type == "hwmon") p = std::make_unique<HwmonPowerSource>(c.path);
    else if (c.type == "hwmon_vi") p = std::make_unique<HwmonViPowerSource>(c.currentPath, c.voltagePath);
    else if (c.type == "command") p = std::make_unique<CommandPowerSource>(c.command);
    else if (c.type == "serial") p = std::make_unique<SerialPowerSource>(c.path, c.column);
    else return kpn::Error("power source type '" + c.type + "': expected hwmon, hwmon_vi, command or serial");
    return p;
}

}  // namespace dse
