"""Fidelity of generated motion to a performer, on real music the model has
not seen (issue 10). The library of the benchmark (``bench_fidelity.py``) and
of its pytest slice (``python_tests/test_fidelity_bench.py``).

A *performer* is the native reference performer with a set of habits
(``_core.motion.perform``); it dances several takes to excerpts of real MIDI
pieces. A method is trained on the takes of some pieces and generates motion
for other pieces (leave-pieces-out); the generated motion is scored against
the performer's takes of those pieces.

Scores (60 fps; the first ``TRIM_START_S`` and last ``TRIM_END_S`` seconds
of every excerpt are left out) are those of ``midimotion.scoring``, which the
training's held-out check uses too:

- **Peak F1**, normalised: 0 is chance at the same rate, 1 is as consistent
  as the performer (each take against the consensus of the others).
- **Reach**: the correlation of the 1-s windowed spread of the hand's
  distance from its mean position with the other takes' mean, as a
  fraction of the ceiling (take k against the mean of the others).
- **Networks**: on the unseen pieces, AUC of the predicted peak(t) for frames
  whose target peak(t) is at least one half, the correlation of predicted and
  target peak(t), and of predicted and target sqrt(mu_v) on the frames whose
  target peak(t) is at least one half (where generation reads it).
"""

import math
import os

import numpy as np

from midimotion import _core
from midimotion.examples import ExampleSet, Piece, TakeRef
from midimotion.generation import generate
from midimotion import scoring, training
from midimotion.training import prepare, train_prepared

FPS = 60.0
EXCERPT_S = 60.0
TAKES = 4
TRIM_START_S = 3.0
TRIM_END_S = 2.0
TOL_S = scoring.TOL_S
HANDS = scoring.HANDS

# (file, track or None = the track with most notes in the excerpt). Two folds
# of four pieces of different styles and timing; each fold is trained on and
# scored on the other.
PIECES = (
    ("tonejs_bach_846.mid", None),                 # Bach prelude, expressive tempo
    ("pianomidi_chpn_op33_2_mazurka.mid", None),   # Chopin mazurka, rubato
    ("mfaw_347-Was-Gott-Bach-Choral-BWV250.midi", None),  # chorale with fermatas
    ("pfa_Joplin_Maple_Leaf_Rag.mid", None),       # ragtime, quantised
    ("pfa_Mozart_Sonata_Facile_1.mid", None),      # classical sonata, trills
    ("tonejs_debussy_claire_de_lune.mid", None),   # impressionist, rubato, 9/8
    ("miditok_Maestro_1.mid", None),               # human performance, no quantisation
    ("drywetmidi_satsara1.mid", None),             # Satie sarabande, chords
)
FOLDS = ((0, 1, 2, 3), (4, 5, 6, 7))
# Each fold is trained on and scored on the other.
SPLITS = ((FOLDS[0], FOLDS[1]), (FOLDS[1], FOLDS[0]))

# The pieces whose scored track has a sustain pedal (controller 64: on the
# notes' own track, or on a track of its own in the Mozart), for the
# pedalling performer (--pedal); each is scored on its own, trained on the
# other two (leave one piece out).
PEDAL_PIECES = (
    ("pfa_Mozart_Sonata_Facile_1.mid", None),
    ("tonejs_debussy_claire_de_lune.mid", None),
    ("miditok_Maestro_1.mid", None),
)
PEDAL_SPLITS = (((1, 2), (0,)), ((0, 2), (1,)), ((0, 1), (2,)))

# The family of performers: habits from reference_performer.h, each with its
# own cues, weights, thresholds and take-to-take variation.
PERFORMERS = {
    "accents": dict(loudness_accent_weight=0.0, pitch_leap_weight=0.0, context_accent_weight=1.0,
                    accent_threshold=0.12, loudness_reach_m=0.15, timing_jitter_s=0.03,
                    skip_probability=0.1, min_interval_s=0.3),
    "melody": dict(loudness_accent_weight=0.0, pitch_leap_weight=1.0, leap_down_weight=0.7,
                   leap_semitones=4.0, peak_threshold=0.6, register_reach_m=0.06,
                   loudness_reach_m=0.04, timing_jitter_s=0.04, skip_probability=0.15,
                   min_interval_s=0.35),
    "phrasing": dict(loudness_accent_weight=0.5, pitch_leap_weight=0.0, phrase_end_weight=1.0,
                     gap_factor=1.8, peak_threshold=0.5, density_reach_m=-0.01,
                     loudness_reach_m=0.10, timing_jitter_s=0.05, skip_probability=0.2,
                     min_interval_s=0.4),
    "pulse": dict(loudness_accent_weight=0.3, pitch_leap_weight=0.3, onset_weight=0.4,
                  metric_weight=0.6, peak_threshold=0.6, min_interval_s=0.25, density_reach_m=0.01,
                  timing_jitter_s=0.02, skip_probability=0.05),
}
# A pianist-dancer who moves with the sustain pedal: a peak on the onset
# group that a pedal press follows (a harmonic arrival). Scored on
# PEDAL_PIECES only: most of the family's pieces have no pedal.
PEDAL_PERFORMERS = {
    "pedalling": dict(loudness_accent_weight=0.0, pitch_leap_weight=0.0, pedal_weight=1.0, peak_threshold=0.5,
                      loudness_reach_m=0.10, timing_jitter_s=0.03, skip_probability=0.1, min_interval_s=0.3),
}


