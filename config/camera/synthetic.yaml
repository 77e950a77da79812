%YAML:1.0
# ORB-SLAM2 settings for the synthetic scenes (synthetic:room_loop,
# synthetic:room_short; slam/io/synthetic_sequence.h): EuRoC cam0-like
# pinhole, 752x480 at 20 Hz, rendered without distortion, 1000 ORB features.
# (With ?distort=1 the images carry EuRoC cam0's distortion: use euroc.yaml.)

Camera.fx: 458.654
Camera.fy: 457.296
Camera.cx: 367.215
Camera.cy: 248.375

Camera.k1: 0.0
Camera.k2: 0.0
Camera.p1: 0.0
Camera.p2: 0.0

Camera.width: 752
Camera.height: 480

Camera.fps: 20.0

Camera.RGB: 1

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
