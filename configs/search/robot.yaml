# Simulated robot for visual-search training: an 84x84 camera (the mental maps' size), physics
# at 30 Hz and the minimal shader. 30 Hz is enough for base and head moves: an action moves
# the base and head as at 60 Hz (a 30-degree turn 29.2 against 29.9) and the policy trained at
# 60 Hz searches as well (`vigil bench search-physics`), at about half the physics cost. The
# SimDetector reads ground-truth segmentation and depth, which the minimal shader renders as the
# default one does; with two collector workers rendering at once a frame costs about 2.0 ms
# against 2.4 ms (alone, the same).
backend: sim
camera:
  width: 84
  height: 84
  body_filter: {enabled: false}  # the SimDetector reads the simulator's segmentation, not Frame.body
sim:
  physics_hz: 30.0
  shader: minimal
