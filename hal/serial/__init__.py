"""Serial-driver backend: MAVLink and native serial drivers, and device emulators."""
