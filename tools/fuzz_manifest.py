"""A coverage-guided mutation fuzzer for the example-set manifest reader
(midimotion/examples.py is Python, so libFuzzer does not apply; tools/fuzz.sh
runs this for the target 'manifest').

    python3 tools/fuzz_manifest.py SECONDS CORPUS_DIR

Each input is a mutated manifest (bytes, or a JSON leaf replaced by an
awkward value). The promises checked: ExampleSet.load returns a set or raises
MidiMotionError, nothing else; a loaded set's to_dict reads back (from_dict)
to the same dict. Inputs that reach new lines of examples.py join the corpus.
A broken promise is written as crash-<n>.json beside the corpus, with the
traceback, and the exit status is 1. Prints executions, lines covered and
findings.
"""

import json
import os
import random
import shutil
import sys
import tempfile
import time
import traceback

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("MIDIMOTION_MAIN_BUILD") or os.path.join(REPO, "build")
sys.path.insert(0, os.path.join(BUILD, "python"))

from midimotion import MidiMotionError  # noqa: E402
from midimotion import examples  # noqa: E402

AWKWARD = [None, True, False, 0, -1, 1, 2 ** 63, -2 ** 63, 2 ** 64, 1e308, -1e308, 1e-320, float("nan"),
           float("inf"), "", "x" * 300, "../../../etc/passwd", "\u0000", "a/b\\c", [], {}, [1, 2], {"a": 1},
           "1e999", 0.5, 1.5e9, -0.0]
TOKENS = [b"1e999", b"-1", b"null", b"[]", b"{}", b'"', b"NaN", b"Infinity", b"1e308", b"0", b",", b":", b"\\u0000",
          b"\xff", b"\xc3", b"[" * 50, b"]" * 50, b"true"]


def mutate_bytes(data, rng):
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(5)
        at = rng.randrange(len(b) + 1)
        if op == 0 and b:
            b[min(at, len(b) - 1)] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[at:at] = rng.choice(TOKENS)
        elif op == 2 and b:
            del b[at:at + rng.randint(1, 16)]
        elif op == 3 and b:
            n = rng.randint(1, 32)
            b[at:at] = b[at:at + n]
        else:
            b[at:at] = bytes([rng.randrange(256)])
    return bytes(b)


def leaves(node, path=()):
    if isinstance(node, dict):
        yield path, node
        for k, v in node.items():
            yield from leaves(v, path + (k,))
    elif isinstance(node, list):
        yield path, node
        for i, v in enumerate(node):
            yield from leaves(v, path + (i,))
    else:
        yield path, node


def mutate_json(data, rng):
    try:
        doc = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        return mutate_bytes(data, rng)
    spots = list(leaves(doc))
    path, _ = rng.choice(spots)
    value = rng.choice(AWKWARD)
    if not path:
        doc = value
    else:
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        if rng.random() < 0.2 and isinstance(parent, dict):
            del parent[path[-1]]
        elif rng.random() < 0.2 and isinstance(parent, list):
            parent.append(parent[path[-1]])
        else:
            parent[path[-1]] = value
    return json.dumps(doc, allow_nan=True).encode("utf-8")


class Coverage:
    """Lines of examples.py executed by one call (sys.settrace)."""

    def __init__(self):
        self.target = os.path.abspath(examples.__file__)
        self.lines = set()

    def _trace(self, frame, event, arg):
        if frame.f_code.co_filename != self.target:
            return None
        if event == "line":
            self.lines.add(frame.f_lineno)
        return self._trace

    def run(self, call):
        self.lines = set()
        sys.settrace(self._trace)
        try:
            return call()
        finally:
            sys.settrace(None)


def one(path, base_dir, data, check_files):
    with open(path, "wb") as f:
        f.write(data)
    try:
        s = examples.ExampleSet.load(path, check_files=check_files)
    except MidiMotionError:
        return
    d = s.to_dict(base_dir)
    again = examples.ExampleSet.from_dict(json.loads(json.dumps(d)), base_dir=base_dir, source=path).to_dict(base_dir)
    if json.dumps(again, sort_keys=True) != json.dumps(d, sort_keys=True):
        raise AssertionError("to_dict -> from_dict -> to_dict changed the set")


def main():
    seconds = float(sys.argv[1])
    corpus_dir = sys.argv[2]
    out_dir = os.path.dirname(os.path.abspath(corpus_dir))
    corpus = [open(os.path.join(corpus_dir, n), "rb").read() for n in sorted(os.listdir(corpus_dir))]
    if not corpus:
        raise SystemExit("fuzz_manifest: the corpus %s is empty" % corpus_dir)
    work = tempfile.mkdtemp(prefix="mm-fuzz-manifest-")
    try:
        # The manifest sits beside copies of the bundled songs and takes, so
        # check_files finds what a valid manifest names.
        for sub in ("songs", "takes"):
            shutil.copytree(os.path.join(REPO, "examples", "synthetic", sub), os.path.join(work, sub))
        path = os.path.join(work, "examples.json")
        rng = random.Random(int(os.environ.get("FUZZ_SEED", "1")))
        cov, seen, execs, findings = Coverage(), set(), 0, 0
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            base = rng.choice(corpus)
            data = mutate_json(base, rng) if rng.random() < 0.6 else mutate_bytes(base, rng)
            check_files = rng.random() < 0.1
            try:
                cov.run(lambda: one(path, work, data, check_files))
            except Exception:  # noqa: BLE001 (any other exception is the finding)
                findings += 1
                crash = os.path.join(out_dir, "crash-%d.json" % findings)
                with open(crash, "wb") as f:
                    f.write(data)
                with open(crash + ".txt", "w") as f:
                    f.write(traceback.format_exc())
                print("fuzz_manifest: finding %s:\n%s" % (crash, traceback.format_exc().strip().splitlines()[-1]))
            execs += 1
            if not cov.lines <= seen:
                seen |= cov.lines
                corpus.append(data)
                with open(os.path.join(corpus_dir, "cov-%06d.json" % execs), "wb") as f:
                    f.write(data)
        print("fuzz_manifest: %d executions in %.0f s (%.0f/s), %d lines of examples.py covered, corpus %d, "
              "%d findings" % (execs, seconds, execs / max(seconds, 1e-9), len(seen), len(corpus), findings))
        return 1 if findings else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
