#!/bin/bash
# Runs the libFuzzer targets of a fuzz build (tests/fuzz/README.md) until each has used CPU_SECONDS
# of CPU time, one process on one core at a time, at nice 19:
#
#   tests/fuzz/run.sh BUILD_DIR CPU_SECONDS [READER...]      (default: every reader)
#
# A target whose binary is not there yet is tried again on the next turn; one still missing then is
# left out, saying so. The readers take turns, a chunk of CHUNK seconds of wall time each
# (environment, default 60), so that all of them have had some time when the run is stopped early;
# STOP_AT (environment, a Unix time) ends the run after the chunk running at that time. Each target
# works on its own copy of its corpus (BUILD_DIR/fuzz_corpus/READER, seeded from
# tests/fuzz/corpus/READER and tests/data/fuzz/READER), keeps going after a finding (-fork=1) and
# writes every crash, timeout and over-sized allocation to BUILD_DIR/fuzz_findings/READER/. Logs go
# to BUILD_DIR/fuzz_logs/; after each chunk, BUILD_DIR/fuzz_logs/summary.txt has one line a reader:
# the CPU seconds it has used (user + system), its executions and its findings.
set -u
build=$(realpath "$1")
budget=$2
shift 2
chunk=${CHUNK:-60}
stop_at=${STOP_AT:-0}
source_dir=$(realpath "$(dirname "$0")/../..")
readers=("$@")
[ ${#readers[@]} -eq 0 ] && readers=(template guides overrides obj ply off stl gltf glb fbx)
logs=$build/fuzz_logs
# Assimp leaks what a failed import had built (tools/lsan.supp says more): not a finding.
export LSAN_OPTIONS=suppressions=$source_dir/tools/lsan.supp:print_suppressions=0
mkdir -p "$logs"
declare -A cpu runs missing
for reader in "${readers[@]}"; do
  corpus=$build/fuzz_corpus/$reader
  mkdir -p "$corpus" "$build/fuzz_findings/$reader"
  cp -n "$source_dir/tests/fuzz/corpus/$reader"/* "$corpus"/ 2>/dev/null
  rm -f "$corpus/README.md"
  [ -d "$source_dir/tests/data/fuzz/$reader" ] && cp -n "$source_dir/tests/data/fuzz/$reader"/* "$corpus"/
  cpu[$reader]=0
  runs[$reader]=0
done

summary() {
  : >"$logs/summary.txt"
  local total_cpu=0 total_runs=0
  for reader in "${readers[@]}"; do
    echo "$reader cpu_seconds=${cpu[$reader]} executions=${runs[$reader]}" \
      "findings=$(ls "$build/fuzz_findings/$reader" | wc -l)" >>"$logs/summary.txt"
    total_cpu=$(awk -v a="$total_cpu" -v b="${cpu[$reader]}" 'BEGIN { print a + b }')
    total_runs=$((total_runs + runs[$reader]))
  done
  echo "total cpu_seconds=$total_cpu executions=$total_runs" >>"$logs/summary.txt"
}

turn=0
while :; do
  turn=$((turn + 1))
  ran=0
  for reader in "${readers[@]}"; do
    awk -v used="${cpu[$reader]}" -v budget="$budget" 'BEGIN { exit !(used >= budget) }' && continue
    [ -n "${missing[$reader]:-}" ] && continue
    [ "$stop_at" -gt 0 ] && [ "$(date +%s)" -ge "$stop_at" ] && break 2
    # A target not built (yet) waits for the next turn; still missing then, it is done.
    if [ ! -x "$build/tests/fuzz/fuzz_$reader" ]; then
      if [ "$turn" -gt 1 ]; then
        echo "run.sh: $build/tests/fuzz/fuzz_$reader is still not there after a full turn:" \
          "leaving $reader out" >&2
        missing[$reader]=1
        continue
      fi
      ran=1
      sleep 5
      continue
    fi
    ran=1
    log=$logs/$reader.$(date +%H%M%S).log
    # -fork=1: one child at a time; /usr/bin/time counts its CPU time once it is waited for.
    /usr/bin/time -f "%U %S" -o "$logs/$reader.time" \
      nice -n 19 "$build/tests/fuzz/fuzz_$reader" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
      -ignore_ooms=1 -max_total_time="$chunk" -timeout=10 -rss_limit_mb=2048 \
      -malloc_limit_mb=1024 -artifact_prefix="$build/fuzz_findings/$reader/" \
      "$build/fuzz_corpus/$reader" >"$log" 2>&1
    cpu[$reader]=$(awk -v before="${cpu[$reader]}" '{print before + $1 + $2}' "$logs/$reader.time")
    # The fork-mode status lines start "#EXECUTIONS: cov: ..."; the last one has the chunk's total.
    chunk_runs=$(grep -oE '^#[0-9]+: cov' "$log" | tail -1 | tr -dc 0-9)
    runs[$reader]=$((runs[$reader] + ${chunk_runs:-0}))
    summary
  done
  [ $ran = 0 ] && break
done
summary
cat "$logs/summary.txt"
