#!/usr/bin/env bash
# The main job: sets everything up, solves the shipped example training traces of the simulated
# Fig. 4 cell and prints the paper-like tables, then runs the simulated cell end to end: mposd
# trains through RSI, positions new parts, and keeps working when a sensor dies.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
echo "=== Building mpos, mposd and mpos-cellsim in build/ (the first time takes minutes) ==="
# Ninja's progress folded to a line per tenth of the build; the whole log is build-demo.log.
set +e
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=RelWithDebInfo --target mpos mposd mpos-cellsim \
  2>&1 | tee build-demo.log | awk -F'[][/]' '/^\[[0-9]+\/[0-9]+\]/ {
    p = int(10 * $2 / $3); if (p != last) { printf "  built %d of %d steps\n", $2, $3; last = p } }
    { fflush() }'
built=${PIPESTATUS[0]}
set -e
if [ "$built" -ne 0 ]; then
  tail -40 build-demo.log
  echo "demo: the build failed (the whole log: build-demo.log)"
  exit 1
fi
echo "=== Training on X, Y, Z (paper eqs. 10 and 16) ==="
build/bin/mpos solve --trace training/examples/xyz.trace.csv --out build/xyz.model.json
echo
echo "=== The same without signal 4, as after a sensor failure (paper eqs. 9 and 15) ==="
build/bin/mpos solve --trace training/examples/xyz.trace.csv --drop s4
echo
echo "=== With +-0.5 deg about B added (paper eq. 17): B is flagged ==="
build/bin/mpos solve --trace training/examples/xyzb.trace.csv

echo
# The simulated cell end to end: mpos-cellsim is the KUKA controller, the arm and the Fig. 4
# sensors; mposd trains on it, positions new parts and survives a sensor failure.
python3 scripts/demo_cell.py build/bin build/demo
