# Simulated robot for visual-search training: an 84x84 camera (the mental maps' size), physics
# at 30 Hz and the minimal shader (why: docs/configs.md).
backend: sim
camera:
  width: 84
  height: 84
  body_filter: {enabled: false}  # the SimDetector reads the simulator's segmentation, not Frame.body
sim:
  physics_hz: 30.0
  shader: minimal
