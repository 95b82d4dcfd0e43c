"""``midimotion generate MODEL.json SONG.mid --track N -o TAKE.csv``: dance to new music.

Generates hand motion for one MIDI track with a trained model (SPEC 5) and
writes it in the CSV take format (so it can be fed back as an example or
compared with a recorded take); ``--bvh`` also writes the arms solved by the
IK on a small skeleton. The report (peaks kept and trimmed, clamps, targets
out of reach) goes to stdout, ``--json`` for machine-readable output.
With ``--variations K`` (at most MAX_VARIATIONS) the seeds seed .. seed+K-1
are generated and the outputs are named ``TAKE-seedS.csv`` (and
``OUT-seedS.bvh``); each variation is written as soon as it is made, so
memory holds one at a time.
"""

import json
import os
import time

MAX_VARIATIONS = 1000  # [D] files one command may write; more is a loop over seeds


def register(subparsers):
    parser = subparsers.add_parser("generate", help="generate hand motion for a MIDI track",
                                   description="Generate hand motion for a MIDI track with a trained model (SPEC 5).")
    parser.add_argument("model", metavar="MODEL.json")
    parser.add_argument("song", metavar="SONG.mid")
    parser.add_argument("--track", type=int, default=-1,
                        help="track index as `midimotion midi` lists it (default: the first with notes)")
    parser.add_argument("--speed", default="fast", choices=("fast", "medium", "slow", "very_slow"),
                        help="how many of the predicted peaks are kept (default fast: as many as the "
                             "performer's own speed and acceleration allow)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--fps", type=float, default=60.0)
    parser.add_argument("--duration", type=float, default=None, metavar="S",
                        help="length in seconds (default: the track's)")
    parser.add_argument("--wrist-exaggeration", type=float, default=None, metavar="C",
                        help="C in phi_z = C v_x for the BVH's hands")
    parser.add_argument("--variations", type=int, default=1, metavar="K",
                        help="seeds seed .. seed+K-1, one file each (1..%d)" % MAX_VARIATIONS)
    parser.add_argument("-o", "--output", required=True, metavar="TAKE.csv")
    parser.add_argument("--bvh", default=None, metavar="OUT.bvh", help="also write the solved arms as BVH")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.set_defaults(func=run)


def _with_seed(path, seed, many):
    if not many or path is None:
        return path
    root, ext = os.path.splitext(path)
    return "%s-seed%d%s" % (root, seed, ext)


class _OnRig:
    """A variation generated onto the BVH writer's skeleton, and that skeleton."""

    def __init__(self, rig, generated):
        self.rig = rig
        self.generated = generated


def _variations(model, track, params, args):
    """(GenerationResult, _OnRig or None) per seed, one at a time. With
    --bvh the motion is generated onto the BVH skeleton of the model's arm
    lengths in one native call (what the add-on's Generate makes on a rig);
    without it, the motion alone."""
    from .. import _core, generation

    if not args.bvh:
        for result in generation.iter_variations(model, track.notes, track.program, params, count=args.variations,
                                                 duration_s=args.duration):
            yield result, None
        return
    rig = _core.generate.RigAtRest.bvh_arms((model.left.arm_length, model.right.arm_length))
    for result, generated in generation.on_rig(model, track.notes, rig, track.program, params,
                                               count=args.variations, duration_s=args.duration):
        yield result, _OnRig(rig, generated)


def run(args):
    from .. import _core, generation

    if not 1 <= args.variations <= MAX_VARIATIONS:
        raise ValueError("--variations %d is outside 1..%d" % (args.variations, MAX_VARIATIONS))
    _core.check_frame_rate(args.fps, "--fps")
    if args.duration is not None:
        _core.check_duration(args.duration, "--duration")
    model = _core.learn.load_model(args.model)
    song = _core.io.read_midi(args.song)
    index, track = generation.song_track(song, args.track, args.song)
    params = _core.GenerateParams()
    params.fps = args.fps
    params.speed = _core.speed_index(args.speed)
    params.seed = args.seed
    if args.wrist_exaggeration is not None:
        params.wrist_exaggeration = args.wrist_exaggeration
    params.validate()
    t0 = time.perf_counter()
    many = args.variations > 1
    reports = []
    for k, (result, variation) in enumerate(_variations(model, track, params, args)):
        seed = args.seed + k
        csv_path = _with_seed(args.output, seed, many)
        metadata = {"generator": "midimotion generate", "model": os.path.basename(args.model),
                    "song": os.path.basename(args.song), "track": str(index), "speed": args.speed,
                    "seed": str(seed)}
        _core.io.write_take_csv(csv_path, result.take, metadata)
        report = dict(result.report)
        report.update(track=index, output=csv_path)
        if args.bvh:
            bvh_path = _with_seed(args.bvh, seed, many)
            _core.generate.write_arms_bvh(bvh_path, variation.rig, variation.generated, params.fps)
            report["unreachable"] = int(sum(variation.generated.solution[s]["unreachable"] for s in ("left", "right")))
            report["bvh"] = bvh_path
        report["peak_times_s"] = {s: [round(float(t), 6) for t in result.peak_times_s[s]] for s in ("left", "right")}
        reports.append(report)
        del result, variation
    seconds = time.perf_counter() - t0
    if args.json:
        print(json.dumps({"seconds": seconds, "variations": reports}, indent=2, sort_keys=True))
        return 0
    for r in reports:
        print("track %d, %s, seed %d: %d frames at %g fps (%.2f s)" % (
            r["track"], r["speed"], r["seed"], r["frames"], r["fps"], r["duration_s"]))
        for side in ("left", "right"):
            h = r[side]
            state = "" if r["trained"][side] else "  (hand not trained: rests at its centre)"
            print("  %-5s %3d peaks kept of %3d candidates (%d trimmed), %d clamps, minima %d/%d/%d%s" % (
                side, h["peaks"], h["candidates"], h["trimmed"], h["clamps"], h["minima_first"],
                h["minima_second"], h["minima_centre"], state))
        if "bvh" in r:
            print("  wrote %s (%d targets out of reach)" % (r["bvh"], r["unreachable"]))
        print("  wrote %s" % r["output"])
    print("generated in %.1f ms" % (seconds * 1e3))
    return 0
