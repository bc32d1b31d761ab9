#!/usr/bin/env python3
"""Runs clang-tidy once on each translation unit, skipping the ones whose clean result is cached.

A result is cached only when clang-tidy found nothing, under a key made of everything that can
change what it says about the unit: clang-tidy's version, the .clang-tidy file, the compile
command, and the content of the unit and of every header it includes (the list Ninja recorded
when it compiled the unit). Paths inside the checkout are taken relative to it, so a clean clone
elsewhere on the machine hits the same entries. A unit Ninja has not compiled yet is checked and
not cached.

Usage: tidy_cached.py BUILD_DIR UNIT...   (the cache: $MPOS_TIDY_CACHE or ~/.cache/mpos/clang-tidy)
"""

import concurrent.futures
import hashlib
import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def ninja_deps(build):
    """Object file (as Ninja names it, relative to the build dir) -> headers it was built from."""
    out = subprocess.run(["ninja", "-C", str(build), "-t", "deps"], check=True,
                         capture_output=True, text=True).stdout
    deps, current = {}, None
    for line in out.splitlines():
        if not line.strip():
            current = None
        elif not line.startswith(" "):
            obj, _, state = line.partition(": ")
            current = [] if "(VALID)" in state else None
            if current is not None:
                deps[obj] = current
        elif current is not None:
            current.append(line.strip())
    return deps


def relative(text):
    """`text` with this checkout's absolute path taken out, so clones share keys."""
    return text.replace(str(ROOT) + "/", "")


class Hasher:
    """Content hashes of files, each file read once per run."""

    def __init__(self):
        self.known = {}

    def file(self, path):
        if path not in self.known:
            try:
                self.known[path] = hashlib.sha256(Path(path).read_bytes()).hexdigest()
            except OSError:
                self.known[path] = "missing"
        return self.known[path]


def unit_key(entry, headers, hasher, base):
    h = hashlib.sha256(base)
    h.update(relative(entry["command"]).encode())
    for dep in sorted(headers):
        h.update(relative(dep).encode() + b"\0" + hasher.file(dep).encode() + b"\n")
    return h.hexdigest()


def run_tidy(build, unit):
    proc = subprocess.run(["clang-tidy", "-p", str(build), "--quiet", unit],
                          capture_output=True, text=True)
    return proc.returncode == 0, proc.stdout + proc.stderr


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    build = Path(sys.argv[1]).resolve()
    units = [str(Path(u).resolve()) for u in sys.argv[2:]]
    cache = Path(os.environ.get("MPOS_TIDY_CACHE",
                                Path.home() / ".cache" / "mpos" / "clang-tidy"))
    cache.mkdir(parents=True, exist_ok=True)

    entries = {}
    for e in json.loads((build / "compile_commands.json").read_text()):
        entries.setdefault(str(Path(e["directory"], e["file"]).resolve()), e)
    missing = [u for u in units if u not in entries]
    if missing:
        sys.exit("lint: not in %s/compile_commands.json: %s" % (build, " ".join(missing)))

    version = subprocess.run(["clang-tidy", "--version"], check=True, capture_output=True,
                             text=True).stdout
    base = (version + (ROOT / ".clang-tidy").read_text()).encode()
    deps = ninja_deps(build)
    hasher = Hasher()

    todo, keys, cached = [], {}, 0
    for unit in units:
        args = shlex.split(entries[unit]["command"])
        obj = args[args.index("-o") + 1] if "-o" in args else None
        if obj in deps:
            keys[unit] = unit_key(entries[unit], deps[obj], hasher, base)
            if (cache / keys[unit]).exists():
                cached += 1
                continue
        todo.append(unit)

    print("lint: clang-tidy on %d translation units: %d unchanged since a clean check, %d to check"
          % (len(units), cached, len(todo)), flush=True)
    failed = []
    # Each clean result is cached as soon as it is known, so an interrupted run keeps its work.
    with concurrent.futures.ThreadPoolExecutor(os.cpu_count() or 2) as pool:
        runs = {pool.submit(run_tidy, build, unit): unit for unit in todo}
        for done in concurrent.futures.as_completed(runs):
            unit, (ok, output) = runs[done], done.result()
            if ok and unit in keys:
                (cache / keys[unit]).write_text(relative(unit) + "\n")
            elif not ok:
                failed.append(unit)
                print(output, end="", flush=True)
    if failed:
        sys.exit("lint: clang-tidy found problems in %d units: %s"
                 % (len(failed), " ".join(relative(u) for u in failed)))


if __name__ == "__main__":
    main()
