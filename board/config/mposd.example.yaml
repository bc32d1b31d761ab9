# mposd configuration: every key, its unit and its default. Keys left out take the default;
# unknown keys are an error (a typo must not pass silently). Start with:
#   mposd --config board/config/mposd.example.yaml
# CAN and camera signals, `cameras:` and the GPIO handshake (`handshake:`) are shown with their
# keys in board/config/mposd.sensor-cell.example.yaml.

rt:
  require_rt: false        # true: any failed real-time set-up step stops the daemon (default false)
  lock_memory: true        # mlockall, so no page fault stalls the loop (default true)
  cpu_dma_latency: true    # hold /dev/cpu_dma_latency at 0 while running (default true)
  stack_prefault_kib: 256  # stack touched at thread start, KiB (default 256)
  threads:                 # SCHED_FIFO priority 1..99 (0: normal scheduler) and CPU (-1: any)
    rsi: {priority: 90, cpu: -1}
    compute: {priority: 85, cpu: -1}
    acquisition: {priority: 80, cpu: -1}

robot:
  listen_address: 0.0.0.0   # where mposd receives the controller's <Rob> packets (default 0.0.0.0)
  listen_port: 49152        # UDP port, as in the robot's RSI Ethernet config (default 49152)
  robot_address: 127.0.0.1  # only datagrams from this address are answered (default 127.0.0.1)
  robot_port: 0             # the controller's UDP source port, 0..65535; 0 learns it from the first
                            # packets of each RSI session; any other port on the robot's address is
                            # foreign (default 0)
  cycle_ms: 12              # 12 (KRC2, IPO) or 4 (KRC4, IPO_FAST) (default 12)
  sensor_type: ImFree       # the <Sen Type="…"> the controller expects (its SENTYPE): 1..31 printable
                            # ASCII characters, none of " ' < > & (default ImFree)
  correction_mode: relative # relative: each RKorr adds to the offset; absolute: RKorr is the offset
  silence_cycles: 10        # cycles without a packet before the robot counts as gone (default 10)
  answer_budget_us: 400     # how long after a packet's receipt its answer waits for the command
                            # computed from that packet's own values, µs; later, the newest command
                            # goes (counted: compute_overruns). 0..cycle/4; 0: never wait (default 400)
  dofs: [X, Y, Z]           # RKorr components mposd drives; the others are sent as 0 (default X, Y, Z)
  input_tags: [AK.A1, AK.A2, AK.A3, AK.A4, In.i1]  # values read from <Rob>: Name or Group.attr, at
                            # most 32, each part [A-Za-z_][A-Za-z0-9_]*, ≤ 31 characters (default none)
  status_tag: DiO           # output tags written in <Sen> for the robot program (default: not sent)
  done_tag: Out.o1
  fault_tag: Out.o2
  request_tag: In.i1        # input tag: the robot program's request flag; rising edge = position,
                            # falling edge = stop and hand back (default: none)
  holdon: false             # must match HOLDON of the RKorr RECEIVE element in the robot's RSI
                            # Ethernet config: what the controller does with a late answer; false
                            # resets the value, true repeats the last one. mposd's books of what
                            # the robot holds follow it (default false)

acquisition_hz: 250         # signal acquisition rate, Hz (default 250)

signals:                    # the signals, in order; at most 64
  - name: s1
    source: rsi             # rsi (a robot input tag), udp (the UDP signal stream), replay (a trace),
                            # can, camera or derived (below)
    tag: AK.A1              # rsi: one of robot.input_tags (udp: `channel: 0..63`, the value's index
                            # in the datagram; replay: `column`, the trace's signal, default the name)
    min: 20.0               # valid range, signal units; outside it the sample is invalid (default none)
    max: 150.0
    timeout_ms: 50          # a value older than this is invalid, ms (default 100)
    max_jump: 2.0           # a change larger than this in one sample is invalid (default none)
  - {name: s2, source: rsi, tag: AK.A2, min: 20.0, max: 150.0, timeout_ms: 50}
  - {name: s3, source: rsi, tag: AK.A3, min: 20.0, max: 150.0, timeout_ms: 50}
  - {name: s4, source: rsi, tag: AK.A4, min: 20.0, max: 150.0, timeout_ms: 50}
  # Derived signals (the paper's evaluation step, Fig. 2), computed from other signals of the same
  # cycle in the compute thread, after every source's values (RSI tags too) are in; recorded,
  # solved and shown like measured ones. `op`: difference (inputs [a, b]: a − b), mean (2..8
  # inputs), line_offset / line_angle (the least-squares line value = offset + slope·position
  # through 2..8 inputs at `positions`, mm along the line, one each and all different: its value
  # at position 0, in the inputs' unit, or atan(slope) in degrees). Inputs are any signals, derived
  # ones too, in any order (no cycles). Invalid whenever an input is (with that input's reason);
  # min and max judge its value; no timeout_ms or max_jump (its inputs have theirs).
  # `model: false` (any signal; default true): measured, recorded in the training and control
  # traces and shown in status and telemetry, but left out of the training's solve, e.g. the raw
  # inputs of a derived signal the model should see only through it.
  # - {name: yaw, source: derived, op: line_angle, inputs: [s1, s4], positions: [-20, -150]}

