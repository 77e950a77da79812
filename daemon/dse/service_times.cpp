#include "dse/service_times.h"

#include "dse/yaml_fields.h"

namespace dse {

kpn::Result<ServiceTimes> loadServiceTimes(const std::string& path) {
    auto root = loadYamlFile(path);
    if (!root) return root.error();
    auto version = checkVersion(*root, path);
    if (!version) return version.error();
    const YamlWhere top{path, ""};
    auto keys = checkKeys(*root, top,
                          {"version", "source", "reference", "keyframe_ratio", "processes"});
    if (!keys) return keys.error();
    ServiceTimes st;

    auto source = requireChild(*root, top, "source");
    if (!source) return source.error();
    auto sourceStr = readString(*source, top.child("source"));
    if (!sourceStr) return sourceStr.error();
    if (*sourceStr != "slam-bench" && *sourceStr != "derived-from-paper")
        return top.child("source").error("expected 'slam-bench' or 'derived-from-paper'");
    st.source = *sourceStr;

    auto ref = requireChild(*root, top, "reference");
    if (!ref) return ref.error();
    const YamlWhere rw = top.child("reference");
    auto refKeys = checkKeys(*ref, rw, {"machine", "capacity", "freq_mhz"});
    if (!refKeys) return refKeys.error();
    auto machine = requireChild(*ref, rw, "machine");
    if (!machine) return machine.error();
    auto machineStr = readString(*machine, rw.child("machine"));
    if (!machineStr) return machineStr.error();
    st.referenceMachine = *machineStr;
    auto cap = requireChild(*ref, rw, "capacity");
    if (!cap) return cap.error();
    auto capv = readDoubleIn(*cap, rw.child("capacity"), 1.0, 100000.0);
    if (!capv) return capv.error();
    st.referenceCapacity = *capv;
    auto freq = requireChild(*ref, rw, "freq_mhz");
    if (!freq) return freq.error();
    auto freqv = readInt(*freq, rw.child("freq_mhz"), 1, 100000);
    if (!freqv) return freqv.error();
    st.referenceMhz = static_cast<int>(*freqv);

    auto kr = requireChild(*root, top, "keyframe_ratio");
    if (!kr) return kr.error();
    auto krv = readDoubleIn(*kr, top.child("keyframe_ratio"), 0.0, 1.0);
    if (!krv) return krv.error();
    st.keyframeRatio = *krv;

    auto procs = requireChild(*root, top, "processes");
    if (!procs) return procs.error();
    if (!procs->IsMap() || procs->size() == 0)
        return top.child("processes").error("expected a non-empty map process -> costs");
    for (const auto& kv : *procs) {
        const std::string name = kv.first.Scalar();
        const YamlWhere pw = top.child("processes").child(name);
        auto pk = checkKeys(kv.second, pw, {"ms_per_frame", "ms_per_keyframe"});
        if (!pk) return pk.error();
        ProcessCost cost;
        if (kv.second["ms_per_frame"]) {
            auto v = readDoubleIn(kv.second["ms_per_frame"], pw.child("ms_per_frame"), 0.0, 1e6);
            if (!v) return v.error();
            cost.msPerFrame = *v;
        }
        if (kv.second["ms_per_keyframe"]) {
            auto v = readDoubleIn(kv.second["ms_per_keyframe"], pw.child("ms_per_keyframe"), 0.0,
                                  1e6);
            if (!v) return v.error();
            cost.msPerKeyframe = *v;
        }
        if (cost.msPerFrame <= 0.0 && cost.msPerKeyframe <= 0.0)
            return pw.error("expected ms_per_frame or ms_per_keyframe > 0");
        st.processes[name] = cost;
    }
    return st;
}

}  // namespace dse
