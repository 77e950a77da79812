#pragma once
// ORB extractor settings (ORB-SLAM2's ORBextractor.* keys).

namespace slam {

struct OrbParams {
    int nFeatures = 1000;
    float scaleFactor = 1.2f;
    int nLevels = 8;
    int iniThFAST = 20;
    int minThFAST = 7;
};

}  // namespace slam
