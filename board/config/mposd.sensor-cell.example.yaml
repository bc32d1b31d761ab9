# mposd configuration of a sensor cell: four CAN distance sensors, a camera measuring a hole and an
# edge, and the robot handshake on GPIO lines. Keys not shown take their defaults;
# board/config/mposd.example.yaml lists every key. With mpos-cellsim sending the sensors on vcan0:
#   mposd --config board/config/mposd.sensor-cell.example.yaml

robot:
  listen_address: 0.0.0.0   # where mposd receives the controller's <Rob> packets (default 0.0.0.0)
  listen_port: 49152        # UDP port, as in the robot's RSI Ethernet config (default 49152)
  robot_address: 127.0.0.1  # only datagrams from this address are answered (default 127.0.0.1)
  cycle_ms: 12              # 12 (KRC2, IPO) or 4 (KRC4, IPO_FAST) (default 12)
  dofs: [X, Y, Z]           # RKorr components mposd drives (default X, Y, Z)
  status_tag: DiO           # output tag written in <Sen> (default: not sent). No request_tag,
                            # done_tag or fault_tag: the handshake is on GPIO (below)

handshake:                  # the robot program's request and mposd's answers (default source: rsi,
                            # carried by robot.request_tag, done_tag and fault_tag)
  source: gpio              # rsi or gpio; gpio refuses robot.request_tag, done_tag and fault_tag
  gpio:                     # lines found by name on any GPIO chip (drivers/gpiod/README.md);
                            # a line left out is not used
    consumer: mposd         # the owner gpioinfo shows on the lines (default mposd)
    request:                # in: raised = position, lowered = stop and hand back
      line: mpos-request    # the line's name as gpioinfo shows it, 1..31 characters (required)
      active_low: true      # logical high is a low wire: an opto-isolated input (default false)
      debounce_ms: 5        # the request must hold this long before it counts, 0..1000 ms (default 0)
    done: {line: mpos-done, active_low: false}      # out: positioned within tolerance, held
    fault: {line: mpos-fault, active_low: false}    # out: the loop stopped with a fault
    in_tolerance: {line: mpos-in-tolerance}         # out: within tolerance right now
    camera_trigger: {line: mpos-camera-trigger}     # out: a pulse per cycle for a triggered camera

acquisition_hz: 250         # signal acquisition rate, Hz (default 250)

cameras:                    # V4L2 cameras (drivers/v4l2/README.md); each must feed a signal
  - name: cam               # as signals and status call it, [A-Za-z0-9_.-]+ (required)
    device: /dev/video0     # the capture node, one camera per device (required)
    format: GREY            # GREY or YUYV; features use the luma (default GREY)
    width: 640              # image size asked of the driver, px, 1..16384 (default 640)
    height: 480             # px (default 480)
    fps: 30                 # frame rate asked, 0..1000 frames/s; 0 keeps the device's (default 30)
    buffers: 4              # mmap buffers, 2..32 (default 4)
    frame_timeout_ms: 500   # no frame for this long counts a timeout, ms (default 500)
    features:               # 1..8, measured on every image; each must feed a signal
      - name: hole          # as signals refer to it, once per camera (required)
        kind: blob          # blob (centre: x, y), edge (position) or gap (width, centre) (required)
        roi: [280, 200, 80, 80]  # [x, y, width, height], px, inside the image (required)
        polarity: falling   # blob: rising = bright spot on dark, falling = dark on bright (default rising)
        threshold: 60       # blob: grey level 0..255 a pixel must pass (default 128)
        min_pixels: 20      # blob: fewer pixels past the threshold = no blob (default 4)
      - name: edge
        kind: edge
        roi: [40, 220, 200, 40]
        polarity: rising    # edge: rising = dark to bright along the scan, falling = bright to dark
        axis: x             # edge and gap: x scans along the columns, y along the rows (default x)
        min_contrast: 10    # edge and gap: weakest gradient that is an edge, grey levels/px (default 10)

signals:                    # the signals, in order; at most 64
  - name: d1
    source: can             # rsi, udp, replay, can or camera
    interface: vcan0        # can: the CAN interface (required)
    id: 0x180               # can: the frame's id, 0..0x7FF (extended: true for 29 bits) (required)
    byte: 0                 # can: first byte of the value (default 0)
    bytes: 4                # can: its length, 1..8 bytes (default 2)
    byte_order: little      # can: little or big (default little)
    signed: true            # can: two's complement (default false)
    scale: 0.001            # value = scale · raw + offset: µm to mm (default 1)
    offset: 0               # signal units (default 0)
    unit: mm                # shown with the value (default none)
    min: 20.0               # valid range, signal units (default none)
    max: 150.0
    timeout_ms: 50          # a value older than this is invalid, ms (default 100)
  - {name: d2, source: can, interface: vcan0, id: 0x181, bytes: 4, signed: true, scale: 0.001,
     unit: mm, min: 20.0, max: 150.0, timeout_ms: 50}
  - {name: d3, source: can, interface: vcan0, id: 0x182, bytes: 4, signed: true, scale: 0.001,
     unit: mm, min: 20.0, max: 150.0, timeout_ms: 50}
  - {name: d4, source: can, interface: vcan0, id: 0x183, bytes: 4, signed: true, scale: 0.001,
     unit: mm, min: 20.0, max: 150.0, timeout_ms: 50}
  - name: hole_x
    source: camera
    camera: cam             # camera: one of cameras (required)
    feature: hole           # camera: one of its features (required)
    output: x               # camera: blob x or y; edge position (the default); gap width or centre
    scale: 0.05             # mm per px (default 1: the value in px)
    offset: -16.0           # mm at pixel 0 (default 0)
    unit: mm
    timeout_ms: 100         # a camera at 30 fps delivers every 33 ms
  - {name: hole_y, source: camera, camera: cam, feature: hole, output: y, scale: 0.05,
     offset: -12.0, unit: mm, timeout_ms: 100}
  - {name: edge_x, source: camera, camera: cam, feature: edge, scale: 0.05, offset: -2.0,
     unit: mm, timeout_ms: 100}

control:
  socket: /run/mpos/mposd.sock  # Unix socket for the mpos CLI (default /run/mpos/mposd.sock)
  mode: "0660"                  # its permissions, octal (default 0660)
