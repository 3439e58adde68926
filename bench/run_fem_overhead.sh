#!/usr/bin/env bash
# FEM barrier overhead (issue: at most 15 % slower than the same scene with a rigid barrier):
# the Jiang (2013) flume with its elastic FEM barrier against its twin with a rigid block wall,
# same grains, same steps, to the end of the first impact (t = 2 s by default).
# Usage: bench/run_fem_overhead.sh [END_TIME] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
end=${1:-2.0}; threads=${2:-2}
bin=${DEBRISFLOW:-build/release/debrisflow}
out=$(mktemp -d)
for scene in bench/jiang_rigid_barrier.json validation_data/jiang2013/scene.json; do
  $bin run "$scene" --out "$out/$(basename "$(dirname "$scene")")_$(basename "$scene" .json)" \
    --set /time/end="$end" --set /time/output_interval=0.01 --threads "$threads" --quiet
done
python3 - "$out" <<'PY'
import json, sys, glob, os
rows = {}
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*", "summary.json"))):
    s = json.load(open(f)); rows[s["scene"]] = s
for name, s in rows.items():
    print(f"{name:28s} wall {s['wall_time_s']:8.1f} s  steps {s['steps']}  spheres {s['counts']['dem']}  fem elements {s['counts']['fem_elements']}")
r, f = rows.get("jiang2013_rigid_barrier"), rows.get("jiang2013")
if r and f:
    print(f"FEM barrier overhead, two runs: {100 * (f['wall_time_s'] / r['wall_time_s'] - 1):+.1f} % (limit +15 %)")
if f and "timings_s" in f:
    # Within the FEM run itself (immune to the machine's speed drifting between the two runs):
    # the barrier's subcycles and the grain-barrier coupling against the rest of the step.
    t = f["timings_s"]; barrier = t["fem"] + t["couplings"]
    print("FEM run timings (s): " + ", ".join(f"{k} {v:.1f}" for k, v in t.items()))
    print(f"FEM barrier share of the coupled step: +{100 * barrier / (f['wall_time_s'] - barrier):.1f} % (limit +15 %)")
PY
