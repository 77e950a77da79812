#pragma once
// Typed access to YAML fields with errors that name the file and the key.
// Every loader of slam-dse reads through these so that a bad value reads as
// "odroid-xu4.yaml: key 'core_types.a7.capacity': expected a number > 0".
// Stateless functions; thread-compatible.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>

#include "kpn/result.h"

namespace dse {

// Where a node sits: the file and the dotted key path, for messages.
struct YamlWhere {
    std::string file;
    std::string key;

    YamlWhere child(const std::string& name) const {
        return {file, key.empty() ? name : key + "." + name};
    }
    kpn::Error error(const std::string& expected) const {
        return kpn::Error(file + ": key '" + key + "': " + expected);
    }
};

kpn::Result<YAML::Node> loadYamlFile(const std::string& path);

// A required child map entry; the error names the missing key.
kpn::Result<YAML::Node> requireChild(const YAML::Node& node, const YamlWhere& where,
                                     const std::string& name);

kpn::Result<double> readDouble(const YAML::Node& node, const YamlWhere& where);
kpn::Result<double> readDoubleIn(const YAML::Node& node, const YamlWhere& where, double lo,
                                 double hi);
kpn::Result<long long> readInt(const YAML::Node& node, const YamlWhere& where, long long lo,
                               long long hi);
kpn::Result<std::string> readString(const YAML::Node& node, const YamlWhere& where);

// Rejects keys of a map that are not in `allowed` (typos must not pass silently).
kpn::Status checkKeys(const YAML::Node& node, const YamlWhere& where,
                      std::initializer_list<const char*> allowed);

// Accepts only `version: 1` at the top of a file.
kpn::Status checkVersion(const YAML::Node& root, const std::string& file);

}  // namespace dse
