# Perception with the learned detector, at the operating point chosen on 200 tuning scenes
# (seeds 30000-30199, neither the benchmark's nor the detector's): detections reported from a
# score of 0.05, tracks kept from a batch confidence of 0.05 and Found from 0.2 (Full there,
# when chosen: 84% against 78% at the defaults' 0.3 / 0.15 / 0.3, 82% at 0.1 / 0.1 / 0.2;
# 87.4% now).
# Then, with the camera's pixel noise in the benchmark (ten frames that differ), on the same
# tuning scenes: backbone features at a tenth of colour's weight in segmentation (at half, the
# default, their coarse cells blur small and held tools into their background: Full 90.3%,
# 0.25: 91.5%, 0.1: 91.7%, colour alone 91.7%), and occlusion boundaries looked for 6 pixels past
# a mask (2: 91.7%, 6: 91.9%; InFront 80% -> 82%), since a learned box stops short of the hidden end.
# Every other value is the default of perception/pipeline.py, as in default.yaml.
backbone_weight: 0.1
detector:
  backend: learned
  score_threshold: 0.05  # the floor of the box head's own score filter
temporal:
  min_confidence: 0.05  # batch confidence from which a track is kept
relations:
  found_confidence: 0.2
  # a neighbour too weak to be Found does not keep an object from being Free: most are a stray
  # second box of the tool itself (tuning scenes: Free 76% -> 80%, Full 87.1% -> 87.4%)
  blocker_confidence: 0.2
occlusion:
  border_px: 6