def data_dir():
    """The shared MIDI folder beside the checkout, or None."""
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(os.path.dirname(here))
    path = os.environ.get("MIDIMOTION_SHARED_MIDI", os.path.join(os.path.dirname(repo), "shared", "data", "midi"))
    return path if os.path.isdir(path) else None


class ExcerptPiece(Piece):
    """A piece whose notes are one track's first EXCERPT_S seconds from its first onset."""

    def __init__(self, name, midi_path, track, excerpt_s):
        super().__init__(name, midi_path, track=0)
        self.excerpt_s = excerpt_s
        song = _core.io.read_midi(midi_path)
        if track is None:
            track = max(range(len(song.tracks)), key=lambda k: len(song.tracks[k].notes))
        self.track = track
        t = song.tracks[track]
        n = t.notes
        on, off = np.asarray(n.onset_s), np.asarray(n.offset_s)
        start = float(on.min())
        keep = (on - start) < excerpt_s
        self._notes = _core.NoteArrays(on[keep] - start, np.minimum(off[keep] - start, excerpt_s + 2.0),
                                       np.asarray(n.pitch)[keep], np.asarray(n.velocity)[keep],
                                       np.asarray(n.channel)[keep])
        self._notes.meter = n.meter.shifted(start)  # the beat grid on the excerpt's timeline
        self._notes.pedal = n.pedal.shifted(start)  # and the sustain pedal
        self._program = int(t.program)
        self._duration = float(np.max(np.asarray(self._notes.offset_s)))

    def load_notes(self):
        return self._notes, self._program, self._duration


def load_pieces(folder, names=PIECES, excerpt_s=EXCERPT_S):
    return [ExcerptPiece(os.path.splitext(f)[0], os.path.join(folder, f), track, excerpt_s) for f, track in names]


def perform_takes(piece, habits, takes, seed):
    """Takes (each with its peak times per hand from the analysis) of one performer on one piece."""
    notes, program, duration = piece.load_notes()
    frames = int(math.ceil(duration * FPS - 1e-9))
    out = [_core.motion.perform(notes, program, habits, seed * 1000 + k, FPS, frames, 0.0) for k in range(takes)]
    return out


def example_set(pieces, takes_per_piece):
    """An ExampleSet of the pieces with their takes (synced, trims as the score's)."""
    es = ExampleSet(fps=FPS)
    for piece, takes in zip(pieces, takes_per_piece):
        p = ExcerptPiece.__new__(ExcerptPiece)
        p.__dict__.update(piece.__dict__)
        p.takes = [TakeRef(take=t, offset_s=0.0, trim_start_s=TRIM_START_S, trim_end_s=TRIM_END_S) for t in takes]
        es.pieces.append(p)
    return es


# ---- scoring (midimotion.scoring) --------------------------------------------

def motion_peaks(takes, frames):
    """Per take, per hand ('left', 'right'): its motion peak times (SPEC 2), seconds."""
    return scoring.motion_peaks(takes, frames, FPS)


def scored_span(duration):
    """The seconds of an excerpt that are scored: all but the trims."""
    return (TRIM_START_S, duration - TRIM_END_S)


def limit_ratios(positions, v_max, a_max):
    """The 99th percentiles of a hand's speed and acceleration (central
    differences, as the motion analysis measures v_max and a_max) over the
    given limits (nan where a limit is 0: a hand that never moved in the examples)."""
    p = np.asarray(positions)
    v = np.linalg.norm(p[2:] - p[:-2], axis=1) * FPS * 0.5
    a = np.linalg.norm(p[2:] - 2.0 * p[1:-1] + p[:-2], axis=1) * FPS * FPS
    return tuple(float(np.percentile(x, 99)) / lim if lim > 0 else float("nan") for x, lim in ((v, v_max), (a, a_max)))


class Tally(scoring.Tally):
    """Pooled sums of one method on one performer (and, for trained methods,
    limit_ratios of each generated hand and of the performer's own takes)."""

    def __init__(self):
        super().__init__()
        self.seconds = 0.0
        self.limits, self.own_limits = [], []


class PieceTruth(scoring.Truth):
    """The performer's takes of one unseen piece (whole excerpts), ready to score against."""

    def __init__(self, takes, duration):
        self.takes = takes
        self.frames = takes[0].frames
        peaks = motion_peaks(takes, self.frames)
        super().__init__({h: [p[h] for p in peaks] for h in HANDS},
                         {h: [getattr(t, h) for t in takes] for h in HANDS}, duration, scored_span(duration), FPS)


def network_scores(model, prepared):
    """AUC and correlation of peak(t) over the valid frames of the prepared
    (unseen) pieces and both hands, correlation of sqrt(mu_v) over those at
    the performer's peaks."""
    parts = training.predictions_and_targets(model, prepared.pieces)
    pp, tp, pv, tv = (np.concatenate(x) for x in parts)
    return {"auc": scoring.auc(pp, tp >= training.AT_PEAK), "peak_r": scoring.corr(pp, tp, float("nan")),
            "reach_r": training.reach_correlation(pv, tv, tp)}
