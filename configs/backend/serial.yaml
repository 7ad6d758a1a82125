# Real robot over serial / MAVLink links. Same devices and limits as backend/sim.yaml.
backend: serial
