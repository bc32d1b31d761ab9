"""Runs mposd against mpos-cellsim over loopback: the simulated cell end to end.

Used by the demo (scripts/demo_cell.py) and the acceptance tests (tests/e2e/test_cell.py).
Only the standard library: the tools talk through their command lines and control sockets.
"""
import json
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "support"))
from test_lease import lease_domain, lease_ports  # noqa: E402


class CellError(RuntimeError):
    pass


def _die_with_parent():
    """In the child before exec: SIGTERM when the harness dies (a test killed by `timeout`, say),
    so no mposd or mpos-cellsim is left running its SCHED_FIFO threads behind it (seen: such
    leftovers made later runs on the machine miss answers)."""
    import ctypes
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


class Cell:
    def __init__(self, bin_dir, tmp, cycle_ms=12, mode="relative", seed=1,
                 training_dofs=("X", "Y", "Z", "A"), controller="predictive", extra_yaml="",
                 cellsim_args=(), telemetry=None, sensors="rsi", training_range_mm=5,
                 robot_cycle_ms=None, signal_count=4, raw_signals=(), derived_yaml="",
                 extra_tags=()):
        self.bin = bin_dir
        self.tmp = tmp
        self.cycle_ms = cycle_ms
        # The simulated controller's own cycle; another than mposd's is a misconfigured cell.
        self.robot_cycle_ms = robot_cycle_ms or cycle_ms
        self.training_range_mm = training_range_mm
        self.mode = mode
        # Ports and the DDS domain are leased free at run time (tests/support/test_lease.py), so
        # two runs on one machine never meet; the leases live as long as this object.
        self._ports = lease_ports(2)
        self._domain = lease_domain()
        self.port = self._ports.value
        self.seed = seed
        self.training_dofs = list(training_dofs)
        # Signals s1..sN on AK.A1..AK.AN (a fifth needs mpos-cellsim --added-sensor).
        self.signal_count = signal_count
        # Signals measured but left out of the model (`model: false`), and more signals
        # configured after s1..sN (derived ones, an encoder; entries one per line), with the
        # RSI tags they read (`extra_tags`, after AK.A1..AK.AN).
        self.raw_signals = set(raw_signals)
        self.derived_yaml = derived_yaml
        self.extra_tags = list(extra_tags)
        self.controller = controller
        self.extra_yaml = extra_yaml
        self.cellsim_args = list(cellsim_args)
        # rsi: the sensor values come as RSI tags in <Rob>; udp: as the MPSG stream.
        self.sensors = sensors
        self.udp_port = self.port + 1
        if sensors == "udp":
            self.cellsim_args += ["--sensors", "udp", "--udp-target",
                                  f"127.0.0.1:{self.udp_port}", "--sensor-hz", "250"]
        # Each cell its own DDS domain, on loopback.
        self.domain = self._domain.value
        self.telemetry = telemetry if telemetry is not None else f"{{domain_id: {self.domain}}}"
        self.cell_sock = os.path.join(tmp, "cell.sock")
        self.mposd_sock = os.path.join(tmp, "mposd.sock")
        self.procs = []

    def config(self):
        dofs = ", ".join(self.training_dofs)
        return f"""# written by scripts/cell_harness.py
rt: {{lock_memory: false, cpu_dma_latency: false}}
robot:
  listen_address: 127.0.0.1
  listen_port: {self.port}
  robot_address: 127.0.0.1
  cycle_ms: {self.cycle_ms}
  correction_mode: {self.mode}
  holdon: {"true" if self.mode == "absolute" else "false"}
  dofs: [{dofs}]
  input_tags: [{", ".join([f"AK.A{i + 1}" for i in range(self.signal_count)] + self.extra_tags)}, In.i1]
  status_tag: DiO
  done_tag: Out.o1
  fault_tag: Out.o2
  request_tag: In.i1
signals:
{self.signals_yaml()}controller: {{kind: {self.controller}}}
positioning: {{tolerance_mm: 0.01, tolerance_deg: 0.01, hold_ms: 120, timeout_s: 20}}
training:
  dofs: [{dofs}]
  range_mm: {self.training_range_mm}
  range_deg: 0.5
  speed_mm_s: 10
  speed_deg_s: 1
  directory: {self.tmp}/training
telemetry: {self.telemetry}
control: {{socket: {self.mposd_sock}}}
{self.extra_yaml}"""

    def signals_yaml(self):
        lines = []
        for i in range(self.signal_count):
            where = (f"source: rsi, tag: AK.A{i + 1}" if self.sensors == "rsi"
                     else f"source: udp, channel: {i}")
            raw = ", model: false" if f"s{i + 1}" in self.raw_signals else ""
            lines.append(f"  - {{name: s{i + 1}, {where}, min: 20, max: 150, timeout_ms: 50, "
                         f"max_jump: 2{raw}}}")
        lines += [f"  - {entry}" for entry in self.derived_yaml.splitlines() if entry.strip()]
        udp = (f"udp_stream: {{listen_address: 127.0.0.1, port: {self.udp_port}}}\n"
               if self.sensors == "udp" else "")
        return "\n".join(lines) + "\n" + udp

    def start(self):
        with open(os.path.join(self.tmp, "mposd.yaml"), "w") as f:
            f.write(self.config())
        # mposd first: a controller starts RSI against a sensor that is up.
        self._start_mposd("w")
        cell_log = open(os.path.join(self.tmp, "cellsim.log"), "w")
        self.procs.append(subprocess.Popen(
            [f"{self.bin}/mpos-cellsim", "--address", "127.0.0.1", "--port", str(self.port),
             "--cycle-ms", str(self.robot_cycle_ms), "--mode", self.mode,
             "--control", self.cell_sock,
             "--seed", str(self.seed), "--csv", os.path.join(self.tmp, "cell.csv"),
             # A controller keeps its cycle; where SCHED_FIFO is not allowed it says so and
             # runs normally. Below mposd's RT threads (90, 85, 80).
             "--rt-priority", "70"]
            + self.cellsim_args, stdout=cell_log, stderr=subprocess.STDOUT,
            preexec_fn=_die_with_parent))
        self._wait_for(self.cell_sock)
        # mposd must see the robot before a training can start.
        deadline = time.time() + 10
        while not self.status()["robot_connected"]:
            if time.time() > deadline:
                raise CellError("mposd never saw the simulated robot: see " + self.tmp)
            time.sleep(0.05)

    def _start_mposd(self, log_mode):
        mposd_log = open(os.path.join(self.tmp, "mposd.log"), log_mode)
        self.procs.insert(0, subprocess.Popen(
            [f"{self.bin}/mposd", "--config", os.path.join(self.tmp, "mposd.yaml")],
            stdout=mposd_log, stderr=subprocess.STDOUT, preexec_fn=_die_with_parent))
        self._wait_for(self.mposd_sock)

    def restart_mposd(self, signal_count=None, model=None):
        """As an integrator changes the configuration: mposd stops, its config gets the new
        signal count and the model to load at start, and it starts again (the cell runs on)."""
        mposd = self.procs.pop(0)
        mposd.terminate()
        mposd.wait(timeout=10)
        if os.path.exists(self.mposd_sock):
            os.unlink(self.mposd_sock)
        if signal_count is not None:
            self.signal_count = signal_count
        if model is not None:
            self.extra_yaml += f"model: {model}\n"
        with open(os.path.join(self.tmp, "mposd.yaml"), "w") as f:
            f.write(self.config())
        self._start_mposd("a")
        deadline = time.time() + 10
        while not self.status()["robot_connected"]:
            if time.time() > deadline:
                raise CellError("mposd never saw the simulated robot again: see " + self.tmp)
            time.sleep(0.05)

    def _wait_for(self, path):
        deadline = time.time() + 10
        while not os.path.exists(path):
            for p in self.procs:
                if p.poll() is not None:
                    raise CellError(f"{p.args[0]} exited with {p.returncode}: see {self.tmp}")
            if time.time() > deadline:
                raise CellError(f"{path} did not appear")
            time.sleep(0.05)

    def stop(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        self.procs = []

    def csv_path(self):
        """The cellsim's per-cycle CSV: written when it exits (after stop())."""
        return os.path.join(self.tmp, "cell.csv")

    def cell(self, *words):
        out = subprocess.run([f"{self.bin}/mpos-cellsim", "ctl", "--control", self.cell_sock]
                             + [str(w) for w in words], capture_output=True, text=True)
        if out.returncode != 0:
            raise CellError(f"cellsim {' '.join(map(str, words))}: {out.stdout}{out.stderr}")
        text = out.stdout.strip()
        return json.loads(text) if text.startswith("{") else text

    def mpos(self, *args, check=True):
        out = subprocess.run([f"{self.bin}/mpos"] + [str(a) for a in args]
                             + ["--socket", self.mposd_sock], capture_output=True, text=True)
        if check and out.returncode != 0:
            raise CellError(f"mpos {' '.join(map(str, args))} exited {out.returncode}: "
                            f"{out.stdout}{out.stderr}")
        return out

    def run_mpos(self, *args):
        """An mpos command that does not talk to mposd (solve, say); returns its stdout."""
        out = subprocess.run([f"{self.bin}/mpos"] + [str(a) for a in args],
                             capture_output=True, text=True)
        if out.returncode not in (0, 3):  # 3: solved, a DOF poorly observable
            raise CellError(f"mpos {' '.join(map(str, args))} exited {out.returncode}: "
                            f"{out.stdout}{out.stderr}")
        return out.stdout

    def status(self):
        return json.loads(self.mpos("status").stdout)

    def train(self, force=False):
        # Set-up: the robot program moves to the nominal pose (landing within its
        # repeatability); that pose relative to the part is what later positionings reproduce.
        self.cell("home")
        time.sleep(0.5)
        self.cell("teach")
        out = self.mpos("train", *(["--force"] if force else []), check=False)
        training = self.status()["training"]
        return out, training

    def record(self, seconds, out, faults=None):
        """Starts `mpos record` on this cell's DDS domain; returns the process (wait for it)."""
        args = [f"{self.bin}/mpos", "record", "--domain", str(self.domain), "--out", out,
                "--seconds", str(seconds)] + (["--faults", faults] if faults else [])
        return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def position(self, part, kill=None, kill_after_s=0.3, timeout_s=30):
        """A new part, the robot program's positioning through the RSI tags; optionally a sensor
        fault while it runs. Returns the cellsim's program record."""
        self.cell("part", *part)
        self.cell("program", "position", timeout_s)
        if kill:
            deadline = time.time() + 10
            while self.cell("status")["program"]["state"] != "positioning":
                if time.time() > deadline:
                    raise CellError("the robot program never started positioning")
                time.sleep(0.01)
            time.sleep(kill_after_s)
            self.cell("fault", *kill)
        status = self.cell("wait", timeout_s + 5)
        return status
