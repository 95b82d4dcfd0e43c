"""The generation pipeline (SPEC 5): a trained model and a MIDI track in,
hand motion in the body frame out.

``generate(model, notes, program, params)`` extracts the track's music
features with the model's own music parameters at the output frame rate,
predicts each hand's curves and generates the motion natively
(``_core.generate.generate``). The result's take can be written as a CSV
take or as BVH (``_core.generate.write_bvh``).

``on_rig(model, notes, rig, ...)`` is generation onto a rig in one native
call per variation (``_core.generate.RigGeneration``): the motion, both arms
solved by the IK and each bone's rotation curves and keys, what the add-on's
Generate and ``midimotion generate --bvh`` use.
"""

import numpy as np

from . import _core
from .errors import argument_error

SIDES = ("left", "right")
SPEEDS = ("fast", "medium", "slow", "very_slow")
_TOTALS = ("humps", "candidates", "peaks", "trimmed", "clamps", "minima_first", "minima_second",
           "minima_centre", "axis_changes", "resampled")


def song_track(song, index, name="the song", need_notes=True):
    """(index, track) of the MIDI track to dance to: ``index`` as the song
    lists its tracks (every MTrk chunk in file order), or -1 for the first
    with notes. Raises MidiMotionError (field "track"), naming ``name``, when
    the track does not exist, has no notes (with ``need_notes``) or its notes
    end past the duration limit (core/limits.h; the frames cover every
    note)."""
    tracks = song.tracks
    if index < 0:
        index = next((i for i, t in enumerate(tracks) if len(t.notes)), -1)
        if index < 0:
            raise argument_error("%s has no track with notes" % name, "track")
    if index >= len(tracks):
        raise argument_error("%s has %d track(s) (0..%d); track %d does not exist"
                             % (name, len(tracks), len(tracks) - 1, index), "track")
    track = tracks[index]
    label = "track %d" % index + (" (%s)" % track.name if track.name else "")
    if need_notes and not len(track.notes):
        raise argument_error("%s: %s has no notes" % (name, label), "track")
    end_s = float(np.max(track.notes.offset_s)) if len(track.notes) else 0.0
    if end_s > _core.MAX_DURATION_S:
        raise argument_error("%s: %s: its notes end at %.1f s, above the limit of %g s (%g hours)"
                             % (name, label, end_s, _core.MAX_DURATION_S, _core.MAX_DURATION_S / 3600.0), "track")
    return index, track


class GenerationResult:
    """What ``generate`` returns.

    take          core.Take: both hands per frame, body frame (metres), retargeted
    report        dict: per-hand reports under "left"/"right", their totals at the top
                  level (peaks, trimmed, clamps, ...), frames, fps, duration_s, speed, seed
    peak_times_s  {"left": array, "right": array}: kept motion peaks, seconds
    phrases       N x 2 array of musical phrases (start_s, end_s)
    hands         {"left": dict, "right": dict}: everything generate_hand returns
    """

    def __init__(self, take, report, peak_times_s, phrases, hands):
        self.take = take
        self.report = report
        self.peak_times_s = peak_times_s
        self.phrases = phrases
        self.hands = hands

    def __repr__(self):
        return "<GenerationResult %d frames, %d + %d peaks>" % (
            self.take.frames, len(self.peak_times_s["left"]), len(self.peak_times_s["right"]))


def _params(params):
    if params is None:
        return _core.GenerateParams()
    if isinstance(params, dict):
        return _core.GenerateParams.from_dict(params)
    return params


def _frames(duration_s, fps):
    """Output frames for duration_s at fps (-1: cover the notes), within the size policy."""
    if duration_s is None:
        return -1
    _core.check_frame_rate(float(fps))
    _core.check_duration(float(duration_s))
    return int(round(float(duration_s) * fps))


def features_for(model, notes, program, fps, duration_s=None):
    """The track's music features with the model's music parameters at fps,
    for a generation of that many frames (checked against the limit first)."""
    frames = _core.generate.generated_frames(notes, float(fps), _frames(duration_s, fps))
    return _core.music.extract_features(notes, int(program), model.music, fps=float(fps), frames=frames)


