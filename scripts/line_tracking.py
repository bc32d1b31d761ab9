"""Tracking a part on a moving conveyor (issue 14, part 6) on the simulated cell: a part that
enters at 1, 10 and 100 mm/s along X, tracked with the conveyor encoder's velocity fed forward
(`mpos track`; the cell's encoder rides in <Rob> as Enc.X), with the velocity estimated from the
loop's own measurements (`mpos track --no-encoder`) and without feed-forward (`mpos track
--plain`), in one run on one trained cell. For each: the time from the start of tracking until
the true error stays within the goal for half a second (lock-on), the steady true error over the
last second, and the compute overruns in the run (each one a cycle the robot held).

    python3 scripts/line_tracking.py build/bin        # prints a table, then the figures as JSON
"""
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cell_harness import Cell  # noqa: E402

# The goal per speed (mm): the 0.01 at 1 mm/s and 0.1 at 100 mm/s; 10 mm/s in between.
GOALS = {0: 0.01, 1: 0.01, 10: 0.03, 100: 0.1}
# Limits configured for the line: the controller may move at 250 mm/s (a part at 100 mm/s and
# the catching up), the offset covers the travel.
LINE_YAML = "limits: {max_step_mm: 4, max_offset_mm: 450, max_rate_mm_s: 300}\n"


def worst(e):
    return max(abs(e[d]) for d in ("X", "Y", "Z"))


HOLD_S = 0.5  # lock-on: within the goal for this long

# How `mpos track` is asked, per mode.
MODES = {"encoder": [], "estimate": ["--no-encoder"], "plain": ["--plain"]}


def track(cell, speed, mode, seconds, log):
    """A part entering at `speed`; returns the lock-on time and the steady error."""
    cell.mpos("stop")
    cell.cell("conveyor", 0)
    cell.cell("part", -1.0, 0.5, 0.3, 0, 0, 0)
    cell.cell("home")
    time.sleep(0.5)
    cell.cell("conveyor", speed)
    time.sleep(0.2)  # the part is under way when tracking starts
    late_before = cell.cell("status")["counters"]["late"]
    overruns_before = cell.status()["counters"]["compute_overruns"]
    cell.mpos("track", *MODES[mode])
    start = time.time()
    samples = []
    while time.time() - start < seconds:
        st = cell.cell("status")
        e = st["true_error"]
        samples.append((time.time() - start, worst(e), e["X"], e["Y"], e["Z"]))
        time.sleep(0.02)
    state = cell.status()["state"]
    # An answer that came late is a correction the robot did not take: at 100 mm/s a cycle's
    # 1.2 mm, which the loop then makes up. Counted, so a spike can be told from the controller.
    late = cell.cell("status")["counters"]["late"] - late_before
    # A compute step that overran its cycle: the robot holds one cycle (1.2 mm behind at
    # 100 mm/s) and the loop catches up in the next.
    overruns = cell.status()["counters"]["compute_overruns"] - overruns_before
    cell.cell("conveyor", 0)
    cell.mpos("stop")
    goal = GOALS[speed]
    # Locked on: from then on within the goal for half a second (a compute overrun later, the
    # robot holding one cycle, is not a loss of lock; the steady figures show it).
    lock = None
    for i, (t, e, *_) in enumerate(samples):
        held = [s for s in samples[i:] if s[0] <= t + HOLD_S]
        if samples[-1][0] >= t + HOLD_S and all(s[1] <= goal for s in held):
            lock = t
            break
    steady = [s for s in samples if s[0] >= seconds - 1.0]

    def rms(i):
        return (sum(s[i] ** 2 for s in steady) / len(steady)) ** 0.5
    out = {"speed_mm_s": speed, "mode": mode, "goal_mm": goal,
           "lock_on_s": lock, "state": state, "late_answers": late, "compute_overruns": overruns,
           "steady_max_mm": max(s[1] for s in steady),
           "steady_median_mm": sorted(s[1] for s in steady)[len(steady) // 2],
           "steady_mean_x_mm": sum(s[2] for s in steady) / len(steady),
           "steady_rms_mm": {"X": rms(2), "Y": rms(3), "Z": rms(4)}}
    log(f"{speed:4d} mm/s {mode:8s}: lock-on "
        f"{'never' if lock is None else f'{lock:.2f} s'}, steady max {out['steady_max_mm']:.4f} "
        f"mm, mean X {out['steady_mean_x_mm']:+.4f} mm, rms X {rms(2):.4f} Y {rms(3):.4f} "
        f"Z {rms(4):.4f}, {late} late answers, {overruns} compute overruns ({state})")
    return out


def run(bin_dir, tmp, speeds=(0, 1, 10, 100), seconds=3.0, log=print):
    cell = Cell(bin_dir, tmp, cycle_ms=12, mode="relative", training_dofs=("X", "Y", "Z"),
                controller="predictive, max_speed_mm_s: 250, conveyor_dofs: [X], "
                           "conveyor_encoder: {signal: belt, direction: [1, 0, 0]}",
                extra_yaml=LINE_YAML, cellsim_args=["--conveyor-encoder", "Enc.X"],
                extra_tags=["Enc.X"],
                derived_yaml="{name: belt, source: rsi, tag: Enc.X, model: false}")
    cell.start()
    results = []
    try:
        _, t = cell.train()
        if not t.get("activated"):
            raise RuntimeError(f"the training was not activated: {t}")
        for speed in speeds:
            for mode in MODES:
                results.append(track(cell, speed, mode, seconds, log))
    finally:
        cell.stop()
    return results


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        print(json.dumps(run(sys.argv[1], tmp, log=lambda s: print(s, file=sys.stderr)),
                         indent=2))
