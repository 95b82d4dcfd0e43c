"""``midimotion train EXAMPLES.json -o MODEL.json``: train a model.

Reads the example set, extracts music features, analyses the motion and
trains the four models (SPEC 4: networks; the fidelity preset's peak
models are boosted trees, learn/trees.h), printing progress and a final
report per model (rows, iterations or rounds, error, why it stopped, time). Every parameter of
the music analysis, motion analysis and learning is an option named after
its field (``--window-s``, ``--peak-prominence``, ``--hidden-units`` ...),
generated from the parameter structs, so a new field needs no edit here.

``--preset`` picks the method (``fidelity``, the default; ``thesis``, the
thesis's method exactly; or ``causal``, fidelity on the music heard so far
only, for Live Dance; see ``midimotion.training.PRESETS``); options
given explicitly override the preset. After training, each piece is left
out in turn (``--no-held-out`` skips it) and the report says how closely
the motion the model generates for music it did not train on follows the
performer's takes of it.
"""

import time

GROUPS = (("music", "MusicParams", "music analysis (SPEC 3)"),
          ("motion", "MotionParams", "motion analysis (SPEC 2)"),
          ("learn", "LearnParams", "learning (SPEC 4)"))
ALIASES = {"hidden_units": ["--hidden"], "max_iterations": ["--iterations"]}
SET_BY_PRESET = {"preset"}  # LearnParams.preset records --preset; not an option of its own


def _option(field):
    return "--" + field.replace("_", "-")


def register(subparsers):
    from .. import _core

    parser = subparsers.add_parser("train", help="train a model on an example set",
                                   description="Train a model (SPEC 4) on an example set (JSON manifest).")
    parser.add_argument("manifest", metavar="EXAMPLES.json")
    parser.add_argument("-o", "--output", required=True, metavar="MODEL.json", help="the model file to write")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    from ..training import DEFAULT_PRESET, PRESETS
    parser.add_argument("--preset", choices=sorted(PRESETS), default=DEFAULT_PRESET,
                        help="method: fidelity (note-level cues, per-piece normalisation, weight decay; "
                             "the default), thesis (the thesis's method exactly) or causal (fidelity from "
                             "the music heard so far only: for Live Dance)")
    parser.add_argument("--no-held-out", dest="held_out", action="store_false",
                        help="skip the held-out check (retraining with each piece left out)")
    for group, cls_name, title in GROUPS:
        cls = getattr(_core, cls_name)
        defaults = cls().to_dict()
        g = parser.add_argument_group(title)
        for field in cls.fields():
            if field in SET_BY_PRESET:
                continue
            value = defaults[field]
            kind = type(value)
            names = [_option(field)] + ALIASES.get(field, [])
            if kind is bool:
                g.add_argument(*names, dest="%s.%s" % (group, field), type=lambda s: s.lower() in ("1", "true", "yes", "on"),
                               default=None, metavar="BOOL", help="default %s" % value)
            else:
                g.add_argument(*names, dest="%s.%s" % (group, field), type=kind, default=None,
                               metavar=kind.__name__.upper(), help="default %s" % value)
    parser.set_defaults(func=run)


def _collect(args, group, cls, p=None):
    p = cls() if p is None else p
    for field in cls.fields():
        if field in SET_BY_PRESET:
            continue
        value = getattr(args, "%s.%s" % (group, field))
        if value is not None:
            setattr(p, field, value)
    return p


def run(args):
    from .. import _core
    from ..examples import ExampleSet
    from ..training import held_out, held_out_lines, prepare, preset_params, report_lines, train_prepared

    t0 = time.perf_counter()
    base = dict(zip(("music", "motion", "learn"), preset_params(args.preset)))
    params = {group: _collect(args, group, getattr(_core, cls_name), base[group]) for group, cls_name, _ in GROUPS}
    example_set = ExampleSet.load(args.manifest)
    learn = params["learn"]
    if getattr(args, "learn.fps") is None:
        learn.fps = example_set.fps
    prepared = prepare(example_set, params["music"], params["motion"], learn)
    frames = sum(p.frames for p in prepared.pieces)
    if not args.quiet:
        print("%s: %d pieces, %d frames at %g fps; features and motion analysis %.2f s (window S = %d frames)"
              % (args.manifest, len(prepared.pieces), frames, learn.fps, prepared.seconds,
                 prepared.analysis.window_frames))
        for w in prepared.analysis.warnings:
            print("warning: %s" % w["text"])
    state = {"last": -1.0}

    def progress(step, total, error):
        now = time.perf_counter()
        if not args.quiet and (now - state["last"] >= 0.5 or step == total):
            state["last"] = now
            print("  iteration %d / %d  error %.6g" % (step, total, error), flush=True)
        return True

    model = train_prepared(prepared, progress)
    model.save(args.output)
    for line in report_lines(model, time.perf_counter() - t0):
        print(line)
    print("wrote %s (preset %s)" % (args.output, args.preset))
    if args.held_out:
        t1 = time.perf_counter()
        h = held_out(prepared)
        for line in held_out_lines(h):
            print(line)
        print("held-out check: %d trainings, %.2f s" % (h["folds"], time.perf_counter() - t1))
    return 0
