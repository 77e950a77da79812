#pragma once
// ORB-SLAM2's matching constants (Hamming distances out of 256 bits).

namespace slam {

inline constexpr int TH_HIGH = 100;      // projection matches (pose already known)
inline constexpr int TH_LOW = 50;        // matches that create or merge map points
inline constexpr int HISTO_LENGTH = 30;  // bins of the rotation histogram over 360 deg

}  // namespace slam
