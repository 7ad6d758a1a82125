# Simulated robot in the SAPIEN lab world. Every value here has a default in hal/config.py;
# this file lists the ones a user is most likely to change.
backend: sim
camera:
  width: 320
  height: 240
  fovy_deg: 45.0
pan_tilt:
  pan_limits_deg: [-159.0, 159.0]
  tilt_limits_deg: [-47.0, 31.0]
sim:
  seed: 0
  physics_hz: 240.0
