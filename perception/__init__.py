"""Perception: detection, segmentation, 3D localisation, relations and mental maps."""