def generate(model, notes, program=0, params=None, duration_s=None, features=None,
             rig_arm_length=None, rig_shoulders=None):
    """Motion for one track.

    model           _core.learn.Model
    notes           core.NoteArrays of the track; program its General MIDI program (0-based)
    params          GenerateParams (or a dict of its fields; None: defaults)
    duration_s      output length in seconds (None: the notes' duration)
    features        precomputed features (then notes/program are not read again)
    rig_arm_length  (left, right) target arm lengths in metres (None: the performer's)
    rig_shoulders   (left, right) the rig's shoulders in its body frame (3 values each)
    """
    params = _params(params)
    params.validate()
    if features is None:
        features = features_for(model, notes, program, params.fps, duration_s)
    frames = _frames(duration_s, params.fps)
    out = _core.generate.generate(model, features, params, rig_arm_length=rig_arm_length,
                                  rig_shoulders=rig_shoulders, frames=frames)
    phrases = np.asarray(features.phrases, dtype=np.float64).reshape(-1, 2)
    return _result(out["take"], {side: out[side] for side in SIDES}, out["trained"], params, phrases)


def _result(take, hands, trained, params, phrases):
    """A GenerationResult with the report: per hand, their totals, the take's
    size and the variation's speed and seed."""
    report = {side: dict(hands[side]["report"]) for side in SIDES}
    for key in _TOTALS:
        report[key] = int(sum(report[side].get(key, 0) for side in SIDES))
    report.update(frames=int(take.frames), fps=float(params.fps), duration_s=float(take.duration_s),
                  speed=SPEEDS[params.speed],
                  seed=int(params.seed), trained={side: bool(t) for side, t in zip(SIDES, trained)})
    peaks = {side: np.asarray(hands[side]["peak_times_s"], dtype=np.float64) for side in SIDES}
    return GenerationResult(take, report, peaks, phrases, hands)


def on_rig(model, notes, rig, program=0, params=None, count=1, duration_s=None, keys="EVERY_FRAME",
           tolerance_deg=0.5, first_frame=0.0):
    """Generation onto a rig (``_core.generate.RigGeneration``): yields
    (GenerationResult, RigVariation) for seeds params.seed, params.seed + 1,
    ... (``count`` of them), one at a time; the music features are extracted
    once, natively. rig: ``_core.generate.RigAtRest``; keys: EVERY_FRAME,
    REDUCED or SPARSE within tolerance_deg (first_frame: the scene frame of
    generated frame 0, for the Bezier handles)."""
    params = _params(params)
    params.validate()
    job = _core.generate.RigGeneration(model, notes, rig, program=int(program), params=params, variations=int(count),
                                       duration_s=-1.0 if duration_s is None else float(duration_s), keys=keys,
                                       tolerance_deg=float(tolerance_deg), first_frame=float(first_frame))
    for k in range(len(job)):
        v = job.variation(k)
        p = _core.GenerateParams.from_dict(params.to_dict())
        p.seed = int(v.seed)
        yield _result(v.take, v.hands, v.trained, p, v.phrases), v


def generate_variations(model, notes, program=0, params=None, count=1, **kwargs):
    """``count`` variations with seeds params.seed, params.seed + 1, ...; the
    music features are extracted once."""
    return list(iter_variations(model, notes, program, params, count, **kwargs))


def iter_variations(model, notes, program=0, params=None, count=1, **kwargs):
    """As generate_variations, one variation at a time (memory holds one)."""
    params = _params(params)
    duration_s = kwargs.pop("duration_s", None)
    features = kwargs.pop("features", None)
    if features is None:
        features = features_for(model, notes, program, params.fps, duration_s)
    for k in range(int(count)):
        p = _core.GenerateParams.from_dict(params.to_dict())
        p.seed = int(params.seed) + k
        yield generate(model, notes, program, p, duration_s=duration_s, features=features, **kwargs)
