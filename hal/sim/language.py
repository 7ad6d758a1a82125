"""Class labels of the paper's language L as the simulated world builds them."""

MOVABLE_CLASSES = ("cup", "spray_bottle", "hammer", "screwdriver", "spanner", "brush")
FURNITURE_CLASSES = ("table", "shelf", "toolbox", "person", "chair", "tv_monitor", "door")
LANGUAGE_OBJECTS = (*MOVABLE_CLASSES, *FURNITURE_CLASSES, "floor")
