# The monitor's oracle ablation: the noisy SimDetector, with the masks inside its boxes from the
# simulator ("GT masks"); why it was the monitor's perception: docs/configs.md.
detector:
  backend: sim
segmentation:
  mode: gt_masks
temporal:
  batch: 10
