#include "kpn/topology.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

namespace kpn {
namespace {

// Walks the YAML tree, carrying the file and key path for messages.
class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}

    SourceMark mark(const YAML::Node& node, const std::string& key) const {
        SourceMark m{file_, key, 0, 0};
        const YAML::Mark ym = node.Mark();
        if (ym.line >= 0) {
            m.line = ym.line + 1;
            m.column = ym.column + 1;
        }
        return m;
    }

    Status requireMap(const YAML::Node& node, const std::string& key,
                      const std::set<std::string>& allowed) const {
        if (!node.IsMap()) return mark(node, key).error("expected a mapping");
        for (const auto& kv : node) {
            const std::string k = kv.first.as<std::string>();
            if (!allowed.count(k)) {
                std::string known;
                for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
                return mark(kv.first, join(key, k))
                    .error("unknown key (expected one of: " + known + ")");
            }
        }
        return Status::success();
    }

    Result<std::string> string(const YAML::Node& node, const std::string& key) const {
        if (!node.IsScalar()) return mark(node, key).error("expected a string");
        return node.Scalar();
    }

    Result<std::int64_t> integer(const YAML::Node& node, const std::string& key,
                                 std::int64_t min) const {
        if (node.IsScalar()) {
            const std::string& s = node.Scalar();
            char* end = nullptr;
            errno = 0;
            const long long v = std::strtoll(s.c_str(), &end, 10);
            if (!s.empty() && end && *end == '\0' && errno == 0 && v >= min)
                return static_cast<std::int64_t>(v);
        }
        return mark(node, key).error("expected an integer >= " + std::to_string(min));
    }

    Result<std::vector<int>> coreList(const YAML::Node& node, const std::string& key) const {
        if (!node.IsSequence() || node.size() == 0) {
            return mark(node, key).error("expected a non-empty list of core numbers");
        }
        std::vector<int> out;
        for (std::size_t i = 0; i < node.size(); ++i) {
            Result<std::int64_t> c = integer(node[i], index(key, i), 0);
            if (!c) return c.error();
            out.push_back(static_cast<int>(*c));
        }
        return out;
    }

    Status channelOptions(const YAML::Node& node, const std::string& key,
                          ChannelOptions* out) const {
        if (node["capacity"]) {
            Result<std::int64_t> c = integer(node["capacity"], join(key, "capacity"), 1);
            if (!c) return c.error();
            out->capacity = static_cast<std::size_t>(*c);
        }
        if (node["wait"]) {
            Result<std::string> w = string(node["wait"], join(key, "wait"));
            if (!w) return w.error();
            std::optional<WaitStrategy> ws = parseWaitStrategy(*w);
            if (!ws) {
                return mark(node["wait"], join(key, "wait"))
                    .error("expected 'blocking' or 'spin', got '" + *w + "'");
            }
            out->strategy = *ws;
        }
        return Status::success();
    }

    static std::string join(const std::string& key, const std::string& child) {
        return key.empty() ? child : key + "." + child;
    }
    static std::string index(const std::string& key, std::size_t i) {
        return key + "[" + std::to_string(i) + "]";
    }

private:
    std::string file_;
};

Status parseCores(const Reader& r, const YAML::Node& node, const std::string& key, ProcessSpec* p) {
    if (!node.IsSequence() || node.size() == 0) {
        return r.mark(node, key).error(
            "expected a list of cores, or one list of cores per replica");
    }
    if (node[0].IsSequence()) {
        if (node.size() != static_cast<std::size_t>(p->replicas)) {
            return r.mark(node, key).error("expected one core list per replica (" +
                                           std::to_string(p->replicas) + "), got " +
                                           std::to_string(node.size()));
        }
        for (std::size_t i = 0; i < node.size(); ++i) {
            Result<std::vector<int>> c = r.coreList(node[i], Reader::index(key, i));
            if (!c) return c.error();
            p->cores.push_back(std::move(*c));
        }
        return Status::success();
    }
    Result<std::vector<int>> c = r.coreList(node, key);
    if (!c) return c.error();
    p->cores.push_back(std::move(*c));
    return Status::success();
}

