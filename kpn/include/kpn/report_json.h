#pragma once
// nlohmann::json conversions of the monitoring structs (header-only, so kpn
// itself does not depend on nlohmann-json; include this where JSON is wanted,
// e.g. slamd's status socket):
//
//   nlohmann::json j = kpn::makeReport(graph.snapshot());

#include <nlohmann/json.hpp>

#include "kpn/graph_snapshot.h"
#include "kpn/report.h"

namespace kpn {

inline void to_json(nlohmann::json& j, const ChannelStats& c) {
    j = nlohmann::json{{"name", c.name},
                       {"writer", c.writerProcess},
                       {"reader", c.readerProcess},
                       {"capacity", c.capacity},
                       {"wait", toString(c.strategy)},
                       {"written", c.written},
                       {"tokens", c.tokens},
                       {"fill", c.fill},
                       {"high_water", c.highWater},
                       {"writer_blocked_ns", c.writerBlockedNs},
                       {"reader_blocked_ns", c.readerBlockedNs},
                       {"closed", c.closed},
                       {"cancelled", c.cancelled}};
}

inline void to_json(nlohmann::json& j, const WaitStats& w) {
    j = nlohmann::json{{"what", w.what}, {"producer", w.producer}, {"blocked_ns", w.blockedNs}};
}

inline void to_json(nlohmann::json& j, const ProcessStats& p) {
    j = nlohmann::json{{"name", p.name},
                       {"group", p.group},
                       {"helper", p.helper},
                       {"cores", p.cores},
                       {"state", toString(p.state)},
                       {"elapsed_ns", p.elapsedNs},
                       {"blocked_ns", p.blockedNs},
                       {"busy_ns", p.busyNs},
                       {"waits", p.waits}};
}

inline void to_json(nlohmann::json& j, const GraphSnapshot& s) {
    j = nlohmann::json{
        {"elapsed_ns", s.elapsedNs}, {"processes", s.processes}, {"channels", s.channels}};
}

inline void to_json(nlohmann::json& j, const ProcessShare& p) {
    j = nlohmann::json{
        {"name", p.name}, {"busy_share", p.busyShare}, {"blocked_share", p.blockedShare}};
}

inline void to_json(nlohmann::json& j, const ChannelShare& c) {
    j = nlohmann::json{{"name", c.name},
                       {"writer_blocked_share", c.writerBlockedShare},
                       {"reader_blocked_share", c.readerBlockedShare}};
}

inline void to_json(nlohmann::json& j, const WaitShare& w) {
    j = nlohmann::json{{"process", w.process},
                       {"what", w.what},
                       {"producer", w.producer},
                       {"blocked_share", w.blockedShare}};
}

inline void to_json(nlohmann::json& j, const Report& r) {
    j = nlohmann::json{{"snapshot", r.snapshot},
                       {"processes", r.processes},
                       {"channels", r.channels},
                       {"waits", r.waits},
                       {"unit_waits", r.unitWaits},
                       {"bottleneck", r.bottleneck},
                       {"bottleneck_process", r.bottleneckProcess},
                       {"bottleneck_busy_share", r.bottleneckBusyShare},
                       {"fifo_evidence", r.fifoEvidence},
                       {"input_bound", r.inputBound},
                       {"reason", r.reason}};
}

}  // namespace kpn
