#!/usr/bin/env bash
# MIDI parse throughput: midimotion vs libsmf, portSMF (C/C++, same process)
# and python3-mido, measured in the same run on the same files.
#   bash bench/midi/run.sh [FILES...]
# Default files: every MIDI file in ../shared/data/midi that all readers
# accept, plus a generated 16-track, 200000-note file (written into the
# build folder, never committed). Prints a markdown table.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${MIDIMOTION_BUILD_DIR:-$repo/build}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMIDIMOTION_PYTHON=/usr/bin/python3 >/dev/null
fi
cmake --build "$build" --target bench_midi midimotion_python -j "$(nproc)" >/dev/null
exe="$(find "$build" -name bench_midi -type f -perm -u+x | head -1)"
out="$build/bench_midi"
mkdir -p "$out"
files=("$@")
if [ "${#files[@]}" -eq 0 ] && [ -d "$repo/../shared/data/midi" ]; then
  mapfile -t files < <(find "$repo/../shared/data/midi" -maxdepth 1 -type f \( -name '*.mid' -o -name '*.midi' \) | sort)
fi
"$exe" --min-seconds "${MIDIMOTION_BENCH_SECONDS:-0.3}" --generate "$out/large_16x12500.mid" "${files[@]}" \
  >"$out/native.tsv" 2>"$out/native.stderr"
PYTHONPATH="$build/python" /usr/bin/python3 - "$out/native.tsv" "$out/large_16x12500.mid" "${files[@]}" <<'PY'
import collections, io, os, sys, time
import mido
from midimotion._core import io as mio

tsv, large, files = sys.argv[1], sys.argv[2], sys.argv[3:]
paths = {os.path.basename(f): f for f in files}
paths[os.path.basename(large)] = large
rows = collections.defaultdict(dict)  # file -> reader -> (bytes, notes, seconds per parse)
peers = []
for line in open(tsv):
    if line.startswith("# peers:"):
        peers = line.split(":", 1)[1].split()
    fields = line.rstrip("\n").split("\t")
    if line.startswith("#") or len(fields) != 5:
        continue  # comments, and what peers print to stdout themselves
    name, reader, size, notes, s = fields
    rows[name][reader] = (int(size), int(notes), float(s))


def timed(fn, min_s=float(os.environ.get("MIDIMOTION_BENCH_SECONDS", "0.3"))):
    fn()
    n, t0 = 0, time.perf_counter()
    while True:
        fn()
        n += 1
        el = time.perf_counter() - t0
        if el >= min_s and n >= 2:
            return el / n


for name, readers in rows.items():
    data = open(paths[name], "rb").read()
    try:
        mido.MidiFile(file=io.BytesIO(data))
    except Exception:
        continue  # mido refuses it: the file is left out of the totals
    n = readers["midimotion"][1]
    readers["mido"] = (len(data), n, timed(lambda: mido.MidiFile(file=io.BytesIO(data))))
    readers["midimotion (Python)"] = (len(data), n, timed(lambda: mio.parse_midi(data)))

order = ["midimotion", "midimotion (Python)"] + peers + ["mido"]


def table(title, names):
    names = [n for n in names if all(r in rows[n] for r in order)]
    if not names:
        return
    total_b = sum(rows[n]["midimotion"][0] for n in names)
    total_notes = sum(rows[n]["midimotion"][1] for n in names)
    print("\n**%s**: %d file%s, %.1f KB, %d notes\n" % (title, len(names), "" if len(names) == 1 else "s",
                                                      total_b / 1e3, total_notes))
    print("| reader | MB/s | notes/s | midimotion is faster by |")
    print("|---|---:|---:|---:|")
    ours = sum(rows[n]["midimotion"][2] for n in names)
    for r in order:
        s = sum(rows[n][r][2] for n in names)
        ratio = "-" if r == "midimotion" else "%.1fx" % (s / ours)
        print("| %s | %.2f | %.3g | %s |" % (r, total_b / s / 1e6, total_notes / s, ratio))


large_name = os.path.basename(large)
table("Real files (every file of the shared test data that all readers accept)",
      sorted(n for n in rows if n != large_name))
table("Generated file (16 tracks, 200000 notes, 3000 tempo changes)", [large_name])
PY
