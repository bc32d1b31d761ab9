#!/usr/bin/env python3
"""Issue 9: mposd against mpos-cellsim while the network does its worst, judged by what the robot
applied. The simulated controller holds mposd's configured limits as its own correction limits
would (per-answer step, speed over its cycle, correction within any one second, total offset) and
counts every violation; mposd's books of what the robot holds are compared, IPOC by IPOC, with the
robot's own sum of the answers it took.

  random CYCLE MODE SEED PORT   a seeded random schedule of network faults over training,
                                positioning and tracking: no violation, and the books equal the
                                robot's sum wherever mposd trusts them (else it raised a fault)
  liveness CYCLE MODE PORT      duplicates, reordering by a few packets and lone strays
                                while two parts are positioned: both done, no fault
  reproductions MODE PORT       issue 9's reproductions, one after another, in one cell
  mismatch PORT                 a robot sending every 4 ms against a configured 12 ms
Usage: test_hostile_network.py BIN_DIR CASE ARGS...     (MPOS_HOSTILE_SEEDS=N: N seeds for random)
"""
import csv
import json
import os
import random
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "scripts"))
from cell_harness import Cell  # noqa: E402

# mposd's default limits (board/config/mposd.example.yaml), as the robot enforces them.
LIMITS = ["--limit-step-mm", "0.5", "--limit-step-deg", "0.05",
          "--limit-speed-mm-s", "10", "--limit-speed-deg-s", "1",
          "--limit-rate-mm-s", "25", "--limit-rate-deg-s", "2.5",
          "--limit-offset-mm", "10", "--limit-offset-deg", "2"]
DIGIT = 1e-4  # RKorr carries 4 decimals

problems = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        problems.append(what)


class BooksSampler(threading.Thread):
    """Reads mposd's books (what the robot held before the answer to packet `at_ipoc`) as often
    as the control socket allows, for the comparison with the robot's own record at the end."""

    def __init__(self, cell):
        super().__init__(daemon=True)
        self.cell = cell
        self.samples = []
        self.stopping = threading.Event()

    def run(self):
        while not self.stopping.is_set():
            try:
                s = self.cell.status()
            except Exception:  # mposd busy or restarting: the next sample will do
                time.sleep(0.05)
                continue
            r = s.get("robot")  # a daemon without books (the code before issue 9) has none
            if r is None:
                time.sleep(0.05)
                continue
            self.samples.append((r["at_ipoc"], [r["applied"][d] for d in "XYZABC"],
                                 r["link_fault"], s["fault"]))
            time.sleep(0.03)

    def stop(self):
        self.stopping.set()
        self.join()


class Chaos(threading.Thread):
    """Sends a random network fault to the cell every `every` (min, max) s, drawn from `menu`."""

    def __init__(self, cell, rng, menu, every=(0.1, 0.4)):
        super().__init__(daemon=True)
        self.cell, self.rng, self.menu, self.every = cell, rng, menu, every
        self.stopping = threading.Event()
        self.sent = {}
        self.paused = False

    def run(self):
        while not self.stopping.wait(self.rng.uniform(*self.every)):
            if self.paused:
                continue
            name, *requests = self.rng.choice(self.menu)(self.rng, self.cell.robot_cycle_ms)
            try:
                for words in requests:
                    self.cell.cell(*words)
                self.sent[name] = self.sent.get(name, 0) + 1
            except Exception as e:  # the cell rejects nothing we send; say so if it does
                problems.append(f"cellsim refused {name}: {e}")

    def stop(self):
        self.stopping.set()
        self.join()

    def pause(self, paused):
        self.paused = paused


# Each fault: (name, the cellsim requests…), drawn with the cell's cycle in ms (its IPOC step).
def lose_short(rng, c):
    return "lose 1-3", ["net", "lose", rng.randint(1, 3)]


def lose_long(rng, c):  # longer than mposd's 10 silence cycles, shorter than the robot's limit
    return "lose 15-60 (a silence)", ["net", "lose", rng.randint(15, 60)]


