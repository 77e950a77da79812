#pragma once
// ORB extractor parameters, named and defaulted as in ORB-SLAM2's settings
// files (ORBextractor.*). Plain value type; read by slam/io/orbslam_settings.h.

namespace slam {

struct OrbParams {
    int nFeatures = 1000;      // features per image, spread over the pyramid
    float scaleFactor = 1.2f;  // scale between pyramid levels
    int nLevels = 8;           // pyramid levels
    int iniThFAST = 20;        // FAST threshold tried first in each cell
    int minThFAST = 7;         // fallback threshold where a cell has too few corners
};

}  // namespace slam
