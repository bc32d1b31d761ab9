#!/usr/bin/env bash
# The main job: sets everything up, solves the shipped example training traces of the simulated
# Fig. 4 cell and prints the paper-like tables, then runs the simulated cell end to end: mposd
# trains through RSI, positions new parts, and keeps working when a sensor dies.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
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