Result<ProcessSpec> parseProcess(const Reader& r, const YAML::Node& node, const std::string& key) {
    if (Status s = r.requireMap(
            node, key, {"name", "type", "replicas", "cores", "serial_on", "fan", "params"});
        !s) {
        return s.error();
    }
    ProcessSpec p;
    p.mark = r.mark(node, key);
    for (const char* required : {"name", "type"}) {
        if (!node[required]) return p.mark.error(std::string("missing key '") + required + "'");
    }
    Result<std::string> name = r.string(node["name"], Reader::join(key, "name"));
    if (!name) return name.error();
    if (name->empty() || name->find_first_of(".#") != std::string::npos) {
        return r.mark(node["name"], Reader::join(key, "name"))
            .error("expected a non-empty process name without '.' or '#'");
    }
    p.name = *name;
    Result<std::string> type = r.string(node["type"], Reader::join(key, "type"));
    if (!type) return type.error();
    p.type = *type;
    if (node["replicas"]) {
        Result<std::int64_t> n = r.integer(node["replicas"], Reader::join(key, "replicas"), 1);
        if (!n) return n.error();
        p.replicas = static_cast<int>(*n);
    }
    if (node["cores"]) {
        if (Status s = parseCores(r, node["cores"], Reader::join(key, "cores"), &p); !s)
            return s.error();
    }
    if (node["serial_on"]) {
        const std::string sk = Reader::join(key, "serial_on");
        Result<std::string> v = r.string(node["serial_on"], sk);
        if (!v) return v.error();
        bool known = false;
        for (SerialPlacement s :
             {SerialPlacement::Own, SerialPlacement::First, SerialPlacement::Faster})
            if (*v == toString(s)) {
                p.serialOn = s;
                known = true;
            }
        if (!known)
            return r.mark(node["serial_on"], sk)
                .error("expected 'own', 'first' or 'faster', got '" + *v + "'");
    }
    if (node["fan"]) {
        const std::string fk = Reader::join(key, "fan");
        if (Status s = r.requireMap(node["fan"], fk, {"capacity", "wait"}); !s) return s.error();
        if (Status s = r.channelOptions(node["fan"], fk, &p.fan); !s) return s.error();
    }
    if (node["params"]) {
        const std::string pk = Reader::join(key, "params");
        if (!node["params"].IsMap()) return r.mark(node["params"], pk).error("expected a mapping");
        for (const auto& kv : node["params"]) {
            const std::string k = kv.first.as<std::string>();
            Result<std::string> v = r.string(kv.second, Reader::join(pk, k));
            if (!v) return v.error();
            p.params.emplace(k, ParamValue{*v, r.mark(kv.second, Reader::join(pk, k))});
        }
    }
    return p;
}

Result<ChannelSpec> parseChannel(const Reader& r, const YAML::Node& node, const std::string& key,
                                 const ChannelOptions& defaults) {
    if (Status s = r.requireMap(node, key, {"from", "to", "capacity", "wait"}); !s)
        return s.error();
    ChannelSpec c;
    c.mark = r.mark(node, key);
    c.options = defaults;
    for (const char* end : {"from", "to"}) {
        if (!node[end]) return c.mark.error(std::string("missing key '") + end + "'");
        Result<std::string> ref = r.string(node[end], Reader::join(key, end));
        if (!ref) return ref.error();
        const std::size_t dot = ref->rfind('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == ref->size()) {
            return r.mark(node[end], Reader::join(key, end))
                .error("expected <process>.<port>, got '" + *ref + "'");
        }
        (std::string_view(end) == "from" ? c.from : c.to) = *ref;
    }
    if (Status s = r.channelOptions(node, key, &c.options); !s) return s.error();
    return c;
}

