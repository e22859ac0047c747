#!/usr/bin/env bash
# Fuzzes Camber's input readers with libFuzzer (clang from Debian), AddressSanitizer,
# UndefinedBehaviorSanitizer and -fsanitize=float-cast-overflow.
#   bash tools/fuzz.sh [SECONDS] [TARGET...]      (default: 60 s each; model maneuver tir project cli)
# Builds into build-fuzz/ (line tables only for the sanitizers' stack traces: full debug info of the
# AD units was minutes of the CI run), seeds each corpus from the bundled models, maneuvers, projects and
# .tir files, runs each target for SECONDS and keeps what it finds in build-fuzz/findings/TARGET/
# (crash-*, leak-*, timeout-*, slow-unit-*: reproduce with build-fuzz/tests/fuzz/fuzz_TARGET FILE;
# slow units and timeouts that finish in time when re-run alone go to build-fuzz/stalls/TARGET/).
# Exit status 1 when any target found something. FUZZ_TIMEOUT (default 10 s) is the time one input may take
# (raise it for long runs on a loaded machine, where a starved process can exceed it).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(model maneuver tir project cli)

# clang and its libFuzzer runtime, installed like tools/bootstrap.sh installs the rest.
. tools/apt_missing.sh
apt_install_missing clang libclang-rt-14-dev
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAMBER_FUZZ=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
  -DCAMBER_BUILD_GUI=OFF -DCAMBER_BUILD_TESTS=OFF -DCAMBER_BUILD_BENCH=OFF > build-fuzz-configure.log 2>&1 \
  || { cat build-fuzz-configure.log; exit 2; }
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

# One target: its corpus, its run, the re-runs of its slow units; exit status 1 on a finding.
fuzz_target() {
  local t=$1 failed=0
  corpus=build-fuzz/corpus/$t findings=build-fuzz/findings/$t
  mkdir -p "$corpus" "$findings"
  case $t in
    model) cp models/benchmarks/*.json models/coach/*.json models/examples/*.json "$corpus"/ ;;
    maneuver) cp models/maneuvers/*.json "$corpus"/ ;;
    tir) cp assets/tires/*.tir "$corpus"/ ;;
    project) cp models/projects/*.json "$corpus"/ ;;
    cli) # one seed per line of tests/fuzz/cli-seeds.txt, its arguments one per line
      n=0
      while IFS= read -r line; do
        n=$((n + 1)); tr ' ' '\n' <<< "$line" > "$corpus/seed-$n.txt"
      done < tests/fuzz/cli-seeds.txt ;;
  esac
  echo "fuzz.sh: $t for $seconds s"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    build-fuzz/tests/fuzz/fuzz_"$t" -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$findings"/ "$corpus" 2>&1 | tee build-fuzz/fuzz-"$t".log | \
      grep -E "^Done [0-9]+ runs|stat::number_of_executed_units|ERROR|SUMMARY" || true
  if ! grep -qE "^Done [0-9]+ runs" build-fuzz/fuzz-"$t".log; then
    echo "fuzz.sh: $t did not complete its run (see build-fuzz/fuzz-$t.log)"
    failed=1
  fi
  # A slow unit or a timeout is re-run alone, twice: one that then finishes within the time
  # limit both times was a stall of this shared machine (libFuzzer once reported an 18 s unit
  # that takes 0.4 s; its executions per second had fallen fourfold at that moment), not a slow
  # input. It is set aside in build-fuzz/stalls/TARGET/ with a note; one that is slow again stays.
  limit=${FUZZ_TIMEOUT:-10}
  for f in "$findings"/slow-unit-* "$findings"/timeout-*; do
    [ -e "$f" ] || continue
    stalled=1
    for rep in 1 2; do
      start=$(date +%s%N)
      ok=0
      build-fuzz/tests/fuzz/fuzz_"$t" -timeout="$limit" -rss_limit_mb=2048 "$f" > /dev/null 2>&1 || ok=1
      took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
      if [ "$ok" -ne 0 ] || [ "$took_ms" -ge $((limit * 1000)) ]; then stalled=0; fi
      echo "fuzz.sh: $t: $(basename "$f") re-run $rep alone: ${took_ms} ms (exit $ok)"
    done
    if [ "$stalled" -eq 1 ]; then
      mkdir -p build-fuzz/stalls/"$t"
      mv "$f" build-fuzz/stalls/"$t"/
      echo "fuzz.sh: $t: $(basename "$f") finishes within ${limit} s alone: a stall of the machine, set aside in build-fuzz/stalls/$t/"
    fi
  done
  if ls "$findings"/* > /dev/null 2>&1; then
    echo "fuzz.sh: $t FOUND: $(ls "$findings")"
    failed=1
  fi
  return $failed
}

# The targets run side by side, one per processor (each libFuzzer run is single-threaded): on
# the 2-core CI machine the five minutes of fuzzing take three. Each target's report is printed
# whole when it ends.
status=0
running=()
finish() {  # waits for the oldest running target and prints its report
  local pid=${running[0]%%:*} t=${running[0]#*:}
  running=("${running[@]:1}")
  if ! wait "$pid"; then status=1; fi
  cat build-fuzz/fuzz-"$t".report
}
for t in "${targets[@]}"; do
  mkdir -p build-fuzz
  fuzz_target "$t" > build-fuzz/fuzz-"$t".report 2>&1 &
  running+=("$!:$t")
  if [ ${#running[@]} -ge "$(nproc)" ]; then finish; fi
done
while [ ${#running[@]} -gt 0 ]; do finish; done
exit $status
