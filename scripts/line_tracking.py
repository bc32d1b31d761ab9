"""Tracking a part on a moving conveyor (issue 14, part 6) on the simulated cell: a part that
enters at 1, 10 and 100 mm/s along X, tracked with the part's velocity fed forward (`mpos track`)
and without (`mpos track --plain`), in one run on one trained cell. For each: the time from the
start of tracking until the true error stays within the goal, and the steady true error.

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


def track(cell, speed, feed_forward, seconds, log):
    """A part entering at `speed`; returns the lock-on time and the steady error."""
    cell.mpos("stop")
    cell.cell("conveyor", 0)
    cell.cell("part", -1.0, 0.5, 0.3, 0, 0, 0)
    cell.cell("home")
    time.sleep(0.5)
    cell.cell("conveyor", speed)
    time.sleep(0.2)  # the part is under way when tracking starts
    late_before = cell.cell("status")["counters"]["late"]
    cell.mpos("track", *([] if feed_forward else ["--plain"]))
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
    cell.cell("conveyor", 0)
    cell.mpos("stop")
    goal = GOALS[speed]
    lock = None
    for i, (t, e, *_) in enumerate(samples):
        if all(s[1] <= goal for s in samples[i:]):
            lock = t
            break
    steady = [s for s in samples if s[0] >= seconds - 1.0]

    def rms(i):
        return (sum(s[i] ** 2 for s in steady) / len(steady)) ** 0.5
    out = {"speed_mm_s": speed, "feed_forward": feed_forward, "goal_mm": goal,
           "lock_on_s": lock, "state": state, "late_answers": late,
           "steady_max_mm": max(s[1] for s in steady),
           "steady_median_mm": sorted(s[1] for s in steady)[len(steady) // 2],
           "steady_mean_x_mm": sum(s[2] for s in steady) / len(steady),
           "steady_rms_mm": {"X": rms(2), "Y": rms(3), "Z": rms(4)}}
    log(f"{speed:4d} mm/s {'feed-forward' if feed_forward else 'plain       '}: lock-on "
        f"{'never' if lock is None else f'{lock:.2f} s'}, steady max {out['steady_max_mm']:.4f} "
        f"mm, mean X {out['steady_mean_x_mm']:+.4f} mm, rms X {rms(2):.4f} Y {rms(3):.4f} "
        f"Z {rms(4):.4f}, {late} late answers ({state})")
    return out


def run(bin_dir, tmp, speeds=(0, 1, 10, 100), seconds=3.0, log=print):
    cell = Cell(bin_dir, tmp, cycle_ms=12, mode="relative", training_dofs=("X", "Y", "Z"),
                controller="predictive, max_speed_mm_s: 250, conveyor_dofs: [X]", extra_yaml=LINE_YAML)
    cell.start()
    results = []
    try:
        _, t = cell.train()
        if not t.get("activated"):
            raise RuntimeError(f"the training was not activated: {t}")
        for speed in speeds:
            for feed_forward in (True, False):
                results.append(track(cell, speed, feed_forward, seconds, log))
    finally:
        cell.stop()
    return results


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        print(json.dumps(run(sys.argv[1], tmp, log=lambda s: print(s, file=sys.stderr)),
                         indent=2))
