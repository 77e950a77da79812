#include "kpn/report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace kpn {
namespace {

double share(std::uint64_t part, std::uint64_t whole) {
    return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

std::string percent(double s) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%.0f%%", 100.0 * s);
    return buf;
}

}  // namespace

Report makeReport(const GraphSnapshot& snapshot) {
    Report r;
    r.snapshot = snapshot;
    for (const ProcessStats& p : snapshot.processes) {
        r.processes.push_back(
            {p.name, share(p.busyNs, p.elapsedNs), share(p.blockedNs, p.elapsedNs)});
    }
    for (const ChannelStats& c : snapshot.channels) {
        r.channels.push_back({c.name, share(c.writerBlockedNs, snapshot.elapsedNs),
                              share(c.readerBlockedNs, snapshot.elapsedNs)});
    }
    for (const ProcessStats& p : snapshot.processes)
        for (const WaitStats& w : p.waits)
            r.waits.push_back({p.name, w.what, w.producer, share(w.blockedNs, snapshot.elapsedNs)});
    if (r.processes.empty()) {
        r.reason = "the graph has no process";
        return r;
    }
    // Candidates: plain processes and replicated groups. Replicas are dealt
    // tokens round-robin, so a group goes no faster than its busiest replica:
    // that replica's share is the group's (the mean would hide a group whose
    // work all lands on one replica).
    struct Unit {
        std::string name;
        double busySum = 0.0;
        int replicas = 0;
        double busiest = -1.0;
        std::string busiestName;
        double mean() const { return replicas ? busySum / replicas : 0.0; }
        double busy() const { return replicas ? busiest : 0.0; }
    };
    std::vector<Unit> units;
    auto unitOf = [&](const ProcessStats& p) { return p.group.empty() ? p.name : p.group; };
    for (std::size_t i = 0; i < snapshot.processes.size(); ++i) {
        const ProcessStats& p = snapshot.processes[i];
        const std::string name = unitOf(p);
        auto u =
            std::find_if(units.begin(), units.end(), [&](const Unit& x) { return x.name == name; });
        if (u == units.end()) {
            Unit unit;
            unit.name = name;
            u = units.insert(units.end(), std::move(unit));
        }
        if (p.helper) continue;
        const double busy = r.processes[i].busyShare;
        u->busySum += busy;
        ++u->replicas;
        if (busy > u->busiest) {
            u->busiest = busy;
            u->busiestName = p.name;
        }
    }
    auto top = std::max_element(units.begin(), units.end(),
                                [](const Unit& a, const Unit& b) { return a.busy() < b.busy(); });
    auto unitOfName = [&](const std::string& process) -> std::string {
        for (const ProcessStats& p : snapshot.processes) {
            if (p.name == process) return unitOf(p);
        }
        return process;
    };
    auto isUnit = [&](const std::string& name) {
        return std::any_of(units.begin(), units.end(), [&](const Unit& u) { return u.name == name; });
    };
    // Declared waits summed per waiting unit: a group's replicas take turns
    // in a sequential part, so their waits add up.
    for (const WaitShare& w : r.waits) {
        const std::string waiter = unitOfName(w.process), producer = unitOfName(w.producer);
        auto u = std::find_if(r.unitWaits.begin(), r.unitWaits.end(), [&](const WaitShare& x) {
            return x.process == waiter && x.what == w.what && x.producer == producer;
        });
        if (u == r.unitWaits.end()) u = r.unitWaits.insert(r.unitWaits.end(), {waiter, w.what, producer, 0.0});
        u->blockedShare = std::min(1.0, u->blockedShare + w.blockedShare);
    }
    // A candidate that spends most of the run in declared waits for another
    // unit's results is paced by that unit: its busy share is high only
    // because it does its own work in between (the chain of a feedback path).
    // One hop: the unit waited for is the bottleneck.
    std::ostringstream why;
    bool deferred = false;
    {
        const WaitShare* most = nullptr;
        for (const WaitShare& w : r.unitWaits)
            if (w.process == top->name && w.producer != top->name && isUnit(w.producer) &&
                (!most || w.blockedShare > most->blockedShare))
                most = &w;
        if (most && most->blockedShare >= kBlockedEvidenceShare) {
            why << top->name << " has the highest busy share (" << percent(top->busy()) << ") but waits for "
                << most->producer << "'s " << most->what << " " << percent(most->blockedShare) << " of the run; ";
            top = std::find_if(units.begin(), units.end(), [&](const Unit& u) { return u.name == most->producer; });
            deferred = true;
        }
    }
    r.bottleneck = top->name;
    r.bottleneckProcess = top->busiestName.empty() ? top->name : top->busiestName;
    r.bottleneckBusyShare = top->busy();

    auto inUnit = [&](const std::string& process) { return unitOfName(process) == top->name; };
    // Other units' declared waits for the bottleneck: evidence like channel waits.
    std::vector<const WaitShare*> feedback;
    std::vector<char> feedbackUsed;
    for (const WaitShare& w : r.unitWaits)
        if (w.producer == top->name && w.process != top->name) feedback.push_back(&w);
    feedbackUsed.assign(feedback.size(), 0);
    auto feedbackOf = [&](const std::string& unit) -> int {
        for (std::size_t i = 0; i < feedback.size(); ++i) {
            if (feedback[i]->process == unit) return static_cast<int>(i);
        }
        return -1;
    };
    // The paper's FIFO criterion: upstream waits on full to feed it and
    // downstream waits on empty for its output.
    why << top->name << (deferred ? " has busy share " : " has the highest busy share ") << "("
        << percent(top->busy());
    if (top->replicas > 1)
        why << " on " << top->busiestName << ", its busiest replica; mean " << percent(top->mean());
    why << ")";
    bool evidence = true;
    int sides = 0;
    for (std::size_t i = 0; i < snapshot.channels.size(); ++i) {
        const ChannelStats& c = snapshot.channels[i];
        const ChannelShare& cs = r.channels[i];
        const bool readerIn = inUnit(c.readerProcess);
        const bool writerIn = inUnit(c.writerProcess);
        if (readerIn && !writerIn) {
            ++sides;
            why << "; writer of " << c.name << " blocked on full "
                << percent(cs.writerBlockedShare);
            double upstream = cs.writerBlockedShare;
            if (const int f = feedbackOf(unitOfName(c.writerProcess)); f >= 0) {
                const WaitShare& w = *feedback[static_cast<std::size_t>(f)];
                why << ", waiting for its " << w.what << " " << percent(w.blockedShare);
                upstream = std::max(upstream, w.blockedShare);
                feedbackUsed[static_cast<std::size_t>(f)] = 1;
            }
            evidence = evidence && upstream >= kBlockedEvidenceShare;
        }
        if (writerIn && !readerIn) {
            ++sides;
            why << "; reader of " << c.name << " blocked on empty "
                << percent(cs.readerBlockedShare);
            evidence = evidence && cs.readerBlockedShare >= kBlockedEvidenceShare;
        }
    }
    for (std::size_t i = 0; i < feedback.size(); ++i) {
        if (feedbackUsed[i]) continue;
        ++sides;
        why << "; " << feedback[i]->process << " waiting for its " << feedback[i]->what << " "
            << percent(feedback[i]->blockedShare);
        evidence = evidence && feedback[i]->blockedShare >= kBlockedEvidenceShare;
    }
    r.fifoEvidence = evidence && sides > 0;
    why << (r.fifoEvidence ? " (FIFO evidence agrees)" : " (FIFO evidence does not confirm)");
    // Waits for something outside the graph: the graph waits for its input.
    for (const WaitShare& w : r.unitWaits) {
        if (isUnit(w.producer) || w.blockedShare < kBlockedEvidenceShare) continue;
        r.inputBound = true;
        why << "; the network keeps up with its input: " << w.process << " waited for " << w.what << " from "
            << w.producer << " " << percent(w.blockedShare) << " of the run";
        break;
    }
    r.reason = why.str();
    return r;
}

