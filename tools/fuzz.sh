#!/usr/bin/env bash
# Fuzzes Camber's input readers with libFuzzer (clang from Debian), AddressSanitizer,
# UndefinedBehaviorSanitizer and -fsanitize=float-cast-overflow.
#   bash tools/fuzz.sh [SECONDS] [TARGET...]      (default: 60 s each; model maneuver tir project cli)
# Builds into build-fuzz/, seeds each corpus from the bundled models, maneuvers, projects and
# .tir files, runs each target for SECONDS and keeps what it finds in build-fuzz/findings/TARGET/
# (crash-*, leak-*, timeout-*: reproduce with build-fuzz/tests/fuzz/fuzz_TARGET FILE).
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
  -DCAMBER_BUILD_GUI=OFF -DCAMBER_BUILD_TESTS=OFF -DCAMBER_BUILD_BENCH=OFF > build-fuzz-configure.log 2>&1 \
  || { cat build-fuzz-configure.log; exit 2; }
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

status=0
for t in "${targets[@]}"; do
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
    status=1
  fi
  if ls "$findings"/* > /dev/null 2>&1; then
    echo "fuzz.sh: $t FOUND: $(ls "$findings")"
    status=1
  fi
done
exit $status
