#include "dse/results_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kpn/log.h"

namespace dse {

namespace {

nlohmann::json toJson(const MeasuredRecord& r) {
    nlohmann::json j;
    j["key"] = r.point.config.key();
    j["mapping"] = r.point.config.mapping;
    j["freq_mhz"] = r.point.config.freqMhz;
    j["fps"] = r.point.fps;
    j["power_w"] = r.point.powerW;
    j["duration_s"] = r.durationS;
    j["frames"] = r.frames;
    j["power_samples"] = r.powerSamples;
    j["target_khz"] = r.targetKhz;
    j["min_cur_khz"] = r.minCurKhz;
    j["max_temp_c"] = r.maxTempC;
    j["throttled"] = r.throttled;
    return j;
}

MeasuredRecord fromJson(const nlohmann::json& j) {
    MeasuredRecord r;
    r.point.config.mapping = j.at("mapping").get<std::string>();
    r.point.config.freqMhz = j.at("freq_mhz").get<std::map<std::string, int>>();
    r.point.fps = j.at("fps").get<double>();
    r.point.powerW = j.at("power_w").get<double>();
    r.durationS = j.at("duration_s").get<double>();
    r.frames = j.at("frames").get<long long>();
    r.powerSamples = j.at("power_samples").get<int>();
    r.targetKhz = j.at("target_khz").get<std::map<std::string, long long>>();
    r.minCurKhz = j.at("min_cur_khz").get<std::map<std::string, long long>>();
    r.maxTempC = j.at("max_temp_c").get<double>();
    r.throttled = j.at("throttled").get<bool>();
    return r;
}

}  // namespace

bool wasThrottled(const MeasuredRecord& r) {
    if (r.throttled) return true;
    for (const auto& [cluster, khz] : r.targetKhz) {
        auto it = r.minCurKhz.find(cluster);
        if (it != r.minCurKhz.end() && it->second < khz) return true;
    }
    return false;
}

std::string throttleReason(const MeasuredRecord& r) {
    if (!wasThrottled(r)) return "";
    std::string s;
    for (const auto& [cluster, khz] : r.targetKhz) {
        auto it = r.minCurKhz.find(cluster);
        if (it == r.minCurKhz.end() || it->second >= khz) continue;
        if (!s.empty()) s += ", ";
        s += cluster + " read back " + std::to_string(it->second / 1000) +
             " MHz at the lowest, " + std::to_string(khz / 1000) + " MHz asked";
    }
    if (s.empty()) s = "logged as throttled (every frequency read back at its target)";
    if (r.maxTempC > 0.0) {
        char buf[64];
        std::snprintf(buf, sizeof(buf), "; hottest zone %.1f C", r.maxTempC);
        s += buf;
    }
    return s;
}

kpn::Result<ResultsLog> ResultsLog::open(const std::string& path) {
    ResultsLog log(path);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return log;
    std::ifstream in(path, std::ios::binary);
    if (!in) return kpn::Error(path + ": cannot open for reading");
    std::string text;
    char buf[65536];
    while (in.read(buf, sizeof(buf)) || in.gcount() > 0)
        text.append(buf, static_cast<size_t>(in.gcount()));
    // A kill between write and newline leaves a partial last line: drop it.
    const size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (complete != text.size()) {
        KPN_LOG_WARN("slam-dse") << path << ": dropping an incomplete last line ("
                                 << text.size() - complete << " bytes) left by an interruption";
        std::filesystem::resize_file(path, complete, ec);
        if (ec) return kpn::Error(path + ": cannot truncate the incomplete last line: " +
                                  ec.message());
    }
    size_t lineNo = 0, start = 0;
    while (start < complete) {
        const size_t end = text.find('\n', start);
        const std::string line = text.substr(start, end - start);
        start = end + 1;
        ++lineNo;
        if (line.empty()) continue;
        try {
            MeasuredRecord r = fromJson(nlohmann::json::parse(line));
            const std::string key = r.point.config.key();
            if (!log.keys_.insert(key).second)
                return kpn::Error(path + ":" + std::to_string(lineNo) + ": configuration " + key +
                                  " appears twice");
            log.records_.push_back(std::move(r));
        } catch (const nlohmann::json::exception& e) {
            return kpn::Error(path + ":" + std::to_string(lineNo) +
                              ": expected a measurement record: " + e.what());
        }
    }
    return log;
}

kpn::Status ResultsLog::append(const MeasuredRecord& record) {
    const std::string key = record.point.config.key();
    if (keys_.count(key)) return kpn::Error(path_ + ": configuration " + key + " already logged");
    const std::string line = toJson(record).dump() + "\n";
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) return kpn::Error(path_ + ": cannot open for appending: " + std::strerror(errno));
    size_t done = 0;
    while (done < line.size()) {
        const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            return kpn::Error(path_ + ": write failed: " + std::strerror(err));
        }
        done += static_cast<size_t>(n);
    }
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced) return kpn::Error(path_ + ": fsync failed: " + std::strerror(errno));
    keys_.insert(key);
    records_.push_back(record);
    return kpn::Status::success();
}

}  // namespace dse
