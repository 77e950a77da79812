#pragma once
// A KPN network and its mapping as data, loaded from YAML (docs/kpn.md has
// the schema):
//
//   policy: strict                 # or fold (see mapping.h)
//   defaults: {capacity: 4, wait: blocking}
//   processes:
//     - {name: LI, type: load_images, cores: [4]}
//     - {name: T, type: tracking, replicas: 3, cores: [[5], [0], [2]],
//        serial_on: faster}
//   channels:
//     - {from: LI.out, to: T.in, capacity: 8, wait: spin}
//
// Loading gives plain structs; every problem is an Error naming the file,
// the key path and the line ("map3.yaml:12:5: processes[1].replicas:
// expected an integer >= 1"). Value types: thread-compatible.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kpn/channel_options.h"
#include "kpn/mapping.h"
#include "kpn/result.h"

namespace kpn {

// Where a value came from, for error messages.
struct SourceMark {
    std::string file;
    std::string key;  // "processes[1].cores"
    int line = 0;     // 1-based; 0 = unknown
    int column = 0;

    // "<file>:<line>:<column>: <key>"
    std::string where() const;
    Error error(const std::string& what) const { return Error(where() + ": " + what); }
};

struct ParamValue {
    std::string value;  // the YAML scalar as written
    SourceMark mark;
};

struct ProcessSpec {
    std::string name;
    std::string type;
    int replicas = 1;
    // Empty: unpinned. One list: every replica's cores. One list per
    // replica: replica i runs on cores[i].
    std::vector<std::vector<int>> cores;
    ChannelOptions fan{.capacity = 2, .strategy = WaitStrategy::Blocking};
    // `serial_on` (ReplicationOptions::serialOn): own (the default), first,
    // or faster.
    SerialPlacement serialOn = SerialPlacement::Own;
    std::map<std::string, ParamValue, std::less<>> params;
    SourceMark mark;

    // Typed access to params for factories; a missing key gives `fallback`,
    // a malformed one an error naming file, key and line.
    Result<std::int64_t> intParam(std::string_view key, std::int64_t fallback) const;
    Result<double> doubleParam(std::string_view key, double fallback) const;
    std::string stringParam(std::string_view key, const std::string& fallback) const;
};

struct ChannelSpec {
    std::string from;  // "<process>.<port>"
    std::string to;
    ChannelOptions options;
    SourceMark mark;
};

struct Topology {
    std::string file;
    CorePolicy policy = CorePolicy::Strict;
    std::vector<ProcessSpec> processes;
    std::vector<ChannelSpec> channels;

    // The mapping the file describes, keyed by graph thread names ("LI",
    // "T#0", ...).
    Mapping mapping() const;
};

Result<Topology> loadTopology(const std::string& path);
// The same from text; `sourceName` stands in for the file name in errors.
Result<Topology> parseTopology(const std::string& yaml, const std::string& sourceName);

}  // namespace kpn
