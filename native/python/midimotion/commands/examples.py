"""``midimotion examples check EXAMPLES.json``: validate an example set.

Reads the manifest (every file it names must exist and parse), then lists the
pieces with their track, program, note count and music duration, and each
take with its frames, duration and how many seconds of it overlap its music
(raw, and after the start/end trims). Exit status 0 when the set is usable,
1 when some take does not overlap its music after trims (it would give no
training example), 2 on an error.
"""

import json


def register(subparsers):
    parser = subparsers.add_parser("examples", help="validate and list example sets (JSON manifests)",
                                   description="Validate an example set (JSON manifest) and list its pieces and takes.")
    sub = parser.add_subparsers(dest="examples_command", metavar="ACTION")
    check = sub.add_parser("check", help="validate a manifest and list its pieces and takes")
    check.add_argument("manifest", metavar="EXAMPLES.json")
    check.add_argument("--json", action="store_true", help="print the listing as JSON")
    check.set_defaults(func=run_check)
    parser.set_defaults(func=lambda args: (parser.print_help(), 1)[1])


def run_check(args):
    from ..examples import ExampleSet

    example_set = ExampleSet.load(args.manifest)
    summary = example_set.summary()
    unusable = [(p["name"], t["label"]) for p in summary for t in p["takes"] if t["trimmed_overlap_s"] <= 0]
    if args.json:
        print(json.dumps({"fps": example_set.fps, "pieces": summary, "unusable": unusable}, indent=2))
    else:
        takes = sum(len(p["takes"]) for p in summary)
        print("%s: %d pieces, %d takes, %g fps" % (args.manifest, len(summary), takes, example_set.fps))
        for p in summary:
            print("piece '%s': %s track %d, program %d, %d notes, %.2f s"
                  % (p["name"], p["midi"], p["track"], p["program"], p["notes"], p["duration_s"]))
            for t in p["takes"]:
                print("  %s: %d frames, %.2f s, offset %.3f s, trims %.2f/%.2f s, hands %s, "
                      "overlaps music %.2f s (%.2f s after trims)"
                      % (t["label"], t["frames"], t["duration_s"], t["offset_s"], t["trim_start_s"],
                         t["trim_end_s"], t["hands"], t["overlap_s"], t["trimmed_overlap_s"]))
        for piece, label in unusable:
            print("warning: piece '%s', %s does not overlap its music after trims" % (piece, label))
    return 1 if unusable else 0
