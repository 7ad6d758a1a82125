# Perception pipeline for the learned detector, at the operating point chosen on 200 tuning
# scenes (seeds 30000-30199, neither the benchmark's nor the detector's): the detector run
# with --score-threshold 0.05, tracks kept from a batch confidence of 0.05 and Found from 0.2
# (Full there: 84% against 78% at the default's 0.3 / 0.15 / 0.3, 82% at 0.1 / 0.1 / 0.2).
# Otherwise as default.yaml.
segmentation:
  mode: full          # full | bb | gt_masks | no_depth
  clusters: 8
  depth_margin: 0.08  # m beyond the depth range of the mask still kept
temporal:
  batch: 10
  match_iou: 0.3
  min_confidence: 0.05  # batch confidence from which a track is kept
localisation:
  trim: 0.03              # quantile at each end of every axis beyond which points may be outliers
  outlier_fraction: 0.15  # those farther beyond it than this fraction of the span between the quantiles
  outlier_distance: 0.01  # plus this (m) are cut
relations:
  close_distance: 0.25
  free_clearance: 0.05
  free_band: 0.3          # of the height: neighbours no taller stay below where the hand closes
  grasp_radius: 0.04
  on_tolerance: 0.05
  inside_height: 0.15
  front_margin: 0.05
  side_margin: 0.1
  holding_distance: 0.1
  found_confidence: 0.2
