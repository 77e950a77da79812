#pragma once
// The measurement log of `slam-dse measure`: one JSON object per line
// (JSONL), appended and fsync'ed after every configuration, so an interrupted
// exploration resumes where it stopped: configurations already in the log
// are skipped, and a line cut short by a kill is dropped on open.
// Bound to one thread; one writer per file.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "dse/design_point.h"
#include "kpn/result.h"

namespace dse {

struct MeasuredRecord {
    DesignPoint point;
    double durationS = 0.0;
    long long frames = 0;
    int powerSamples = 0;
    std::map<std::string, long long> targetKhz;  // per cluster, as applied
    std::map<std::string, long long> minCurKhz;  // lowest scaling_cur_freq seen
    double maxTempC = 0.0;                       // hottest thermal zone seen (0: none)
    bool throttled = false;
};

// Whether the board did not hold the record's configuration: logged
// throttled, or a cluster's frequency read back below its target.
bool wasThrottled(const MeasuredRecord& record);

// Why, in words, e.g. "big read back 1800 MHz at the lowest, 2000 MHz asked;
// hottest zone 61.5 C". Empty when not throttled.
std::string throttleReason(const MeasuredRecord& record);

class ResultsLog {
public:
    static kpn::Result<ResultsLog> open(const std::string& path);

    const std::vector<MeasuredRecord>& records() const { return records_; }
    bool contains(const std::string& configKey) const { return keys_.count(configKey) > 0; }
    kpn::Status append(const MeasuredRecord& record);

private:
    explicit ResultsLog(std::string path) : path_(std::move(path)) {}

    std::string path_;
    std::vector<MeasuredRecord> records_;
    std::set<std::string> keys_;
};

}  // namespace dse
