#!/usr/bin/env bash
# Fuzzes the MIDI reader with libFuzzer (clang, AddressSanitizer and
# UndefinedBehaviorSanitizer) for a bounded time and prints what it found.
#   bash tools/fuzz_midi.sh [SECONDS]      (default 60)
# Builds in <build>/fuzz_midi (MIDIMOTION_BUILD_DIR or ./build), seeds the
# corpus there from generated files (and ../shared/data/midi when present).
# Crashing inputs are kept as <build>/fuzz_midi/crash-*; exit status 1 then.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${MIDIMOTION_BUILD_DIR:-$repo/build}/fuzz_midi"
bash "$repo/tools/setup.sh" clang libclang-rt-14-dev
cxx="$(command -v clang++ || command -v clang++-14)"
mkdir -p "$build/corpus"

flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
       -fno-sanitize-recover=undefined -I"$repo/native/include" -I/usr/include/eigen3)
sources=("$repo/cpp_tests/fuzz/fuzz_smf.cpp" "$repo"/native/src/io/smf_*.cpp "$repo/native/src/core/error.cpp"
         "$repo/native/src/core/types.cpp" "$repo/native/src/core/file_io.cpp")
if [ ! -x "$build/fuzz_smf" ] || [ -n "$(find "${sources[@]}" "$repo/native/include/midimotion/io/smf.h" -newer "$build/fuzz_smf" 2>/dev/null)" ]; then
  echo "fuzz_midi: building $build/fuzz_smf"
  "$cxx" "${flags[@]}" "${sources[@]}" -o "$build/fuzz_smf"
fi

# Seeds: small files made here (every message kind, both divisions, RMID).
/usr/bin/python3 - "$build/corpus" <<'PY'
import os, struct, sys
out = sys.argv[1]
def track(ev): return b"MTrk" + struct.pack(">I", len(ev)) + ev
def smf(fmt, div, *tracks): return b"MThd" + struct.pack(">IHHH", 6, fmt, len(tracks), div) + b"".join(map(track, tracks))
eot = b"\x00\xff\x2f\x00"
notes = b"\x00\x90\x3c\x64\x00\x40\x50\x60\x3c\x00\x00\x40\x00"
rich = (b"\x00\xff\x03\x02ab\x00\xff\x51\x03\x07\xa1\x20\x00\xff\x58\x04\x03\x02\x18\x08\x00\xff\x59\x02\xfd\x01"
        b"\x00\xc0\x05\x00\xb0\x40\x7f\x00\xe0\x00\x40\x00\xd0\x10\x00\xa0\x3c\x20\x00\xf0\x02\x7e\xf7"
        b"\x00\xf7\x01\xf8\x00\x90\x3c\x64\x10\x90\x3c\x50\x20\x80\x3c\x00\x00\x3c\x00\x00\xf1\x01")
seeds = {
    "type0": smf(0, 96, notes + eot),
    "type1": smf(1, 480, b"\x00\xff\x51\x03\x0f\x42\x40" + eot, rich + eot),
    "type2": smf(2, 96, notes + eot, notes),
    "smpte": smf(0, 0xE364, notes + eot),
    "overlap": smf(0, 100, b"\x00\x90\x3c\x64\x0a\x90\x3c\x32\x0a\x80\x3c\x00\x0a\x80\x3c\x00" + eot),
    "junk": smf(1, 96, notes + eot)[:14] + b"Junk\x00\x00\x00\x02xy" + track(notes + eot) + b"\x01\x02",
}
seeds["rmid"] = b"RIFF" + struct.pack("<I", len(seeds["type0"]) + 12) + b"RMIDdata" + struct.pack("<I", len(seeds["type0"])) + seeds["type0"]
for name, data in seeds.items():
    with open(os.path.join(out, "seed_" + name + ".mid"), "wb") as f:
        f.write(data)
PY
shared="$repo/../shared/data/midi"
if [ -d "$shared" ]; then
  find "$shared" -maxdepth 1 -type f \( -name '*.mid' -o -name '*.midi' -o -name '*.rmi' -o -name '*.kar' \) \
    -size -64k -exec cp -f {} "$build/corpus/" \;
fi

echo "fuzz_midi: running for $seconds s on $(ls "$build/corpus" | wc -l) corpus files"
cd "$build"
status=0
"$build/fuzz_smf" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 corpus >"$build/fuzz.log" 2>&1 || status=$?
grep -E "^#[0-9]+.*(DONE|pulse)|stat::|Done [0-9]+ runs" "$build/fuzz.log" | tail -12
crashes=$(ls "$build" | grep -cE '^(crash|leak|timeout|oom)-' || true)
echo "fuzz_midi: exit status $status, $crashes crashing input(s) in $build"
if [ "$status" -ne 0 ] || [ "$crashes" -ne 0 ]; then
  grep -E "ERROR|SUMMARY|runtime error" "$build/fuzz.log" | head -20
  exit 1
fi