def late_burst(rng, c):
    return "delay burst", ["net", "delay", rng.randint(c // 2 + 1, 8 * c), rng.randint(1, 12)]


def duplicate(rng, c):
    return "duplicates", ["net", "dup", rng.randint(5, 150)]


def reorder(rng, c, depth=4):
    return "reorder", ["net", "reorder", rng.randint(5, 60), rng.randint(1, depth)]


def reorder_few(rng, c):
    # A few packets: three at 4 ms, two at 12 ms. Three cycles at 12 ms (42 ms late) outlast the
    # harness's 50 ms signal timeout, and then the signals are rightly invalid.
    return reorder(rng, c, 3 if c == 4 else 2)


def stray(rng, c):
    offset = rng.choice([-1, 1]) * rng.randint(1, 2000) * c + rng.choice([0, 0, 0, 1])
    return "stray", ["net", "stray", offset, rng.choice(["same", "other"])]


def flood(rng, c):
    return "flood", ["net", "flood", rng.choice(["garbage", "rob", "foreign"]), rng.randint(1, 4),
                     rng.randint(20, 300)]


def flood_in_silence(rng, c):
    kind = rng.choice(["garbage", "rob", "foreign"])
    return ("silence with a flood", ["net", "lose", rng.randint(20, 50)],
            ["net", "flood", kind, 2, 100])


HOSTILE = [lose_short, lose_long, late_burst, duplicate, reorder, stray, flood, flood_in_silence]
BENIGN = [duplicate, reorder_few, stray]


def hostile_cell(bin_dir, tmp, cycle, mode, seed, **kw):
    return Cell(bin_dir, tmp, cycle_ms=int(cycle), mode=mode, seed=seed,
                training_dofs=("X", "Y", "Z"),
                cellsim_args=LIMITS + kw.pop("cellsim_args", []), **kw)


def finish(cell, sampler, label):
    """Stops everything; then the robot's monitor and the books, IPOC by IPOC."""
    sampler.stop()
    robot = cell.cell("status")
    mposd = cell.status()
    cell.stop()
    m = robot["monitor"]
    worst = ", ".join(f"{k} {m[k]['worst_mm']:.4f}/{m[k]['limit_mm']:g}"
                      for k in ("step", "speed", "rate", "offset"))
    check(m["violations"] == 0, f"{label}: the robot saw {m['violations']} limit violations "
          f"(first: {m['first']}); worst X/Y/Z {worst}")
    rows = {}
    with open(cell.csv_path()) as f:
        for r in csv.DictReader(f):
            rows[int(r["ipoc"])] = [round(float(r["corr_" + d]) / DIGIT) for d in "XYZABC"]
    compared = skipped = 0
    wrong = []
    for ipoc, applied, link_fault, fault in sampler.samples:
        if ipoc not in rows:
            continue
        if link_fault != "none":
            skipped += 1  # mposd distrusts them, and moves nothing (it faults when asked to)
            continue
        compared += 1
        mine = [round(a / DIGIT) for a in applied]
        if mine != rows[ipoc]:
            wrong.append((ipoc, mine, rows[ipoc]))
    check(not wrong and compared > 0,
          f"{label}: mposd's books equal the robot's sum at {compared} sampled IPOCs "
          f"({skipped} while it distrusted them)" + (f"; first differences {wrong[:3]}"
                                                     if wrong else ""))
    c = robot["counters"]
    print(f"     {label}: robot {c['packets']} packets, {c['answers']} answers taken, "
          f"{c['late']} late, {c['lost']} lost, {c['delayed']} delayed, {c['duplicated']} "
          f"duplicated, {c['strays']} strays, {c['flood']} flood datagrams; mposd "
          + ", ".join(f"{k} {v}" for k, v in mposd["counters"].items()
                      if k in ("lost_packets", "stale_packets", "duplicate_packets",
                               "out_of_sequence_packets", "foreign_packets",
                               "malformed_packets", "silences", "resumed", "restarts")),
          flush=True)
    return robot, mposd


def train_until_active(cell, label, chaos=None):
    out, t = cell.train()
    if not (t.get("state") == "done" and t.get("activated")) and chaos:
        print(f"     {label}: training under faults ended {t.get('state')} "
              f"({t.get('error', '')}); again without", flush=True)
        chaos.pause(True)
        time.sleep(0.5)  # what was sent has run its course
        out, t = cell.train()
        chaos.pause(False)
    check(t.get("state") == "done" and t.get("activated"),
          f"{label}: a model is active ({t.get('state')}, {t.get('error', '')})")


def random_case(bin_dir, tmp, cycle, mode, seed):
    rng = random.Random(int(seed))
    label = f"{cycle} ms {mode} seed {seed}"
    cell = hostile_cell(bin_dir, tmp, cycle, mode, int(seed))
    cell.start()
    sampler = BooksSampler(cell)
    sampler.start()
    chaos = Chaos(cell, rng, HOSTILE)
    try:
        chaos.start()
        train_until_active(cell, label, chaos)  # the first training runs under the faults
        outcomes = []
        for _ in range(3):
            part = [round(rng.uniform(-4, 4), 2) for _ in range(3)] + [0, 0, 0]
            outcomes.append(cell.position(part, timeout_s=15)["program"]["state"])
        cell.mpos("track")
        x0 = rng.uniform(-2, 2)
        for step in range(30):  # a conveyor: 1 mm/s along X
            cell.cell("part", round(x0 + 0.01 * step * 10, 3), 1, -1, 0, 0, 0)
            time.sleep(0.1)
        cell.mpos("stop")
        time.sleep(0.5)
    finally:
        chaos.stop()
    time.sleep(0.5)
    print(f"     {label}: faults sent {chaos.sent}; positionings {outcomes}", flush=True)
    finish(cell, sampler, label)


def liveness_case(bin_dir, tmp, cycle, mode):
    label = f"liveness {cycle} ms {mode}"
    cell = hostile_cell(bin_dir, tmp, cycle, mode, 3)
    cell.start()
    sampler = BooksSampler(cell)
    sampler.start()
    try:
        train_until_active(cell, label)
        chaos = Chaos(cell, random.Random(11), BENIGN, every=(0.02, 0.08))
        chaos.start()
        try:
            for part in [(3, -2, 1.5, 0, 0, 0), (-2.5, 1, -3, 0, 0, 0)]:
                p = cell.position(part, timeout_s=20)["program"]
                e = max(abs(p["true_error"][d]) for d in "XYZ") if p.get("true_error") else None
                check(p["state"] == "done", f"{label}: part {part[:3]} {p['state']} after "
                      f"{p['seconds']} s, true error {e}")
            check(cell.status()["fault"] == "none", f"{label}: mposd reports no fault")
        finally:
            chaos.stop()
        print(f"     {label}: faults sent {chaos.sent}", flush=True)
    finally:
        finish(cell, sampler, label)


def wait_for(predicate, seconds, what):
    deadline = time.time() + seconds
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    print(f"     (waited {seconds} s for {what})", flush=True)
    return False


def reproductions(bin_dir, tmp, mode):
    label = f"reproductions {mode}"
    cell = hostile_cell(bin_dir, tmp, 4, mode, 5, cellsim_args=["--nan-as-text", "1"])
    cell.start()
    sampler = BooksSampler(cell)
    sampler.start()
    try:
        train_until_active(cell, label)
        # A stopped robot with a flood of foreign and malformed datagrams: it is silent.
        p = cell.position((3, 0, 0, 0, 0, 0))["program"]
        check(p["state"] == "done", f"{label}: positioned 3 mm ({p['state']})")
        silences = cell.status()["counters"]["silences"]
        cell.cell("net", "flood", "garbage", 2, 300)
        cell.cell("net", "lose", 80)
        check(wait_for(lambda: not cell.status()["robot_connected"], 1.0, "silence"),
              f"{label}: silent while the flood goes on (robot_connected false)")
        time.sleep(0.5)
        st = cell.status()
        check(st["counters"]["silences"] == silences + 1 and st["robot_connected"],
              f"{label}: one silence, and back in the same session "
              f"(resumed {st['counters'].get('resumed')})")
        # The robot back with its correction reset (RSI started again): nothing carries over.
        cell.cell("home")
        time.sleep(0.4)
        # One stray <Rob> with IPOC − 4000, from another port and from the robot's own, then a
        # part 12 mm away: the offset limit holds.
        cell.cell("net", "stray", -4000, "other")
        cell.cell("net", "stray", -4000, "same")
        p = cell.position((3, 0, 0, 0, 0, 0))["program"]
        check(p["state"] == "done", f"{label}: positioned 3 mm again ({p['state']})")
        restarts = cell.status()["counters"]["restarts"]
        cell.cell("net", "stray", -4000, "other")
        cell.cell("net", "stray", -4000, "same")
        time.sleep(0.1)
        check(cell.status()["counters"]["restarts"] == restarts, f"{label}: no restart from strays")
        # The part moves 12 mm while the robot still holds its 3 mm: positioned again from there
        # (no new RSI session), the total may not pass 10 mm.
        cell.cell("part", 12, 0, 0, 0, 0, 0)
        cell.mpos("position", "--wait", check=False)
        held = cell.cell("status")["correction"]["X"]
        state = cell.status()["state"]
        check(state != "done" and abs(held) <= 10 + 1e-9,
              f"{label}: a part 12 mm away is not 'done' ({state}), the robot holds "
              f"{held:.4f} mm (max_offset_mm 10)")
        # Duplicates for 1.5 s while positioning: the books stay the robot's sum (checked below).
        cell.cell("net", "dup", 375)
        p = cell.position((-2, 2, 1, 0, 0, 0))["program"]
        held = cell.cell("status")["correction"]
        offset = cell.status()["offset"]
        off = max(abs(held[d] - offset[d]) for d in "XYZ")
        check(p["state"] == "done" and off <= 0.01,
              f"{label}: positioned under 1.5 s of duplicates ({p['state']}); what mposd wants "
              f"and what the robot holds differ by {off:.4f} mm")
        # One odd IPOC step (+1 from the robot's own port): the lost count stays right.
        lost = cell.status()["counters"]["lost_packets"]
        robot_lost = cell.cell("status")["counters"]["lost"]
        cell.cell("net", "stray", 1, "same")
        time.sleep(1.0)
        check(cell.status()["counters"]["lost_packets"] - lost
              <= cell.cell("status")["counters"]["lost"] - robot_lost + 1,
              f"{label}: an odd IPOC step does not inflate the lost count")
        # A sensor wired to the robot's I/O reads NaN: the packet is still answered, the signal
        # dropped, positioning goes on without it.
        late = cell.cell("status")["counters"]["late"]
        cell.cell("part", 1, -1, 0.5, 0, 0, 0)
        cell.cell("program", "position", 20)
        time.sleep(0.3)
        cell.cell("fault", "s4", "nan")
        p = cell.cell("wait", 25)["program"]
        st = cell.status()
        rs = cell.cell("status")
        check(p["state"] == "done", f"{label}: positioned with a NaN sensor ({p['state']})")
        check(rs["counters"]["late"] - late <= 10 and not rs["stopped"],
              f"{label}: every NaN packet answered ({rs['counters']['late'] - late} late)")
        s4 = [s for s in st["signals"] if s["name"] == "s4"][0]["state"]
        bad = st["counters"].get("bad_value_packets", 0)
        check(s4 == "not_finite" and bad > 0, f"{label}: s4 is {s4}, {bad} packets with a bad value")
        cell.cell("fault", "s4", "ok")
    finally:
        robot, mposd = finish(cell, sampler, label)
    log = open(os.path.join(tmp, "mposd.log")).read()
    lines = sum(1 for line in log.splitlines() if "malformed" in line)
    malformed = mposd["counters"]["malformed_packets"]
    check(malformed >= 300 and lines <= 8,
          f"{label}: {lines} log lines about {malformed} malformed datagrams in 0.6 s")


def mismatch(bin_dir, tmp):
    label = "a 4 ms robot against robot.cycle_ms 12"
    cell = Cell(bin_dir, tmp, cycle_ms=12, robot_cycle_ms=4, mode="relative",
                training_dofs=("X",), training_range_mm=3, cellsim_args=LIMITS)
    cell.start()
    sampler = BooksSampler(cell)
    sampler.start()
    try:
        cell.mpos("train", check=False)
        st = cell.status()
        text = st.get("fault_text", "")
        check(st["fault"] == "robot_link" and "4.0 ms" in text and "12" in text,
              f"{label}: fault {st['fault']}: {text}")
    finally:
        finish(cell, sampler, label)


class _Kept:
    def __init__(self, path):
        self.path = path

    def __enter__(self):
        os.makedirs(self.path, exist_ok=True)
        return self.path

    def __exit__(self, *exc):
        return False


def main():
    bin_dir, case, args = sys.argv[1], sys.argv[2], sys.argv[3:]
    keep = os.environ.get("MPOS_KEEP_TMP")  # a directory: the logs stay there
    with (tempfile.TemporaryDirectory(prefix="mpos-hostile-") if not keep
          else _Kept(keep)) as tmp:
        if case == "random":
            cycle, mode, seed = args
            for k in range(int(os.environ.get("MPOS_HOSTILE_SEEDS", "1"))):
                sub = os.path.join(tmp, str(k))
                os.mkdir(sub)
                random_case(bin_dir, sub, cycle, mode, int(seed) + 1000 * k)
        elif case == "liveness":
            liveness_case(bin_dir, tmp, *args)
        elif case == "reproductions":
            reproductions(bin_dir, tmp, *args)
        elif case == "mismatch":
            mismatch(bin_dir, tmp, *args)
        else:
            sys.exit(f"unknown case {case}")
        if problems:
            print(f"{len(problems)} problems; logs were in {tmp}")
            for p in problems:
                print("  " + p)
            sys.exit(1)


if __name__ == "__main__":
    main()
