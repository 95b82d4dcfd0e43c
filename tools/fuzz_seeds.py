"""Writes the seed corpus of one fuzz target (tools/fuzz.sh runs this).

    python3 tools/fuzz_seeds.py TARGET DIR

Seeds come from small files made here, the bundled examples and
../shared/data when it is beside the checkout (large files cut to a few
frames so that each execution stays fast). Seeds that need the core (model
files, raw recordings, tracker bytes) are made with the main build's
package when it exists (MIDIMOTION_BUILD_DIR or ./build); without it those
targets start from the small seeds alone. Nothing here is committed.
"""

import glob
import json
import os
import re
import struct
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("MIDIMOTION_SHARED_DATA") or os.path.join(os.path.dirname(REPO), "shared", "data")
EXAMPLES = os.path.join(REPO, "examples", "synthetic")
CSV_HEADER = "time,left_x,left_y,left_z,right_x,right_y,right_z\n"


def core():
    """The main build's compiled core, or None."""
    build = os.environ.get("MIDIMOTION_MAIN_BUILD") or os.path.join(REPO, "build")
    sys.path.insert(0, os.path.join(build, "python"))
    try:
        from midimotion import _core
        return _core
    except ImportError:
        return None


def shared(pattern):
    return sorted(glob.glob(os.path.join(SHARED, pattern))) if os.path.isdir(SHARED) else []


def head_lines(path, count):
    with open(path, "rb") as f:
        return b"".join(f.readlines()[:count])


def smf(fmt, div, *tracks):
    def track(ev):
        return b"MTrk" + struct.pack(">I", len(ev)) + ev
    return b"MThd" + struct.pack(">IHHH", 6, fmt, len(tracks), div) + b"".join(map(track, tracks))


def seeds_smf():
    eot = b"\x00\xff\x2f\x00"
    notes = b"\x00\x90\x3c\x64\x00\x40\x50\x60\x3c\x00\x00\x40\x00"
    rich = (b"\x00\xff\x03\x02ab\x00\xff\x51\x03\x07\xa1\x20\x00\xff\x58\x04\x03\x02\x18\x08\x00\xff\x59\x02\xfd\x01"
            b"\x00\xc0\x05\x00\xb0\x40\x7f\x00\xe0\x00\x40\x00\xd0\x10\x00\xa0\x3c\x20\x00\xf0\x02\x7e\xf7"
            b"\x00\xf7\x01\xf8\x00\x90\x3c\x64\x10\x90\x3c\x50\x20\x80\x3c\x00\x00\x3c\x00\x00\xf1\x01")
    out = {
        "type0.mid": smf(0, 96, notes + eot),
        "type1.mid": smf(1, 480, b"\x00\xff\x51\x03\x0f\x42\x40" + eot, rich + eot),
        "type2.mid": smf(2, 96, notes + eot, notes),
        "smpte.mid": smf(0, 0xE364, notes + eot),
        "overlap.mid": smf(0, 100, b"\x00\x90\x3c\x64\x0a\x90\x3c\x32\x0a\x80\x3c\x00\x0a\x80\x3c\x00" + eot),
        "junk.mid": smf(1, 96, notes + eot)[:14] + b"Junk\x00\x00\x00\x02xy" + smf(0, 96, notes + eot)[14:] + b"\x01",
    }
    out["rmid.rmi"] = (b"RIFF" + struct.pack("<I", len(out["type0.mid"]) + 12) + b"RMIDdata"
                       + struct.pack("<I", len(out["type0.mid"])) + out["type0.mid"])
    for path in shared("midi/*.mid") + shared("midi/*.midi") + shared("midi/*.rmi") + shared("midi/*.kar"):
        if os.path.getsize(path) <= 65536:
            out[os.path.basename(path)] = open(path, "rb").read()
    for path in glob.glob(os.path.join(EXAMPLES, "songs", "*.mid")):
        out[os.path.basename(path)] = open(path, "rb").read()
    return out


