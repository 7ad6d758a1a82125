# Perception for the execution monitor in simulation. Detection is the noisy SimDetector; the
# masks inside the boxes come from the simulator (the "GT masks" ablation), because the colour
# segmentation in the box has no self-filter yet: with the arm in a table's box it takes the
# arm's pixels for the table and the table grows towards the robot.
segmentation:
  mode: gt_masks
temporal:
  batch: 10
