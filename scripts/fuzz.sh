#!/usr/bin/env bash
# `make fuzz`: builds the libFuzzer programs of tests/fuzz with clang into build-fuzz/ (docs/hardening.md), replays
# every kept regression input, then fuzzes each target for FUZZ_SECONDS seconds starting from its committed seed
# corpus. Fails when any target crashes, leaks, hits undefined behaviour or lets an undocumented exception out.
# Usage: scripts/fuzz.sh [target...]   (default: all; FUZZ_SECONDS, default 60, per target)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${FUZZ_BUILD:-build-fuzz}"
SECONDS_PER_TARGET="${FUZZ_SECONDS:-60}"
JOBS="${JOBS:-$(nproc)}"
source scripts/sanitizer-env.sh
source scripts/ccache-env.sh

ALL_TARGETS=(scene object urdf urdf_object dsgd_model cornell jacquard predictions exec_reply camera)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL_TARGETS[@]}")

# The project's libraries are instrumented (coverage, ASan, UBSan); Debian's are not. No tests, benches or torch.
CC=clang CXX=clang++ cmake -S . -B "$BUILD" "${GRASPBENCH_CMAKE_LAUNCHER[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DGRASPBENCH_FUZZ=ON -DGRASPBENCH_WITH_TORCH=OFF -DGRASPBENCH_BUILD_TESTS=OFF -DGRASPBENCH_BUILD_BENCH=OFF \
  > "$BUILD.configure.log" 2>&1 || { cat "$BUILD.configure.log"; exit 1; }
cmake --build "$BUILD" -j "$JOBS" --target $(printf '%s_fuzz ' "${TARGETS[@]}")

failed=()
summary=()
for t in "${TARGETS[@]}"; do
  program="$BUILD/fuzz/${t}_fuzz"
  work="$BUILD/fuzz-work/$t"
  mkdir -p "$work/corpus" "$work/artifacts"
  log="$work/fuzz.log"
  # Inputs that once crashed a parser: each must now be rejected cleanly (or parsed).
  regressions=(tests/fuzz/regressions/"$t"/*)
  if [ -e "${regressions[0]}" ]; then
    if ! "$program" -rss_limit_mb=4096 "${regressions[@]}" > "$work/regressions.log" 2>&1; then
      echo "fuzz: $t: a regression input fails again (log: $work/regressions.log)"
      tail -n 30 "$work/regressions.log"
      failed+=("$t (regression)")
      continue
    fi
  fi
  # New inputs go to the scratch corpus (first folder); the committed seeds are only read. The timeout is per
  # input and generous: with an empty decomposition cache a scene seed computes HACD for every concave object.
  if "$program" "$work/corpus" "tests/fuzz/corpus/$t" -max_total_time="$SECONDS_PER_TARGET" -timeout=300 \
       -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="$work/artifacts/" > "$log" 2>&1; then
    status=ok
  else
    status=FAILED
    failed+=("$t")
    echo "fuzz: $t: found a failure (input saved in $work/artifacts/, log $log):"
    grep -m 20 -E "ERROR|fuzz:|SUMMARY|runtime error|Test unit written" "$log" || tail -n 30 "$log"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<< "$last")
  summary+=("$(printf '%-12s %-7s %10s execs  cov %6s  ft %6s  corpus %5s  %ss' "$t" "$status" "${execs:-?}" \
                 "${cov:-?}" "${ft:-?}" "${corp:-?}" "$SECONDS_PER_TARGET")")
done

echo "fuzz summary (FUZZ_SECONDS=$SECONDS_PER_TARGET):"
printf '  %s\n' "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: failures in: ${failed[*]}"
  exit 1
fi
