#!/usr/bin/env bash
# `mpirun -n 2 graspscore validate` writes the same records as one process (wall_ms aside),
# after a rank is killed mid-run `--resume` completes the file to the same records, and
# `mpirun -n 2 graspscore probe` writes the same report as one process.
# Usage: mpi_validate.sh <graspscore> <work dir>
set -euo pipefail
graspscore=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
export OMPI_MCA_rmaps_base_oversubscribe=1                       # 2 ranks on any machine
args=(validate --object hammer --grasps grasps.json --tests lift,hold,slide --slide-directions 4 --threads 1)
"$graspscore" propose --object hammer --count 16 --seed 3 --out grasps.json > /dev/null
"$graspscore" "${args[@]}" --out one.jsonl > /dev/null
timeout 300 mpirun -n 2 "$graspscore" "${args[@]}" --out two.jsonl > two.log 2>&1
# Kill rank 1 once a few records are written, then resume.
timeout 300 mpirun -n 2 "$graspscore" "${args[@]}" --out killed.jsonl > killed.log 2>&1 &
run=$!
for _ in $(seq 1 600); do
  [[ -f killed.jsonl && $(wc -l < killed.jsonl) -ge 12 ]] && break
  sleep 0.05
done
pkill -9 -f -n "graspscore validate.*killed.jsonl" || true
wait $run || true
lines_killed=$(wc -l < killed.jsonl)
timeout 300 mpirun -n 2 "$graspscore" "${args[@]}" --out killed.jsonl --resume > resumed.log 2>&1
/usr/bin/python3 - "$lines_killed" <<'PY'
import json, sys
def records(path):
    return [{k: v for k, v in json.loads(l).items() if k != "wall_ms"} for l in open(path)]
one, two, resumed = records("one.jsonl"), records("two.jsonl"), records("killed.jsonl")
assert len(one) == 1 + 16 * 6, len(one)
assert two == one, "2 ranks differ from one process"
assert resumed == one, "the resumed file differs from one process"
print(f"2 ranks = 1 process ({len(one) - 1} records); killed after {int(sys.argv[1]) - 1} records, resumed to the same file")
PY
"$graspscore" probe --object hammer --grasps 2 --threads 1 --out probe1.json > /dev/null
timeout 300 mpirun -n 2 "$graspscore" probe --object hammer --grasps 2 --threads 1 --out probe2.json > probe2.log 2>&1
/usr/bin/python3 - <<'PY'
import json
def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if k not in ("wall_ms", "wall_s")}
    if isinstance(o, list):
        return [strip(x) for x in o]
    return o
one, two = (strip(json.load(open(p))) for p in ("probe1.json", "probe2.json"))
assert one == two, "the 2-rank probe differs from one process"
assert len(one["probes"]) == 2
print("probe: 2 ranks = 1 process")
PY
cd / && rm -rf "$work"
