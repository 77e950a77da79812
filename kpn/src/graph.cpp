#include "kpn/graph.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <exception>
#include <set>

#include "graph_node.h"
#include "kpn/log.h"

namespace kpn {
namespace {

int pinThread(pthread_t thread, const std::vector<int>& cores) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : cores) CPU_SET(c, &set);
    return pthread_setaffinity_np(thread, sizeof(set), &set);
}

int pinThread(std::thread& thread, const std::vector<int>& cores) {
    return pinThread(thread.native_handle(), cores);
}

std::vector<int> threadAffinity(const std::thread& thread) {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cores;
    if (pthread_getaffinity_np(const_cast<std::thread&>(thread).native_handle(), sizeof(set), &set) != 0)
        return cores;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cores.push_back(c);
    return cores;
}

std::string pinError(const std::string& process, const std::vector<int>& cores, int err) {
    return "process '" + process + "': pinning to cores " + formatCpuList(cores) +
           " failed: pthread_setaffinity_np: " + std::strerror(err);
}

}  // namespace

std::uint64_t monotonicNs() {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::steady_clock::now().time_since_epoch())
                                          .count());
}

const char* toString(ProcessState state) {
    switch (state) {
        case ProcessState::Idle:
            return "idle";
        case ProcessState::Running:
            return "running";
        case ProcessState::Finished:
            return "finished";
        case ProcessState::Failed:
            return "failed";
    }
    return "?";
}

Graph::Graph() = default;

Graph::~Graph() {
    if (started_.load() && !waited_) {
        cancel();
        for (auto& n : nodes_) {
            if (n->thread.joinable()) n->thread.join();
        }
    }
}

Status Graph::checkName(const std::string& name) const {
    if (name.empty()) return Error("process name is empty");
    if (name.find_first_of(".#") != std::string::npos) {
        return Error("process name '" + name +
                     "' contains '.' or '#' (reserved for ports and replicas)");
    }
    if (find(name) || groups_.count(name))
        return Error("process name '" + name + "' is already used");
    if (started_.load()) return Error("cannot add process '" + name + "': the graph has started");
    return Status::success();
}

Graph::Node* Graph::addNode(std::string name, std::unique_ptr<Process> process) {
    auto node = std::make_unique<Node>();
    process->name_ = std::move(name);
    node->process = std::move(process);
    node->process->startWorker_ = [this, n = node.get()](std::function<void()> body) {
        return startWorker(*n, std::move(body));
    };
    nodes_.push_back(std::move(node));
    return nodes_.back().get();
}

Result<Process*> Graph::add(std::string name, std::unique_ptr<Process> process) {
    if (!process) return Error("process '" + name + "' is null");
    if (Status s = checkName(name); !s) return s.error();
    return addNode(std::move(name), std::move(process))->process.get();
}

Process* Graph::find(std::string_view name) const {
    for (const auto& n : nodes_) {
        if (n->process->name() == name) return n->process.get();
    }
    return nullptr;
}

std::vector<std::string> Graph::processNames() const {
    std::vector<std::string> names;
    for (const auto& n : nodes_) names.push_back(n->process->name());
    return names;
}

Status Graph::connect(OutPortBase& out, InPortBase& in, const ChannelOptions& options) {
    if (started_.load())
        return Error("cannot connect " + out.fullName() + ": the graph has started");
    if (find(out.owner().name()) != &out.owner() || find(in.owner().name()) != &in.owner()) {
        return Error("cannot connect " + out.fullName() + " to " + in.fullName() +
                     ": both processes must belong to this graph");
    }
    Result<std::shared_ptr<ChannelBase>> channel = out.connectTo(in, options);
    if (!channel) return channel.error();
    (*channel)->setEndpointNames(out.owner().name(), in.owner().name());
    channels_.push_back(std::move(*channel));
    return Status::success();
}

namespace {

// Appends rather than "literal" + std::string(...): the latter trips a GCC 12
// false positive (-Wrestrict) in the inlined string code.
std::string refError(std::string_view ref, std::string_view what, std::string_view process = {},
                     std::string_view rest = {}) {
    std::string m = "'";
    m.append(ref).append("': ").append(what).append(process).append(rest);
    return m;
}

// "proc.port" -> {"proc", "port"}; the port is after the last '.'.
bool splitRef(std::string_view ref, std::string_view* process, std::string_view* port) {
    const std::size_t dot = ref.rfind('.');
    if (dot == std::string_view::npos || dot == 0 || dot + 1 == ref.size()) return false;
    *process = ref.substr(0, dot);
    *port = ref.substr(dot + 1);
    return true;
}

}  // namespace

