# Simulated robot for visual-search training: an 84x84 camera (the mental maps' size) and
# physics at 60 Hz, enough for base and head moves; measured at about 210 env steps/s.
backend: sim
camera:
  width: 84
  height: 84
sim:
  physics_hz: 60.0