def cut_bvh(path, frames=3):
    """The hierarchy and the first frames of a BVH, with Frames: rewritten."""
    text = open(path, "rb").read().decode("latin-1")
    at = re.search(r"(?im)^\s*frame\s*time\s*:.*$", text)
    if not at:
        return text.encode("latin-1")
    head = re.sub(r"(?im)^(\s*frames\s*:\s*)\d+", lambda m: m.group(1) + str(frames), text[:at.end()])
    rows = [r for r in text[at.end():].splitlines() if r.strip()][:frames]
    return (head + "\n" + "\n".join(rows) + "\n").encode("latin-1")


def seeds_bvh():
    small = ("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
             "Xrotation Yrotation\n\tJOINT LeftArm\n\t{\n\t\tOFFSET 10 40 0\n\t\tCHANNELS 3 Zrotation Xrotation "
             "Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 20 0 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\n"
             "Frame Time: 0.0333333\n0 90 0 0 0 0 10 20 30\n1 91 0 5 0 0 15 25 35\n")
    out = {"small.bvh": small.encode(), "crlf.bvh": small.replace("\n", "\r\n").encode()}
    for path in shared("mocap/*.bvh"):
        out[os.path.basename(path)] = cut_bvh(path)
    return out


def seeds_asf():
    out = {}
    for path in shared("mocap/*.asf"):
        out[os.path.basename(path)] = open(path, "rb").read()
    out["tiny.asf"] = (b":version 1.10\n:name t\n:units\n  length 1.0\n  angle deg\n:root\n order TX TY TZ RX RY RZ\n"
                       b" axis XYZ\n position 0 0 0\n orientation 0 0 0\n:bonedata\n begin\n  id 1\n  name a\n"
                       b"  direction 1 0 0\n  length 2\n  axis 0 0 -90 XYZ\n  dof rx ry rz\n"
                       b"  limits (-60 90) (-90 90) (-inf inf)\n end\n:hierarchy\n begin\n  root a\n end\n")
    return out


def seeds_amc():
    # Against the harness's own skeleton (cpp_tests/fuzz/fuzz_amc.cpp).
    frame = ("{n}\nroot 0 1 2 10 20 30\nlhumerus 15 -25 40\nlradius 50\nrhumerus 1 2 3 1.1\nhead 0.1 0.2 0.3\n")
    out = {
        "deg.amc": (":FULLY-SPECIFIED\n:DEGREES\n" + "".join(frame.format(n=n) for n in (1, 2, 3))).encode(),
        "rad.amc": (":FULLY-SPECIFIED\n:RADIANS\n" + frame.format(n=1)).encode(),
        "gap.amc": (":FULLY-SPECIFIED\n" + frame.format(n=1) + frame.format(n=5)).encode(),
    }
    for path in shared("mocap/*.amc")[:1]:  # another skeleton's bones: the error paths
        out[os.path.basename(path)] = head_lines(path, 80)
    return out


def seeds_take_csv():
    out = {
        "regular.csv": ("# fps: 60\n# left_arm_length: 0.6\n" + CSV_HEADER +
                        "".join("%g,%g,0,0.1,-0.2,0,0.1\n" % (k / 60.0, k * 0.01) for k in range(5))).encode(),
        "irregular.csv": (CSV_HEADER + "0,0,0,0,0,0,0\n0.01,1,1,1,1,1,1\n0.035,2,2,2,2,2,2\n0.05,0,0,0,0,0,0\n").encode(),
    }
    for path in sorted(glob.glob(os.path.join(EXAMPLES, "takes", "*.csv")))[:3]:
        out[os.path.basename(path)] = head_lines(path, 40)
    return out


