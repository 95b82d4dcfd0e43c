#!/usr/bin/env bash
# The C++ suites (CTest), the package and command-line tests (pytest) and
# the Blender tests in Debian's Blender (whose Python is /usr/bin/python3's)
# against a build with AddressSanitizer and UndefinedBehaviorSanitizer.
#   bash tools/sanitize.sh            (everything)
#   bash tools/sanitize.sh REGEX      (only CTest tests, pytest and Blender test names matching REGEX)
# Builds in <build>/sanitize (MIDIMOTION_BUILD_DIR or ./build) with GCC and
# SANITIZE_JOBS jobs (default 1). Any sanitizer report fails its test (UBSan
# does not recover). Python is not instrumented: the tests preload the
# sanitizer runtimes and do not report Python's own leaks (detect_leaks=0);
# the C++ suites do report leaks. Blender is not instrumented either: it
# runs with the runtimes preloaded and the instrumented add-on installed
# (without Debian's Blender that suite is skipped, saying so). Exit status
# non-zero when a suite failed.
set -uo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${MIDIMOTION_BUILD_DIR:-$repo/build}/sanitize"
filter="${1:-}"
jobs="${SANITIZE_JOBS:-1}"
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
bash "$repo/tools/setup.sh" >/dev/null || exit 1
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$repo" -B "$build" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Sanitize \
  "-DCMAKE_CXX_FLAGS=-O1 -g -fno-omit-frame-pointer $san" "-DCMAKE_EXE_LINKER_FLAGS=$san" \
  "-DCMAKE_SHARED_LINKER_FLAGS=$san" "-DCMAKE_MODULE_LINKER_FLAGS=$san" -DMIDIMOTION_PYTHON=/usr/bin/python3 \
  -DMIDIMOTION_BUILD_BENCH=OFF -DMIDIMOTION_CHECK_BLENDER=OFF >"$build.configure.log" 2>&1 \
  || { cat "$build.configure.log" >&2; exit 1; }
rm -f "$build.configure.log"
cmake --build "$build" -j "$jobs" >"$build/build.log" 2>&1 || { tail -40 "$build/build.log" >&2; exit 1; }

status=0
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
echo "=== C++ tests (CTest, ASan+UBSan) ==="
ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" \
  ctest --test-dir "$build" --output-on-failure -j "$jobs" ${filter:+-R "$filter"} || status=1

echo "=== Python package and command-line tests (ASan+UBSan core) ==="
preload="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)"
# The fuzz smoke runs build their own sanitized harnesses; they are not rerun here.
LD_PRELOAD="$preload" ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" MIDIMOTION_BUILD_DIR="$build" \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider "$repo/python_tests" -k "not fuzz_harness${filter:+ and $filter}" \
  || status=1

echo "=== Blender tests in Debian's Blender (ASan+UBSan core) ==="
if command -v blender >/dev/null; then
  profile="$(mktemp -d)"
  LD_PRELOAD="$preload" ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" MIDIMOTION_BUILD_DIR="$build" \
    BLENDER_USER_CONFIG="$profile/config" BLENDER_USER_SCRIPTS="$profile/scripts" \
    BLENDER_USER_DATAFILES="$profile/datafiles" \
    blender -b --factory-startup --python-exit-code 1 --python "$repo/blender_tests/run.py" -- -q \
    ${filter:+-k "$filter"} || status=1
  rm -rf "$profile"
else
  echo "SKIPPED: no blender on PATH (tools/setup.sh installs Debian's)"
fi

if [ "$status" -ne 0 ]; then echo "sanitize: some tests FAILED" >&2; else echo "sanitize: all suites passed"; fi
exit "$status"
