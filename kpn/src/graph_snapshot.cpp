#include "kpn/graph_snapshot.h"

#include <algorithm>

namespace kpn {
namespace {

std::uint64_t minus(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : 0; }

template <typename T>
const T* byName(const std::vector<T>& v, const std::string& name) {
    auto it = std::find_if(v.begin(), v.end(), [&](const T& x) { return x.name == name; });
    return it == v.end() ? nullptr : &*it;
}

}  // namespace

GraphSnapshot snapshotDifference(const GraphSnapshot& later, const GraphSnapshot& earlier) {
    if (later.elapsedNs < earlier.elapsedNs) return later;
    GraphSnapshot d = later;
    d.elapsedNs = later.elapsedNs - earlier.elapsedNs;
    for (ProcessStats& p : d.processes) {
        const ProcessStats* e = byName(earlier.processes, p.name);
        if (!e) continue;
        p.elapsedNs = minus(p.elapsedNs, e->elapsedNs);
        p.blockedNs = std::min(minus(p.blockedNs, e->blockedNs), p.elapsedNs);
        p.busyNs = p.elapsedNs - p.blockedNs;
        p.serialScopes = minus(p.serialScopes, e->serialScopes);
        p.serialMoved = minus(p.serialMoved, e->serialMoved);
        p.workerNs = minus(p.workerNs, e->workerNs);
        for (WaitStats& w : p.waits) {
            auto ew = std::find_if(e->waits.begin(), e->waits.end(), [&](const WaitStats& x) {
                return x.what == w.what && x.producer == w.producer;
            });
            if (ew != e->waits.end()) w.blockedNs = minus(w.blockedNs, ew->blockedNs);
            w.blockedNs = std::min(w.blockedNs, p.blockedNs);
        }
    }
    for (ChannelStats& c : d.channels) {
        const ChannelStats* e = byName(earlier.channels, c.name);
        if (!e) continue;
        c.tokens = minus(c.tokens, e->tokens);
        c.written = minus(c.written, e->written);
        c.writerBlockedNs = minus(c.writerBlockedNs, e->writerBlockedNs);
        c.readerBlockedNs = minus(c.readerBlockedNs, e->readerBlockedNs);
    }
    return d;
}

GraphSnapshot SnapshotWindow::update(const GraphSnapshot& now) {
    if (!started_ || now.elapsedNs < newer_.elapsedNs) {
        older_ = GraphSnapshot{};  // the start: every counter zero
        newer_ = now;
        started_ = true;
    } else if (now.elapsedNs - newer_.elapsedNs >= windowNs_ / 2) {
        older_ = std::move(newer_);
        newer_ = now;
    }
    return snapshotDifference(now, older_);
}

}  // namespace kpn