Result<InPortBase*> Graph::findInPort(std::string_view ref) const {
    std::string_view proc, port;
    if (!splitRef(ref, &proc, &port)) {
        return Error(refError(ref, "expected <process>.<port>"));
    }
    Process* p = find(proc);
    if (auto g = groups_.find(proc); g != groups_.end()) {
        auto s = g->second->splits.find(port);
        if (s == g->second->splits.end()) {
            return Error(refError(ref, "replicated process '", proc, "' has no such input port"));
        }
        p = s->second;
        port = "in";
    }
    if (!p) return Error(refError(ref, "no process '", proc, "'"));
    InPortBase* in = p->input(port);
    if (!in) {
        return Error(refError(ref, "process '", proc, "' has no such input port"));
    }
    return in;
}

Result<OutPortBase*> Graph::findOutPort(std::string_view ref) const {
    std::string_view proc, port;
    if (!splitRef(ref, &proc, &port)) {
        return Error(refError(ref, "expected <process>.<port>"));
    }
    Process* p = find(proc);
    if (auto g = groups_.find(proc); g != groups_.end()) {
        auto m = g->second->merges.find(port);
        if (m == g->second->merges.end()) {
            return Error(refError(ref, "replicated process '", proc, "' has no such output port"));
        }
        p = m->second;
        port = "out";
    }
    if (!p) return Error(refError(ref, "no process '", proc, "'"));
    OutPortBase* out = p->output(port);
    if (!out) {
        return Error(refError(ref, "process '", proc, "' has no such output port"));
    }
    return out;
}

Status Graph::connect(std::string_view from, std::string_view to, const ChannelOptions& options) {
    Result<OutPortBase*> out = findOutPort(from);
    if (!out) return out.error();
    Result<InPortBase*> in = findInPort(to);
    if (!in) return in.error();
    return connect(**out, **in, options);
}

Result<std::vector<std::vector<int>>> Graph::resolve(const Mapping& mapping, CorePolicy policy,
                                                     const CpuInfo& cpus) const {
    for (const auto& [name, cores] : mapping) {
        if (!find(name) && !groups_.count(name)) {
            return Error("mapping names '" + name + "', which is not a process of this graph");
        }
    }

    std::vector<std::vector<int>> out(nodes_.size());
    std::map<std::string, std::set<int>, std::less<>> groupUnion;
    // Explicit entries (by process name, then by group name) first.
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const Node& n = *nodes_[i];
        auto it = mapping.find(n.process->name());
        if (it == mapping.end() && !n.group.empty()) it = mapping.find(n.group);
        if (it == mapping.end()) continue;
        Result<std::vector<int>> cores = resolveCores(n.process->name(), it->second, cpus, policy);
        if (!cores) return cores.error();
        out[i] = std::move(*cores);
        if (!n.group.empty() && !n.helper) groupUnion[n.group].insert(out[i].begin(), out[i].end());
    }
    // A distributor/collector nobody placed shares its replicas' cores:
    // it is mostly blocked, and its hand-offs stay on those cores' caches.
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        const Node& n = *nodes_[i];
        if (!n.helper || !out[i].empty()) continue;
        auto u = groupUnion.find(n.group);
        if (u != groupUnion.end()) out[i].assign(u->second.begin(), u->second.end());
    }
    return out;
}

Status Graph::start(const Mapping& mapping, CorePolicy policy) {
    if (started_.load()) return Error("graph already started (a Graph runs once)");
    for (const auto& n : nodes_) {
        for (const InPortBase* p : n->process->inputs()) {
            if (!p->connected()) return Error("port " + p->fullName() + " is not connected");
        }
        for (const OutPortBase* p : n->process->outputs()) {
            if (!p->connected()) return Error("port " + p->fullName() + " is not connected");
        }
    }
    Result<CpuInfo> cpus = CpuInfo::current();
    if (!cpus) return cpus.error();
    Result<std::vector<std::vector<int>>> cores = resolve(mapping, policy, *cpus);
    if (!cores) return cores.error();
    if (coreSpeed_.empty()) coreSpeed_ = coreSpeeds(cpus->configured);

    started_.store(true);
    startNs_ = monotonicNs();
    std::optional<Error> startError;
    for (std::size_t i = 0; i < nodes_.size() && !startError; ++i) {
        Node& n = *nodes_[i];
        {
            // The handle is assigned under the lock, so that setMapping() and
            // snapshot() never see `alive` before the thread exists. The new
            // thread waits at the gate and takes this lock only when it ends.
            std::lock_guard lock(n.pinMutex);
            n.cores = (*cores)[i];
            n.runOn = n.cores.empty() ? cpus->allowed : n.cores;
            try {
                n.thread = std::thread([this, &n] { runNode(n); });
                n.alive = true;
            } catch (const std::exception& e) {
                startError =
                    Error("process '" + n.process->name() + "': cannot start thread: " + e.what());
            }
        }
        if (startError) break;
        if (!n.cores.empty()) {
            if (int err = pinThread(n.thread, n.cores); err != 0) {
                startError = Error(pinError(n.process->name(), n.cores, err));
            }
        }
    }
    {
        std::lock_guard lock(gateMutex_);
        gateOpen_ = true;
        abortStart_ = startError.has_value();
    }
    gateCv_.notify_all();
    if (startError) {
        for (auto& n : nodes_) {
            if (n->thread.joinable()) n->thread.join();
        }
        waited_ = true;
        return *startError;
    }
    return Status::success();
}

