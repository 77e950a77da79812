#pragma once
// Per-process service times of the SLAM pipeline, the input that `slam-bench`
// (issue #5) produces: CPU milliseconds per frame (and per keyframe for the
// mapping stages) measured on a named reference machine, on a core of a given
// capacity at a given frequency. Format (version 1):
//
//   version: 1
//   source: slam-bench | derived-from-paper
//   reference: {machine: "...", capacity: 1024, freq_mhz: 2000}
//   keyframe_ratio: 0.2          # keyframes per frame of the sequence
//   processes:
//     LI: {ms_per_frame: 60.0}
//     LM: {ms_per_keyframe: 180.0}
//
// Plain value type; thread-compatible.

#include <map>
#include <string>

#include "kpn/result.h"

namespace dse {

struct ProcessCost {
    double msPerFrame = 0.0;
    double msPerKeyframe = 0.0;
};

struct ServiceTimes {
    std::string source;
    std::string referenceMachine;
    double referenceCapacity = 1024.0;
    int referenceMhz = 0;
    double keyframeRatio = 0.0;
    std::map<std::string, ProcessCost> processes;

    // Average reference milliseconds per frame of the sequence: the per-frame
    // part plus the keyframe part spread over the frames.
    double averageMsPerFrame(const ProcessCost& cost) const {
        return cost.msPerFrame + keyframeRatio * cost.msPerKeyframe;
    }
};

kpn::Result<ServiceTimes> loadServiceTimes(const std::string& path);

}  // namespace dse
