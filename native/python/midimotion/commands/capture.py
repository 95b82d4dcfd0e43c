"""``midimotion capture``: trackers and raw recordings.

    midimotion capture list                        what is connected (and udev hints)
    midimotion capture replay RAW -o TAKE.csv      decode a raw recording into a CSV take
    midimotion capture fake -o RAW --seconds 10    record the fake performer (no hardware)

The CSV take carries its sync offset as the metadata line ``offset_s`` (the
music's start in take time: music_time = take_time - offset_s).
"""


def register(subparsers):
    parser = subparsers.add_parser("capture", help="list trackers, replay or fake raw tracker recordings",
                                   description="Tracker capture without Blender (see native/src/capture/README.md).")
    sub = parser.add_subparsers(dest="capture_command", metavar="ACTION")

    p = sub.add_parser("list", help="list connected trackers")
    p.set_defaults(func=_list)

    p = sub.add_parser("replay", help="decode a raw recording into a CSV take")
    p.add_argument("raw", metavar="RAW")
    p.add_argument("-o", "--output", required=True, metavar="TAKE.csv")
    p.add_argument("--fps", type=float, default=60.0, help="frame rate of the take (default 60)")
    p.add_argument("--music-start", type=float, default=None,
                   help="music start on the recording's clock (default: the recording's own, else its first sample)")
    p.set_defaults(func=_replay)

    p = sub.add_parser("fake", help="record the fake performer into a raw recording")
    p.add_argument("-o", "--output", required=True, metavar="RAW")
    p.add_argument("--seconds", type=float, default=10.0)
    p.add_argument("--layout", default="hydra", choices=("hydra", "isotrak2", "fastrak"))
    p.add_argument("--rate", type=float, default=240.0, help="records per second per sensor")
    p.set_defaults(func=_fake)
    parser.set_defaults(func=lambda args: (parser.print_help(), 1)[1])


def _list(args):
    from .. import _core

    found = _core.capture.enumerate()
    for d in found["devices"]:
        line = "%-8s %-7s %s  %s" % (d["kind"], d["backend"], d["path"], d["name"])
        if not d["accessible"]:
            line += "  [no permission]"
        print(line)
        if d["hint"]:
            print("         hint: " + d["hint"])
    print(found["message"])
    print("Also available without hardware: the fake performer ('midimotion capture fake') and replays.")
    return 0


def _write_take(path, info, source):
    from .. import _core

    metadata = {"offset_s": repr(float(info["offset_s"])), "capture_source": source}
    _core.io.write_take_csv(path, info["take"], metadata)


def _replay(args):
    from .. import _core, capture

    _core.check_frame_rate(args.fps, "--fps")
    info = capture.replay_to_take(args.raw, fps=args.fps, music_start_time=args.music_start)
    _write_take(args.output, info, args.raw)
    take = info["take"]
    print("%s: %d frames at %g fps (%.2f s), offset %.3f s, arms %.3f / %.3f m"
          % (args.output, take.frames, take.fps, take.duration_s, info["offset_s"], take.left_arm_length,
             take.right_arm_length))
    for w in info["warnings"]:
        print("warning: " + w["text"] if w["text"] else "warning: " + w["message"])
    return 0


def _fake(args):
    from .. import _core

    cap = _core.capture
    _core.check_duration(args.seconds, "--seconds")
    _core.check_frame_rate(args.rate, "--rate")
    clock = cap.SimulatedClock(0.0)
    rec = cap.Recorder(cap.fake_device(layout=args.layout, rate_hz=args.rate, duration_s=args.seconds, clock=clock))
    rec.start()
    rec.wait(max(10.0, args.seconds))
    rec.stop()
    st = rec.status()
    # Calibrate from the fake's scripted poses (hands on shoulders, then at rest).
    s = rec.samples()
    t, sensor, pos = s["time_s"], s["sensor"], s["position"]
    import numpy as np

    def mean(lo, hi):
        return np.array([pos[(sensor == k) & (t >= lo) & (t < hi)].mean(axis=0) for k in (0, 1)])

    if args.seconds >= 2.0:
        rec.calibration = cap.calibrate(mean(0.25, 0.75), mean(1.25, 1.75))
    raw = rec.raw_recording()
    meta = dict(raw.metadata)
    meta["music_start_s"] = repr(2.0 if args.seconds > 2.0 else 0.0)
    raw.metadata = meta
    _core.io.write_raw_recording(raw, args.output)
    print("%s: %d samples per sensor, %d bytes, %s" % (args.output, st["samples_per_sensor"][0], raw.byte_count,
                                                       "calibrated" if raw.calibration.valid else "not calibrated"))
    return 0