def seeds_model_json():
    out = {"format.json": b'{"format": "midimotion-model", "version": 1}'}
    c = core()
    if c is None:
        return out
    sys.path.insert(0, os.path.dirname(os.path.dirname(c.__file__)))
    from midimotion.examples import ExampleSet
    from midimotion.training import preset_params, train_example_set

    examples = ExampleSet.load(os.path.join(EXAMPLES, "examples.json"))
    small = dict(max_iterations=2, hidden_units=2)
    # The thesis's networks, and the default method's peak trees (a few small ones).
    for name, model in (("trained.json", train_example_set(examples, learn=c.LearnParams(**small))),
                        ("trees.json", train_example_set(examples, *preset_params(
                            "fidelity", learn=c.LearnParams(tree_rounds=3, tree_depth=2, **small))))):
        path = os.path.join(tempfile.gettempdir(), "midimotion-seed-" + name)
        model.save(path)
        out[name] = open(path, "rb").read()
        os.remove(path)
    return out


def raw_recordings():
    """{name: (RawRecording, file bytes)} of short fake takes, one per layout."""
    c = core()
    if c is None:
        return {}
    out = {}
    for layout in ("hydra", "isotrak2", "fastrak"):
        clock = c.capture.SimulatedClock(0.0)
        rec = c.capture.Recorder(c.capture.fake_device(layout=layout, rate_hz=30.0, duration_s=0.4, clock=clock))
        rec.start()
        rec.wait(10.0)
        rec.stop()
        raw = rec.raw_recording()
        path = os.path.join(tempfile.gettempdir(), "midimotion-seed-%s.mmraw" % layout)
        c.io.write_raw_recording(raw, path)
        out[layout] = (raw, open(path, "rb").read())
        os.remove(path)
    return out


def seeds_mmraw():
    return {layout + ".mmraw": data for layout, (_, data) in raw_recordings().items()}


def seeds_decoder(layout):
    recs = raw_recordings()
    if layout not in recs:
        return {"zero": b"\x00" * 64}
    raw = recs[layout][0]
    kinds = raw.chunk_kinds()
    data = b"".join(raw.chunk_bytes(i) for i in range(raw.chunk_count) if kinds[i] == 0)
    # The harness reads its first byte as the piece size (serial) and is fed
    # whole reports (Hydra).
    return {"stream": b"\x07" + data[:4096]}


def seeds_midi_input():
    """Byte streams as a keyboard sends them (the first byte is the harness's
    piece size): notes with and without running status, a timing clock
    inside a message, a sysex, a song position, a pitch bend, a program
    change and stray data bytes."""
    notes = bytes([0x90, 60, 100, 64, 90, 0x80, 60, 0, 0x90, 64, 0])
    return {
        "notes": b"\x03" + notes,
        "realtime_inside": b"\x01" + bytes([0x90, 0xF8, 62, 0xFE, 80, 0xF8]),
        "sysex_and_common": b"\x05" + bytes([0xF0, 0x7E, 0x01, 0xF7, 0xF2, 0x10, 0x20, 0x91, 70, 70]),
        "bend_program_stray": b"\x02" + bytes([0x12, 0x34, 0xE0, 0x00, 0x40, 0xC5, 0x07, 0xD0, 0x33, 0x7F]),
    }


def seeds_manifest():
    out = {"examples.json": open(os.path.join(EXAMPLES, "examples.json"), "rb").read()}
    doc = json.loads(out["examples.json"])
    doc.pop("pieces", None)
    out["no_pieces.json"] = json.dumps(doc).encode()
    return out


TARGETS = {
    "smf": seeds_smf, "bvh": seeds_bvh, "asf": seeds_asf, "amc": seeds_amc, "take_csv": seeds_take_csv,
    "model_json": seeds_model_json, "mmraw": seeds_mmraw, "manifest": seeds_manifest,
    "decoder_hydra": lambda: seeds_decoder("hydra"), "decoder_isotrak2": lambda: seeds_decoder("isotrak2"),
    "decoder_fastrak": lambda: seeds_decoder("fastrak"), "midi_input": seeds_midi_input,
}


def main():
    target, folder = sys.argv[1], sys.argv[2]
    os.makedirs(folder, exist_ok=True)
    seeds = TARGETS[target]()
    for name, data in seeds.items():
        with open(os.path.join(folder, "seed_" + name), "wb") as f:
            f.write(data)
    print("%d seeds" % len(seeds))


if __name__ == "__main__":
    main()