udp_stream:                 # network sensors (drivers/udp/include/mpos/udp/signal_datagram.hpp: the datagram)
  listen_address: 127.0.0.1 # (default 127.0.0.1)
  port: 49200               # (default 49200)
  senders: [127.0.0.1]      # who may send: IPv4 addresses, "a.b.c.d:port" for one source port only;
                            # at most 16. Datagrams from anyone else are dropped and counted (foreign,
                            # in `mpos status` sources, kind udp). Required when listen_address is
                            # not a loopback address (default [127.0.0.1]: local senders only)

# replay:                   # signals with source: replay read this trace (mpos-trace v1)
#   trace: training/examples/xyz.trace.csv
#   loop: true              # start again at the end (default true)

# model: /var/lib/mpos/model.json   # activated at start (from `mpos solve --out`); default none

controller:
  kind: predictive          # predictive: P on the deviation predicted once the corrections in flight
                            # have acted (a Smith predictor on the robot's measured dead time and
                            # lag); proportional: the paper's −Kp·Δr (default predictive)
  gain: 0.6                 # predictive: gain on the predicted deviation (default 0.6)
  delay_cycles: 3           # predictive: robot dead time in cycles, until a training measured it (default 3)
  lag_ms: 16                # predictive: robot first-order lag, ms, until a training measured it (default 16)
  kp: 0.2                   # proportional: gain on Δr per cycle (paper 4.3) (default 0.2)
  max_speed_mm_s: 10.0      # the controller never commands faster, mm/s (default 10)
  # conveyor_dofs: [X]      # tracking a moving part: its velocity is estimated and fed forward
  #                         # along these DOFs (the conveyor's direction; default none)
  # conveyor_encoder: {signal: belt, direction: [1, 0, 0]}   # a `model: false` signal reading
  #                         # the conveyor's travel, and the part's X, Y, Z motion (mm) per unit
  #                         # of it: its velocity is fed forward instead (default none)
  # approach: [+X, -Z]      # positioning ends with a motion in these directions, from past the
  #                         # target, so the gear play is taken up on one flank: give the
  #                         # direction the following process pushes in (default none)
  # approach_overshoot_mm: 0.3   # how far past the target the last leg starts; at least twice
  # approach_overshoot_deg: 0.03 # the play the training measured is used (default 0.3, 0.03)
  max_speed_deg_s: 1.0      # deg/s (default 1)

limits:                     # safety: exceeding one stops motion with a fault; never clamped
  max_step_mm: 0.5          # new correction per cycle, mm (default 0.5)
  max_step_deg: 0.05        # deg (default 0.05)
  max_offset_mm: 10.0       # total correction, mm (default 10)
  max_offset_deg: 2.0       # deg (default 2)
  max_rate_mm_s: 25.0       # correction within any one second, mm (default 25)
  max_rate_deg_s: 2.5       # deg (default 2.5)

positioning:                # the stop criterion (paper 4.3): the mean Δr over the hold time is
                            # within tolerance on every controlled DOF
  tolerance_mm: 0.01        # (default 0.01)
  tolerance_deg: 0.001      # (default 0.001)
  hold_ms: 120              # (default 120)
  timeout_s: 20             # not converged by then: a fault (default 20)

training:                   # `mpos train`: each DOF 0 → −range → +range → 0, the others still (paper 4.2)
  dofs: [X, Y, Z]           # must be among robot.dofs (default X, Y, Z)
  range_mm: 5.0             # (default 5)
  range_deg: 0.5            # (default 0.5)
  speed_mm_s: 5.0           # must pass the limits below (default 5)
  speed_deg_s: 0.5          # (default 0.5)
  settle_cycles: 25         # at rest before recording (default 25)
  nominal_cycles: 50        # at rest, averaged for r0 and s0 (default 50)
  min_r2: 0.99              # a model with a DOF below this is not activated unless forced (default 0.99)
  directory: /var/lib/mpos  # trace-<time>.csv and model-<time>.json are written here (default /var/lib/mpos)

telemetry:                  # Cyclone DDS (telemetry/README.md); never blocks the RT side
  enabled: true             # false: no DDS at all (default true)
  domain_id: 0              # DDS domain (default 0)
  interface: lo             # the one network interface DDS uses (default lo: loopback only)
  dds_config: ""            # extra Cyclone DDS XML, applied last (default none)
  cycle_decimation: 1       # publish every Nth cycle (default 1)
  daemon_id: mposd          # key of every sample, to tell cells apart (default mposd)
  partition: ""             # DDS partition (default: the default partition)
  status_period_ms: 1000    # status and latency statistics, ms (default 1000)

control:
  socket: /run/mpos/mposd.sock  # Unix socket for the mpos CLI (default /run/mpos/mposd.sock)
  mode: "0660"                  # its permissions, octal (default 0660)
