// Graph::addReplicated, the replication transform.
#include <string>

#include "graph_node.h"

namespace kpn {
namespace {

bool isRingPort(const std::string& port, const ReplicationOptions& o) {
    return port == o.ringIn || port == o.ringOut;
}

Status checkRing(const Process& p, const std::string& name, const ReplicationOptions& o) {
    if (o.ringIn.empty() != o.ringOut.empty()) {
        return Error("replicated process '" + name + "': give both ring ports or neither");
    }
    if (o.ringIn.empty()) return Status::success();
    if (!p.input(o.ringIn)) {
        return Error("replicated process '" + name + "': no input port '" + o.ringIn +
                     "' for the ring");
    }
    if (!p.output(o.ringOut)) {
        return Error("replicated process '" + name + "': no output port '" + o.ringOut +
                     "' for the ring");
    }
    if (o.ringCapacity == 0) {
        return Error("replicated process '" + name + "': ring capacity must be >= 1 token");
    }
    return Status::success();
}

// Replicas are wired by replica 0's port names, so all must have the same.
bool samePorts(const Process& a, const Process& b) {
    if (a.inputs().size() != b.inputs().size() || a.outputs().size() != b.outputs().size())
        return false;
    for (const InPortBase* in : a.inputs()) {
        const InPortBase* other = b.input(in->name());
        if (!other || other->tokenType() != in->tokenType()) return false;
    }
    for (const OutPortBase* out : a.outputs()) {
        const OutPortBase* other = b.output(out->name());
        if (!other || other->tokenType() != out->tokenType()) return false;
    }
    return true;
}

}  // namespace

Status Graph::addReplicated(std::string name, int replicas, const Factory& factory,
                            const ReplicationOptions& options) {
    if (Status s = checkName(name); !s) return s;
    if (replicas < 1) {
        return Error("replicated process '" + name + "': replicas must be >= 1, got " +
                     std::to_string(replicas));
    }
    if (!factory) return Error("replicated process '" + name + "': no factory");

    std::vector<std::unique_ptr<Process>> made;
    for (int i = 0; i < replicas; ++i) {
        std::unique_ptr<Process> p = factory(i);
        if (!p) {
            return Error("replicated process '" + name + "': factory returned null for replica " +
                         std::to_string(i));
        }
        if (Status s = checkRing(*p, name, options); !s) return s;
        if (!made.empty() && !samePorts(*made.front(), *p)) {
            return Error("replicated process '" + name + "': replica " + std::to_string(i) +
                         " has other ports than replica 0");
        }
        p->replica_ = i;
        p->replicas_ = replicas;
        made.push_back(std::move(p));
    }
    const ChannelOptions ring{.capacity = options.ringCapacity, .strategy = options.fan.strategy};

    if (replicas == 1) {
        Node* node = addNode(name, std::move(made[0]));
        node->ringIn = options.ringIn;
        Process& p = *node->process;
        if (!options.ringIn.empty())
            return connect(*p.output(options.ringOut), *p.input(options.ringIn), ring);
        return Status::success();
    }

    auto group = std::make_unique<Group>();
    std::vector<Process*> replicasIn;
    for (int i = 0; i < replicas; ++i) {
        Node* node =
            addNode(name + "#" + std::to_string(i), std::move(made[static_cast<std::size_t>(i)]));
        node->group = name;
        node->ringIn = options.ringIn;
        group->members.push_back(node);
        replicasIn.push_back(node->process.get());
        if (options.serialOn != SerialPlacement::Own && i > 0) {
            const Node* lead = group->members.front();
            node->process->serialMove_ = [this, node, lead,
                                          placement = options.serialOn](bool enter) {
                return moveSerial(*node, *lead, placement, enter);
            };
        }
    }
    Process& first = *replicasIn[0];
    for (InPortBase* in : first.inputs()) {
        if (isRingPort(in->name(), options)) continue;
        Node* node = addNode(name + "#split." + in->name(), in->makeDistributor(replicas));
        node->group = name;
        node->helper = true;
        group->members.push_back(node);
        group->splits.emplace(in->name(), node->process.get());
        for (int i = 0; i < replicas; ++i) {
            Process& r = *replicasIn[static_cast<std::size_t>(i)];
            Status s = connect(*node->process->output("out" + std::to_string(i)),
                               *r.input(in->name()), options.fan);
            if (!s) return s;
        }
    }
    for (OutPortBase* out : first.outputs()) {
        if (isRingPort(out->name(), options)) continue;
        Node* node = addNode(name + "#merge." + out->name(), out->makeCollector(replicas));
        node->group = name;
        node->helper = true;
        group->members.push_back(node);
        group->merges.emplace(out->name(), node->process.get());
        for (int i = 0; i < replicas; ++i) {
            Process& r = *replicasIn[static_cast<std::size_t>(i)];
            Status s = connect(*r.output(out->name()),
                               *node->process->input("in" + std::to_string(i)), options.fan);
            if (!s) return s;
        }
    }
    if (!options.ringIn.empty()) {
        for (int i = 0; i < replicas; ++i) {
            Process& from = *replicasIn[static_cast<std::size_t>(i)];
            Process& to = *replicasIn[static_cast<std::size_t>((i + 1) % replicas)];
            Status s = connect(*from.output(options.ringOut), *to.input(options.ringIn), ring);
            if (!s) return s;
        }
    }
    groups_.emplace(name, std::move(group));
    return Status::success();
}

}  // namespace kpn