std::string formatReport(const Report& r) {
    std::ostringstream os;
    char line[256];
    os << "KPN report after " << r.snapshot.elapsedNs / 1000000 << " ms\n";
    std::snprintf(line, sizeof(line), "%-24s %-10s %-9s %7s %8s\n", "process", "cores", "state",
                  "busy", "blocked");
    os << line;
    for (std::size_t i = 0; i < r.processes.size(); ++i) {
        const ProcessStats& p = r.snapshot.processes[i];
        std::string cores;
        for (int c : p.cores) {
            if (!cores.empty()) cores += ',';
            cores += std::to_string(c);
        }
        std::snprintf(line, sizeof(line), "%-24s %-10s %-9s %7s %8s\n", p.name.c_str(),
                      cores.empty() ? "any" : cores.c_str(), toString(p.state),
                      percent(r.processes[i].busyShare).c_str(),
                      percent(r.processes[i].blockedShare).c_str());
        os << line;
    }
    std::snprintf(line, sizeof(line), "%-36s %8s %9s %10s %11s %11s\n", "channel", "tokens", "fill",
                  "high-water", "full-wait", "empty-wait");
    os << line;
    for (std::size_t i = 0; i < r.channels.size(); ++i) {
        const ChannelStats& c = r.snapshot.channels[i];
        std::snprintf(line, sizeof(line), "%-36s %8llu %4zu/%-4zu %10zu %11s %11s\n",
                      c.name.c_str(), static_cast<unsigned long long>(c.tokens), c.fill, c.capacity,
                      c.highWater, percent(r.channels[i].writerBlockedShare).c_str(),
                      percent(r.channels[i].readerBlockedShare).c_str());
        os << line;
    }
    if (!r.waits.empty()) {
        std::snprintf(line, sizeof(line), "%-24s %-24s %-12s %8s\n", "wait outside channels",
                      "for", "from", "blocked");
        os << line;
        for (const WaitShare& w : r.waits) {
            std::snprintf(line, sizeof(line), "%-24s %-24s %-12s %8s\n", w.process.c_str(),
                          w.what.c_str(), w.producer.c_str(), percent(w.blockedShare).c_str());
            os << line;
        }
    }
    os << "bottleneck: " << (r.bottleneck.empty() ? "none" : r.bottleneck) << " - " << r.reason
       << "\n";
    return os.str();
}

}  // namespace kpn
