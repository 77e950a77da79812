#include "dse/results_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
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

// An integer field in [lo, hi]. nlohmann::json's get<int>() of a number
// beyond the type's range (a float in JSON once it has too many digits) is
// a cast with undefined behaviour, so the type and range are checked first.
kpn::Result<long long> integerIn(const nlohmann::json& v, const std::string& key, long long lo, long long hi) {
    const bool fits = v.is_number_unsigned() ? v.get<unsigned long long>() <= static_cast<unsigned long long>(hi)
                                             : v.is_number_integer();
    if (fits) {
        const long long n = v.get<long long>();
        if (n >= lo && n <= hi) return n;
    }
    return kpn::Error("key '" + key + "': expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + v.dump());
}

kpn::Result<std::map<std::string, long long>> integerMap(const nlohmann::json& j, const std::string& key,
                                                         long long lo, long long hi) {
    const nlohmann::json& m = j.at(key);
    if (!m.is_object()) return kpn::Error("key '" + key + "': expected an object, got " + m.dump());
    std::map<std::string, long long> out;
    for (const auto& [name, v] : m.items()) {
        auto n = integerIn(v, key + "." + name, lo, hi);
        if (!n) return n.error();
        out[name] = *n;
    }
    return out;
}

// Structural errors (a missing key, a string where a number belongs) throw
// nlohmann::json's exceptions, as before; an integer out of its type's
// range is an error.
kpn::Result<MeasuredRecord> fromJson(const nlohmann::json& j) {
    constexpr long long kMin = std::numeric_limits<long long>::min(), kMax = std::numeric_limits<long long>::max();
    MeasuredRecord r;
    r.point.config.mapping = j.at("mapping").get<std::string>();
    auto freq = integerMap(j, "freq_mhz", 1, 100000);
    if (!freq) return freq.error();
    for (const auto& [cluster, mhz] : *freq) r.point.config.freqMhz[cluster] = static_cast<int>(mhz);
    r.point.fps = j.at("fps").get<double>();
    r.point.powerW = j.at("power_w").get<double>();
    r.durationS = j.at("duration_s").get<double>();
    auto frames = integerIn(j.at("frames"), "frames", kMin, kMax);
    if (!frames) return frames.error();
    r.frames = *frames;
    auto samples = integerIn(j.at("power_samples"), "power_samples", std::numeric_limits<int>::min(),
                             std::numeric_limits<int>::max());
    if (!samples) return samples.error();
    r.powerSamples = static_cast<int>(*samples);
    auto target = integerMap(j, "target_khz", kMin, kMax), minCur = integerMap(j, "min_cur_khz", kMin, kMax);
    if (!target) return target.error();
    if (!minCur) return minCur.error();
    r.targetKhz = std::move(*target);
    r.minCurKhz = std::move(*minCur);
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
            auto parsed = fromJson(nlohmann::json::parse(line));
            if (!parsed)
                return kpn::Error(path + ":" + std::to_string(lineNo) + ": " + parsed.error().message);
            MeasuredRecord r = std::move(*parsed);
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
