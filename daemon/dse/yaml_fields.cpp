#include "dse/yaml_fields.h"

#include <cmath>
#include <sstream>

namespace dse {

kpn::Result<YAML::Node> loadYamlFile(const std::string& path) {
    try {
        YAML::Node root = YAML::LoadFile(path);
        if (!root.IsMap()) return kpn::Error(path + ": expected a YAML map at the top level");
        return root;
    } catch (const YAML::BadFile&) {
        return kpn::Error(path + ": cannot open file");
    } catch (const YAML::Exception& e) {
        return kpn::Error(path + ": YAML syntax error: " + e.what());
    }
}

kpn::Result<YAML::Node> requireChild(const YAML::Node& node, const YamlWhere& where,
                                     const std::string& name) {
    if (!node.IsMap()) return where.error("expected a map");
    YAML::Node child = node[name];
    if (!child) return where.child(name).error("missing");
    return child;
}

kpn::Result<double> readDouble(const YAML::Node& node, const YamlWhere& where) {
    if (!node.IsScalar()) return where.error("expected a number");
    try {
        double v = node.as<double>();
        if (!std::isfinite(v)) return where.error("expected a finite number");
        return v;
    } catch (const YAML::Exception&) {
        return where.error("expected a number, got '" + node.Scalar() + "'");
    }
}

kpn::Result<double> readDoubleIn(const YAML::Node& node, const YamlWhere& where, double lo,
                                 double hi) {
    auto v = readDouble(node, where);
    if (!v) return v;
    if (*v < lo || *v > hi) {
        std::ostringstream os;
        os << "expected a number in [" << lo << ", " << hi << "], got " << *v;
        return where.error(os.str());
    }
    return v;
}

kpn::Result<long long> readInt(const YAML::Node& node, const YamlWhere& where, long long lo,
                               long long hi) {
    if (!node.IsScalar()) return where.error("expected an integer");
    long long v = 0;
    try {
        v = node.as<long long>();
    } catch (const YAML::Exception&) {
        return where.error("expected an integer, got '" + node.Scalar() + "'");
    }
    if (v < lo || v > hi) {
        std::ostringstream os;
        os << "expected an integer in [" << lo << ", " << hi << "], got " << v;
        return where.error(os.str());
    }
    return v;
}

kpn::Result<std::string> readString(const YAML::Node& node, const YamlWhere& where) {
    if (!node.IsScalar() || node.Scalar().empty()) return where.error("expected a non-empty string");
    return node.Scalar();
}

kpn::Status checkKeys(const YAML::Node& node, const YamlWhere& where,
                      std::initializer_list<const char*> allowed) {
    if (!node.IsMap()) return where.error("expected a map");
    for (const auto& kv : node) {
        const std::string key = kv.first.Scalar();
        bool known = false;
        for (const char* a : allowed) known = known || key == a;
        if (!known) return where.child(key).error("unknown key");
    }
    return kpn::Status::success();
}

kpn::Status checkVersion(const YAML::Node& root, const std::string& file) {
    YamlWhere where{file, "version"};
    if (!root["version"]) return where.error("missing (expected 1)");
    auto v = readInt(root["version"], where, 1, 1);
    if (!v) return v.error();
    return kpn::Status::success();
}

}  // namespace dse
