#!/bin/bash
# Runs the libFuzzer targets of a fuzz build (tests/fuzz/README.md) one after the other, each as one
# process on one core at nice 19, for SECONDS of wall time each:
#
#   tests/fuzz/run.sh BUILD_DIR SECONDS [READER...]      (default: every reader)
#
# Each target works on its own copy of its corpus (BUILD_DIR/fuzz_corpus/READER, seeded from
# tests/fuzz/corpus/READER and tests/data/fuzz/READER) and keeps going after a finding (-fork=1),
# writing every crash, timeout and over-sized allocation to BUILD_DIR/fuzz_findings/READER/. Its log
# is BUILD_DIR/fuzz_logs/READER.log; one line per target goes to BUILD_DIR/fuzz_logs/summary.txt:
# the reader, the CPU seconds it used (user + system), its executions and its findings.
set -u
build=$(realpath "$1")
seconds=$2
shift 2
source_dir=$(realpath "$(dirname "$0")/../..")
readers=("$@")
[ ${#readers[@]} -eq 0 ] && readers=(template guides overrides obj ply off stl gltf glb fbx)
mkdir -p "$build/fuzz_logs"
for reader in "${readers[@]}"; do
  corpus=$build/fuzz_corpus/$reader
  findings=$build/fuzz_findings/$reader
  log=$build/fuzz_logs/$reader.log
  mkdir -p "$corpus" "$findings"
  cp -n "$source_dir/tests/fuzz/corpus/$reader"/* "$corpus"/ 2>/dev/null
  rm -f "$corpus/README.md"
  [ -d "$source_dir/tests/data/fuzz/$reader" ] && cp -n "$source_dir/tests/data/fuzz/$reader"/* "$corpus"/
  start=$(date +%s)
  # -fork=1: one child at a time; its CPU time is counted by /usr/bin/time once it is waited for.
  /usr/bin/time -f "%U %S" -o "$build/fuzz_logs/$reader.time" \
    nice -n 19 "$build/tests/fuzz/fuzz_$reader" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
    -ignore_ooms=1 -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -artifact_prefix="$findings/" "$corpus" >"$log" 2>&1
  cpu=$(awk '{print $1 + $2}' "$build/fuzz_logs/$reader.time")
  # The fork-mode status lines start "#EXECUTIONS: cov: ..."; the last one has the total.
  runs=$(grep -oE '^#[0-9]+: cov' "$log" | tail -1 | tr -dc 0-9)
  echo "$reader cpu_seconds=$cpu executions=${runs:-0} findings=$(ls "$findings" | wc -l)" \
    "wall_seconds=$(($(date +%s) - start))" | tee -a "$build/fuzz_logs/summary.txt"
done