void Graph::runNode(Node& node) {
    {
        std::unique_lock lock(gateMutex_);
        gateCv_.wait(lock, [this] { return gateOpen_; });
        if (abortStart_) {
            std::lock_guard pin(node.pinMutex);
            node.alive = false;
            return;
        }
    }
    Process& p = *node.process;
    node.startNs.store(monotonicNs());
    node.state.store(ProcessState::Running);
    bool failed = false;
    try {
        p.run();
    } catch (const std::exception& e) {
        failed = true;
        fail("process '" + p.name() + "' threw: " + e.what());
    } catch (...) {
        failed = true;
        fail("process '" + p.name() + "' threw a non-standard exception");
    }
    for (OutPortBase* out : p.outputs()) out->close();
    for (InPortBase* in : p.inputs()) {
        if (in->name() != node.ringIn) in->abandon();
    }
    node.endNs.store(monotonicNs());
    node.state.store(failed ? ProcessState::Failed : ProcessState::Finished);
    std::lock_guard pin(node.pinMutex);
    node.alive = false;
}

void Graph::fail(const std::string& message) {
    // Logged once here, where it is found; wait() hands it to the owner.
    KPN_LOG_ERROR("kpn") << message << "; cancelling the graph";
    {
        std::lock_guard lock(errorMutex_);
        if (!firstError_) firstError_ = Error(message);
    }
    for (auto& c : channels_) c->cancel();
}

void Graph::cancel() {
    // Cancelling a graph whose processes have all finished changes nothing:
    // its outputs are complete, and wait() keeps reporting success.
    const bool live =
        !started_.load() || std::any_of(nodes_.begin(), nodes_.end(), [](const auto& n) {
            const ProcessState st = n->state.load();
            return st == ProcessState::Idle || st == ProcessState::Running;
        });
    if (!live) return;
    cancelled_.store(true);
    for (auto& c : channels_) c->cancel();
}

Status Graph::wait() {
    if (!started_.load()) return Error("graph was not started");
    if (!waited_) {
        for (auto& n : nodes_) {
            if (n->thread.joinable()) n->thread.join();
        }
        waited_ = true;
    }
    std::lock_guard lock(errorMutex_);
    if (firstError_) return *firstError_;
    if (cancelled_.load()) return Error("graph cancelled by its owner");
    return Status::success();
}

Status Graph::setMapping(const Mapping& mapping, CorePolicy policy) {
    if (!started_.load())
        return Error("setMapping: the graph has not started (pass the mapping to start())");
    Result<CpuInfo> cpus = CpuInfo::current();
    if (!cpus) return cpus.error();
    Result<std::vector<std::vector<int>>> cores = resolve(mapping, policy, *cpus);
    if (!cores) return cores.error();
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
        Node& n = *nodes_[i];
        std::lock_guard lock(n.pinMutex);
        n.cores = (*cores)[i];
        // Unpinned in the new mapping: give the threads every allowed core back.
        n.runOn = n.cores.empty() ? cpus->allowed : n.cores;
        const std::vector<int>& target = n.runOn;
        {
            std::lock_guard workers(n.workers->mutex);
            for (const WorkerSet::Entry& w : n.workers->running)
                if (int err = pinThread(w.handle, target); err != 0)
                    return Error(pinError(n.process->name(), target, err) + " (a worker thread)");
        }
        if (!n.alive || n.onLeadCores) continue;
        if (int err = pinThread(n.thread, target); err != 0) {
            return Error(pinError(n.process->name(), target, err));
        }
    }
    return Status::success();
}

