# Real robot over serial / MAVLink 2 links. Same devices and limits as backend/sim.yaml.
# Each port is a serial device path, or udpin:HOST:PORT / udpout:HOST:PORT for a MAVLink
# router or a companion computer. For the emulators, use the robot.yaml that `vigil emulate`
# writes beside its links (outputs/emulate/robot.yaml by default).
backend: serial
serial:
  signing_key_file: null  # 32 raw bytes or 64 hex digits; when set, command frames must be signed
  base:
    port: /dev/ttyUSB0
    baud: 57600
    command_timeout: 0.5  # the base stops 0.5 s after the last setpoint it accepted
    setpoint_hz: 20.0
    telemetry_hz: 10.0  # ODOMETRY is 255 bytes signed: 20 Hz would fill 90 % of a 57600 baud line
    link_timeout: 0.35
  pan_tilt:
    port: /dev/ttyUSB1
    baud: 57600
  arm:
    port: /dev/ttyUSB2
    baud: 115200
  camera:
    source: "0"  # device index, stream URL or video file (RGB only)
    sequence: null  # recorded RGB-D directory (rgb/*.png, depth/*.png): gives depth
