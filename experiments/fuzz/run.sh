#!/usr/bin/env bash
# Builds the libFuzzer harnesses (build-fuzz: clang, ASan + UBSan) when needed and runs each
# for SECONDS, one after the other, on a scratch copy of its seed corpus. Prints per harness
# the executions, exec/s and what it found; exits 1 if any found a crash, leak, UB, timeout
# or out-of-memory (the input is kept under the scratch folder's artifacts/).
# Usage: experiments/fuzz/run.sh SECONDS [HARNESS ...]   (harnesses: names below, no fuzz_)
# Environment: GRASPSCORE_FUZZ_BUILD (build folder, default build-fuzz),
#              GRASPSCORE_FUZZ_SCRATCH (scratch folder, default a fresh one under /tmp).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
all=(grasps object_json gripper rollouts mesh_obj mesh_stl npy npz ply urdf gripper_urdf views acronym)

seconds=${1:-}
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds == 0)); then
  echo "usage: $0 SECONDS [HARNESS ...] (harnesses: ${all[*]})" >&2
  exit 2
fi
shift
harnesses=("$@")
((${#harnesses[@]} > 0)) || harnesses=("${all[@]}")

build=${GRASPSCORE_FUZZ_BUILD:-$root/build-fuzz}
scratch=${GRASPSCORE_FUZZ_SCRATCH:-$(mktemp -d /tmp/graspscore-fuzz.XXXXXX)}
mkdir -p "$scratch/artifacts" "$scratch/logs"

# configure and build the harnesses
build_harnesses() {
  if [[ ! -f $build/build.ninja ]]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPSCORE_FUZZ=ON \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >"$scratch/logs/configure.log" 2>&1 ||
      { cat "$scratch/logs/configure.log"; exit 1; }
  fi
  local targets=()
  for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}" >"$scratch/logs/build.log" 2>&1 ||
    { tail -n 60 "$scratch/logs/build.log"; exit 1; }
}

# what a libFuzzer log says it found ("none" when nothing)
finding_of() {
  local log=$1
  if grep -q "ERROR: LeakSanitizer" "$log"; then echo leak
  elif grep -q "ERROR: AddressSanitizer" "$log"; then echo "memory error (ASan)"
  elif grep -q "runtime error:" "$log"; then echo "undefined behaviour (UBSan)"
  elif grep -q "ERROR: libFuzzer: timeout" "$log"; then echo timeout
  elif grep -q -e "ERROR: libFuzzer: out-of-memory" -e "ERROR: libFuzzer: malloc" "$log"; then
    echo out-of-memory
  elif grep -q "ERROR: libFuzzer: deadly signal" "$log"; then echo "crash (abort, uncaught exception)"
  else echo crash
  fi
}

# value of a libFuzzer final statistic
stat_of() { sed -n "s/^stat::$2: *//p" "$1" | tail -n 1; }

# runs one harness; prints its table row; returns 1 on a finding
run_one() {
  local h=$1 exe=$build/experiments/fuzz/fuzz_$1
  local corpus=$scratch/corpus/$h log=$scratch/logs/$h.log
  mkdir -p "$corpus"
  cp -r "$here/corpus/$h/." "$corpus/"
  # assimp leaks on malformed meshes (lsan.supp), and libFuzzer scans the whole heap after every
  # input that leaks: the mesh harnesses look for leaks once, at exit, instead
  local leaks=1
  [[ $h == mesh_* ]] && leaks=0
  local args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -detect_leaks="$leaks"
              -print_final_stats=1 -artifact_prefix="$scratch/artifacts/$h-")
  [[ -f $here/dict/$h.dict ]] && args+=(-dict="$here/dict/$h.dict")
  local rc=0 pid
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=16} \
    LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$here/lsan.supp:print_suppressions=0} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "$exe" "${args[@]}" "$corpus" >"$log" 2>&1 &
  pid=$!
  wait "$pid" || rc=$?
  rm -rf "/dev/shm/graspscore-fuzz-$pid"  # left behind when the harness died
  local execs rate result artifact
  execs=$(stat_of "$log" number_of_executed_units)
  rate=$(stat_of "$log" average_exec_per_sec)
  if ((rc == 0)); then
    result="none"
  else
    result=$(finding_of "$log")
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -n 1)
    result+=" -> ${artifact:-no input saved}; log $log"
  fi
  printf '%-12s %12s %8s  %s\n' "$h" "${execs:-?}" "${rate:-?}" "$result"
  ((rc == 0))
}

build_harnesses
echo "graspscore fuzz: ${seconds} s per harness; scratch $scratch"
printf '%-12s %12s %8s  %s\n' harness executions exec/s finding
failed=0
for h in "${harnesses[@]}"; do run_one "$h" || failed=1; done
exit "$failed"