Result<Topology> parseRoot(const Reader& r, const YAML::Node& root, const std::string& file) {
    if (Status s = r.requireMap(root, "", {"policy", "defaults", "processes", "channels"}); !s) {
        return s.error();
    }
    Topology t;
    t.file = file;
    if (root["policy"]) {
        Result<std::string> p = r.string(root["policy"], "policy");
        if (!p) return p.error();
        if (*p == "fold") {
            t.policy = CorePolicy::Fold;
        } else if (*p != "strict") {
            return r.mark(root["policy"], "policy")
                .error("expected 'strict' or 'fold', got '" + *p + "'");
        }
    }
    ChannelOptions defaults;
    if (root["defaults"]) {
        if (Status s = r.requireMap(root["defaults"], "defaults", {"capacity", "wait"}); !s)
            return s.error();
        if (Status s = r.channelOptions(root["defaults"], "defaults", &defaults); !s)
            return s.error();
    }
    const YAML::Node procs = root["processes"];
    if (!procs || !procs.IsSequence() || procs.size() == 0) {
        return r.mark(procs ? procs : root, "processes")
            .error("expected a non-empty list of processes");
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < procs.size(); ++i) {
        Result<ProcessSpec> p = parseProcess(r, procs[i], Reader::index("processes", i));
        if (!p) return p.error();
        if (!names.insert(p->name).second) {
            return r.mark(procs[i]["name"], Reader::index("processes", i) + ".name")
                .error("process name '" + p->name + "' is used twice");
        }
        t.processes.push_back(std::move(*p));
    }
    const YAML::Node chans = root["channels"];
    if (chans) {
        if (!chans.IsSequence())
            return r.mark(chans, "channels").error("expected a list of channels");
        for (std::size_t i = 0; i < chans.size(); ++i) {
            Result<ChannelSpec> c =
                parseChannel(r, chans[i], Reader::index("channels", i), defaults);
            if (!c) return c.error();
            t.channels.push_back(std::move(*c));
        }
    }
    return t;
}

}  // namespace

std::string SourceMark::where() const {
    std::string out = file;
    if (line > 0)
        out.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
    if (!key.empty()) out.append(": ").append(key);
    return out;
}

Mapping Topology::mapping() const {
    Mapping m;
    for (const ProcessSpec& p : processes) {
        if (p.cores.empty()) continue;
        if (p.replicas == 1) {
            m[p.name] = p.cores[0];
        } else if (p.cores.size() == 1) {
            m[p.name] = p.cores[0];  // the group name covers every replica
        } else {
            for (int i = 0; i < p.replicas; ++i) {
                m[p.name + "#" + std::to_string(i)] = p.cores[static_cast<std::size_t>(i)];
            }
        }
    }
    return m;
}

Result<std::int64_t> ProcessSpec::intParam(std::string_view key, std::int64_t fallback) const {
    auto it = params.find(key);
    if (it == params.end()) return fallback;
    const std::string& s = it->second.value;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || errno != 0) {
        return it->second.mark.error("expected an integer, got '" + s + "'");
    }
    return static_cast<std::int64_t>(v);
}

Result<double> ProcessSpec::doubleParam(std::string_view key, double fallback) const {
    auto it = params.find(key);
    if (it == params.end()) return fallback;
    const std::string& s = it->second.value;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || errno != 0) {
        return it->second.mark.error("expected a number, got '" + s + "'");
    }
    return v;
}

std::string ProcessSpec::stringParam(std::string_view key, const std::string& fallback) const {
    auto it = params.find(key);
    return it == params.end() ? fallback : it->second.value;
}

Result<Topology> parseTopology(const std::string& yaml, const std::string& sourceName) {
    Reader r(sourceName);
    try {
        return parseRoot(r, YAML::Load(yaml), sourceName);
    } catch (const YAML::Exception& e) {
        SourceMark m{sourceName, "", e.mark.line >= 0 ? e.mark.line + 1 : 0,
                     e.mark.column >= 0 ? e.mark.column + 1 : 0};
        return m.error("invalid YAML: " + e.msg);
    }
}

Result<Topology> loadTopology(const std::string& path) {
    std::ifstream in(path);
    if (!in) return Error(path + ": cannot open topology file");
    std::ostringstream text;
    text << in.rdbuf();
    return parseTopology(text.str(), path);
}

}  // namespace kpn
