# Simulated robot for visual-search training: an 84x84 camera (the mental maps' size), physics
# at 60 Hz (enough for base and head moves) and the minimal shader: the SimDetector reads
# ground-truth segmentation and depth, which it renders as the default shader does; with two
# collector workers rendering at once a frame costs about 2.0 ms against 2.4 ms (alone, the same).
backend: sim
camera:
  width: 84
  height: 84
sim:
  physics_hz: 60.0
  shader: minimal
