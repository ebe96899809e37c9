#!/usr/bin/env bash
# Runs every libFuzzer target of a RAYMCL_FUZZ build for a bounded time (`make fuzz`).
# Usage: tests/fuzz/run.sh BUILD_DIR SECONDS [TARGET...]
# FUZZ_RUNS=N in the environment also ends each target after N executions (whichever comes
# first; `make fuzz FUZZ_SECONDS=3600 FUZZ_RUNS=1000000` for the issue's million per target).
# Each target starts from the committed seeds (tests/fuzz/corpus/<target>) plus what earlier runs
# found (BUILD_DIR/fuzz-corpus/<target>, not committed), runs -max_total_time=SECONDS, and
# reports executions, coverage (cov: edges, ft: features) and corpus size. A crash leaves its
# input in BUILD_DIR/fuzz-artifacts/<target>/; copy it to tests/fuzz/regression/<target>/ so that
# ctest (fuzz_corpus_<target>) replays it from then on, and fix the bug. Exit 1 on any crash.
set -uo pipefail
BUILD_DIR=${1:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}
SECONDS_EACH=${2:?usage: run.sh BUILD_DIR SECONDS [TARGET...]}
shift 2
HERE="$(cd "$(dirname "$0")" && pwd)"
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  TARGETS=(kinect_frame openni_images fovis_update init bus_pipeline mesh config client_command)
fi
declare -A MAX_LEN=([kinect_frame]=16384 [openni_images]=16384 [fovis_update]=4096 [init]=512
                    [bus_pipeline]=32768 [mesh]=8192 [config]=4096 [client_command]=4096)
# halt_on_error: the first report ends the run; leaks are bugs too.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
# Third-party leaks only (assimp), each documented in the file.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$HERE/../lsan_suppressions.txt:print_suppressions=0}"
# assimp leaks on many malformed files (tests/lsan_suppressions.txt); with leak detection on,
# libFuzzer runs a full LeakSanitizer scan after every such input (~150 execs/s instead of
# thousands), so the mesh target runs without it. raymcl's own loader is RAII-only.
declare -A EXTRA=([mesh]="-detect_leaks=0")
failed=0
summary=()
for t in "${TARGETS[@]}"; do
  bin="$BUILD_DIR/bin/fuzz_$t"
  if [ ! -x "$bin" ]; then echo "fuzz: $bin not built (configure with -DRAYMCL_FUZZ=ON)"; exit 2; fi
  work="$BUILD_DIR/fuzz-corpus/$t"
  art="$BUILD_DIR/fuzz-artifacts/$t"
  log="$BUILD_DIR/fuzz-logs/$t.log"
  mkdir -p "$work" "$art" "$(dirname "$log")"
  seeds=("$HERE/corpus/$t")
  [ -d "$HERE/regression/$t" ] && seeds+=("$HERE/regression/$t")
  if [ "$t" = config ]; then
    # The bundled maps' configs seed the config target as they are (every documented key).
    maps_seeds="$BUILD_DIR/fuzz-seeds/config-maps"
    mkdir -p "$maps_seeds"
    for f in "$HERE"/../../maps/*/raymcl.yaml; do
      cp "$f" "$maps_seeds/$(basename "$(dirname "$f")").yaml"
    done
    seeds+=("$maps_seeds")
  fi
  echo "fuzz: $t for ${SECONDS_EACH}s (log $log)"
  "$bin" "$work" "${seeds[@]}" -max_total_time="$SECONDS_EACH" -max_len="${MAX_LEN[$t]:-4096}" \
    ${FUZZ_RUNS:+-runs="$FUZZ_RUNS"} ${EXTRA[$t]:-} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art/" >"$log" 2>&1
  rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*')
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*')
  corp=$(echo "$last" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*')
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  status=ok
  if [ $rc -ne 0 ]; then
    status="CRASH (rc $rc): $(ls "$art" | head -3 | tr '\n' ' ')"
    failed=1
    grep -E 'ERROR|SUMMARY|violated|runtime error' "$log" | head -5
  fi
  summary+=("$(printf '%-14s execs %10s  exec/s %7s  cov %5s  ft %6s  corpus %5s  %s' \
    "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$status")")
done
echo "fuzz summary (${SECONDS_EACH}s each):"
printf '  %s\n' "${summary[@]}"
exit $failed
