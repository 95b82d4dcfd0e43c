#!/usr/bin/env bash
# Fuzzes one reader for a bounded time and prints what it found.
#   bash tools/fuzz.sh TARGET SECONDS      (SECONDS default 60)
#   bash tools/fuzz.sh all SECONDS         (every target, SECONDS each)
#   bash tools/fuzz.sh list
# Targets: smf bvh asf amc take_csv model_json mmraw decoder_hydra
# decoder_isotrak2 decoder_fastrak midi_input (libFuzzer harnesses in cpp_tests/fuzz,
# clang with AddressSanitizer and UndefinedBehaviorSanitizer) and manifest
# (the Python example-set reader, tools/fuzz_manifest.py).
#
# Builds in <build>/fuzz (MIDIMOTION_BUILD_DIR or ./build) with FUZZ_JOBS
# jobs (default: every core) and runs one fuzzing process. The corpus of each
# target lives in <build>/fuzz/corpus/TARGET, seeded by tools/fuzz_seeds.py
# (small files made there, the bundled examples, ../shared/data when
# present); nothing is committed. Crashing inputs are kept as
# <build>/fuzz/TARGET/crash-* (exit status 1 then). The last line of each
# run says: target, executions, coverage, findings.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
main_build="${MIDIMOTION_BUILD_DIR:-$repo/build}"
build="$main_build/fuzz"
py=/usr/bin/python3
targets=(smf bvh asf amc take_csv model_json mmraw decoder_hydra decoder_isotrak2 decoder_fastrak midi_input manifest)
target="${1:-}"
seconds="${2:-60}"

if [ "$target" = list ]; then printf '%s\n' "${targets[@]}"; exit 0; fi
if [ "$target" = all ]; then
  status=0
  for t in "${targets[@]}"; do bash "$0" "$t" "$seconds" || status=1; done
  exit "$status"
fi
if [ -z "$target" ] || [[ ! " ${targets[*]} " =~ " $target " ]]; then
  echo "usage: bash tools/fuzz.sh TARGET SECONDS   (TARGET: ${targets[*]}, all, list)" >&2
  exit 2
fi

corpus="$build/corpus/$target"
out="$build/$target"
mkdir -p "$corpus" "$out"
MIDIMOTION_MAIN_BUILD="$main_build" "$py" "$repo/tools/fuzz_seeds.py" "$target" "$corpus" >/dev/null

if [ "$target" = manifest ]; then
  cd "$out"
  status=0
  MIDIMOTION_MAIN_BUILD="$main_build" "$py" "$repo/tools/fuzz_manifest.py" "$seconds" "$corpus" >"$out/fuzz.log" 2>&1 \
    || status=$?
  grep "finding " "$out/fuzz.log" | head -20 >&2 || true
  line=$(tail -1 "$out/fuzz.log")
  echo "fuzz: manifest: ${line#fuzz_manifest: }"
  exit "$status"
fi

bash "$repo/tools/setup.sh" clang libclang-rt-14-dev >/dev/null
cxx="$(command -v clang++ || command -v clang++-14 || true)"
if [ -z "$cxx" ]; then echo "fuzz: clang++ is not installed (tools/setup.sh clang)" >&2; exit 1; fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$repo" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Fuzz \
    "-DCMAKE_CXX_FLAGS=-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined" \
    -DMIDIMOTION_BUILD_FUZZERS=ON -DMIDIMOTION_BUILD_TESTS=OFF -DMIDIMOTION_BUILD_PYTHON=OFF \
    -DMIDIMOTION_BUILD_BENCH=OFF -DMIDIMOTION_WITH_HIDAPI=OFF -DMIDIMOTION_CHECK_BLENDER=OFF >"$build/configure.log" 2>&1 \
    || { cat "$build/configure.log" >&2; rm -f "$build/CMakeCache.txt"; exit 1; }
else  # a harness added since the last configure needs its rule
  cmake "$build" >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
fi
if [ -z "${FUZZ_NO_BUILD:-}" ]; then  # FUZZ_NO_BUILD=1: run the harness as last built
  cmake --build "$build" --target "fuzz_$target" -j "${FUZZ_JOBS:-$(nproc)}" >"$build/build.log" 2>&1 || { tail -40 "$build/build.log" >&2; exit 1; }
fi

cd "$out"
status=0
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" "$build/cpp_tests/fuzz/fuzz_$target" -max_total_time="$seconds" \
  -max_len=16384 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "$corpus" >"$out/fuzz.log" 2>&1 || status=$?
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/fuzz.log" | tail -1)
cov=$(grep -aoE 'cov: [0-9]+ ft: [0-9]+' "$out/fuzz.log" | tail -1 || true)
crashes=$(find "$out" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'leak-*' -o -maxdepth 1 -name 'timeout-*' \
          -o -maxdepth 1 -name 'oom-*' | wc -l)
if [ "$status" -ne 0 ] || [ "$crashes" -ne 0 ]; then
  grep -aE "ERROR|SUMMARY|runtime error|deadly signal" "$out/fuzz.log" | head -20 >&2
  echo "fuzz: $target: ${execs:-?} executions, ${cov:-no coverage line}, exit status $status, $crashes finding(s) in $out"
  exit 1
fi
echo "fuzz: $target: ${execs:-?} executions in $seconds s, ${cov:-no coverage line}, 0 findings"