std::thread Graph::startWorker(Node& node, std::function<void()> body) {
    // Registered and pinned before `body` runs: the thread waits for the
    // set's lock, which is held until then, so setMapping() never misses it
    // and never touches it once it has left the set.
    std::lock_guard pin(node.pinMutex);
    const std::shared_ptr<WorkerSet> set = node.workers;
    std::lock_guard lock(set->mutex);
    auto entry = set->running.emplace(set->running.end(), WorkerSet::Entry{{}, monotonicNs()});
    std::thread t;
    try {
        t = std::thread([set, entry, body = std::move(body)] {
            { std::lock_guard wait(set->mutex); }
            body();
            std::lock_guard done(set->mutex);
            set->finishedNs += monotonicNs() - entry->startNs;
            set->running.erase(entry);
        });
    } catch (...) {
        set->running.erase(entry);  // no thread: nothing to pin or count
        throw;
    }
    entry->handle = t.native_handle();
    if (int err = pinThread(t, node.runOn); err != 0)
        KPN_LOG_WARN("kpn") << pinError(node.process->name(), node.runOn, err)
                            << " (a worker thread)";
    return t;
}

long Graph::slowest(const std::vector<int>& cores) const {
    long speed = 0;
    for (int c : cores) {
        const long s = c >= 0 && static_cast<std::size_t>(c) < coreSpeed_.size()
                           ? coreSpeed_[static_cast<std::size_t>(c)]
                           : 0;
        if (s <= 0) return 0;
        speed = speed == 0 ? s : std::min(speed, s);
    }
    return speed;
}

bool Graph::moveSerial(Node& self, const Node& lead, SerialPlacement placement, bool enter) {
    // Locks self, then lead; nothing else holds two nodes' locks.
    std::lock_guard lock(self.pinMutex);
    if (enter) {
        self.serialScopes.fetch_add(1, std::memory_order_relaxed);
        std::vector<int> target;
        {
            std::lock_guard leadLock(lead.pinMutex);
            target = lead.cores;
        }
        // An unpinned first replica, or one on the same cores: stay.
        if (target.empty() || target == self.cores) return false;
        // Faster: only onto cores known to be faster than every one of its
        // own (an unpinned replica may run on any allowed core).
        if (placement == SerialPlacement::Faster) {
            const long here = slowest(self.runOn);
            const long there = slowest(target);
            if (here <= 0 || there <= here) return false;
        }
        if (int err = pinThread(self.thread, target); err != 0) {
            KPN_LOG_WARN("kpn") << pinError(self.process->name(), target, err)
                                << "; its serial part runs on its own cores";
            return false;
        }
        self.onLeadCores = true;
        self.serialMoved.fetch_add(1, std::memory_order_relaxed);
        return true;
    }
    self.onLeadCores = false;
    // Its own cores as they are now: setMapping() may have changed them.
    if (int err = pinThread(self.thread, self.runOn); err != 0)
        KPN_LOG_WARN("kpn") << pinError(self.process->name(), self.runOn, err);
    return false;
}

GraphSnapshot Graph::snapshot() const {
    GraphSnapshot s;
    const std::uint64_t now = monotonicNs();
    if (started_.load()) s.elapsedNs = now - startNs_.load();
    for (const auto& n : nodes_) {
        ProcessStats p;
        p.name = n->process->name();
        p.group = n->group;
        p.helper = n->helper;
        {
            std::lock_guard lock(n->pinMutex);
            p.cores = n->cores;
            if (n->alive) p.affinity = threadAffinity(n->thread);
        }
        p.state = n->state.load();
        const std::uint64_t begin = n->startNs.load();
        const std::uint64_t end = n->endNs.load();
        if (p.state != ProcessState::Idle && begin != 0) {
            p.elapsedNs = (end != 0 ? end : now) - begin;
        }
        p.blockedNs = std::min(n->process->blockedNs(), p.elapsedNs);
        p.busyNs = p.elapsedNs - p.blockedNs;
        p.waits = n->process->externalWaits();
        p.serialScopes = n->serialScopes.load(std::memory_order_relaxed);
        p.serialMoved = n->serialMoved.load(std::memory_order_relaxed);
        {
            std::lock_guard lock(n->workers->mutex);
            p.workers = static_cast<int>(n->workers->running.size());
            p.workerNs = n->workers->finishedNs;
            for (const WorkerSet::Entry& w : n->workers->running) p.workerNs += now - w.startNs;
        }
        for (WaitStats& w : p.waits) w.blockedNs = std::min(w.blockedNs, p.blockedNs);
        s.processes.push_back(std::move(p));
    }
    for (const auto& c : channels_) s.channels.push_back(c->stats());
    return s;
}

}  // namespace kpn
