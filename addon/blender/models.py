"""Models in the .blend, background training, and the learned curves.

Contract: ``load_model(scene, name) -> _core.learn.Model``,
``store_model(scene, model, name) -> PG``, ``model_names(scene)``.

Training runs in a ``TrainingJob``: the example set and the features are
prepared on the calling (UI) thread, which reads Blender data, then the
native training runs in a Python thread with the GIL released; its progress
callback (called from native worker threads) records the step and error and
returns False once ``cancel()`` was called. Nothing here touches Blender
data from the worker thread.

``show_learned_curves`` writes what was learned on one piece (thesis
Figures 5.1-5.7) as animated custom properties of a helper Empty, in bulk,
for the Graph Editor, and the phrase ends as timeline markers.
"""

import bpy
import numpy as np

from .core import error, midimotion, scene_fps
from .jobs import BackgroundJob
from ..midimotion import training as mm_training

HELPER_NAME = "MIDI Motion Learned Curves"
MARKER_PREFIX = "phrase end"

_cache = {}  # model name -> (json text, Model)


def model_names(scene):
    return [m.name for m in scene.midimotion_models]


def find_model(scene, name):
    return scene.midimotion_models.get(name)


def _summary(model):
    r = model.report
    parts = []
    for hand in ("left", "right"):
        if not model.hand(hand).trained:
            parts.append("%s: untrained" % hand)
            continue
        peak = "peak trees" if int(model.learn.peak_model) == 1 else "peak"  # squared error, not cross-entropy
        parts.append("%s: %s %.3g, spatial %.3g" % (hand, peak, r[hand]["temporal"]["final_error"],
                                                     r[hand]["spatial"]["final_error"]))
    return "%s; %s; %s" % (mm_training.preset_of(model), mm_training.coverage_line(model), "; ".join(parts))


def store_model(scene, model, name, held_out=None):
    """Stores ``model`` (its JSON) under ``name``, replacing a model of that
    name; ``held_out`` (a held-out check) is kept beside it in words."""
    pg = find_model(scene, name)
    if pg is None:
        pg = scene.midimotion_models.add()
        pg.name = name
    text = model.to_json()
    pg.json = text
    pg.summary = _summary(model)
    pg.held_out = "\n".join(mm_training.held_out_lines(held_out))
    _cache[pg.name] = (text, model)
    scene.midimotion_model_index = list(scene.midimotion_models).index(pg)
    return pg


def active_model(scene):
    """The model entry the panel's list has selected (the index clamped), or None."""
    stored = scene.midimotion_models
    if not len(stored):
        return None
    return stored[max(0, min(scene.midimotion_model_index, len(stored) - 1))]


def load_model(scene, name):
    """The stored model ``name`` as a ``_core.learn.Model`` (parsed once per text)."""
    pg = find_model(scene, name)
    if pg is None:
        raise error("no model named %r in this scene" % name, "model")
    hit = _cache.get(name)
    if hit is not None and hit[0] == pg.json:
        return hit[1]
    model = midimotion._core.learn.Model.from_json(pg.json, "model '%s' in the .blend" % name)
    _cache[name] = (pg.json, model)
    return model


def remove_model(scene, name):
    i = scene.midimotion_models.find(name)
    if i >= 0:
        scene.midimotion_models.remove(i)
        _cache.pop(name, None)
        scene.midimotion_model_index = max(0, min(scene.midimotion_model_index, len(scene.midimotion_models) - 1))


def export_model(scene, name, path):
    """Writes the stored JSON unchanged (atomically, through the native saver)."""
    load_model(scene, name).save(path)


def import_model(scene, path, name=None):
    model = midimotion._core.learn.load_model(path)
    if not name:
        import os

        name = os.path.splitext(os.path.basename(path))[0] or "Model"
    return store_model(scene, model, name)


def preset_params(scene):
    """(music, motion, learn) parameters of the scene's training settings:
    the chosen preset, then the panel's values and the example set's fps."""
    settings = scene.midimotion_train
    music, motion, p = mm_training.preset_params(settings.preset)
    p.fps = float(scene.midimotion_examples.fps)
    p.hidden_units = settings.hidden_units
    p.max_iterations = settings.max_iterations
    p.seed = settings.seed
    if settings.weight_decay > 0.0:  # 0: the preset's
        p.weight_decay = settings.weight_decay
    p.threads = settings.threads
    return music, motion, p


def learn_params(scene):
    """LearnParams from the scene's training settings (see preset_params)."""
    return preset_params(scene)[2]


def prepare_scene(scene):
    """The scene's example set prepared for training (features and targets)."""
    from . import examples

    example_set = examples.example_set_from_scene(scene)
    if not example_set.pieces:
        raise error("the example set has no pieces", "pieces")
    return mm_training.prepare(example_set, *preset_params(scene))


class TrainingJob(BackgroundJob):
    """One training in a background thread; poll ``step``/``total``/``error``
    and ``done``; ``result`` is the Model, ``held_out`` the held-out check
    (``midimotion.training.held_out``, None when not asked for), ``failure``
    the exception. Steps count the training first, then the check's."""

    thread_name = "midimotion-train"

    def __init__(self, prepared, check=False):
        super().__init__(prepared)
        per = max(1, 4 * prepared.learn.max_iterations)
        folds = (len(prepared.pieces) if len(prepared.pieces) > 1 else 2) if check else 0
        self.step, self.total, self.error = 0, per * (1 + folds), float("nan")
        self._check, self._offset = check, 0
        self.held_out = None

    def _progress(self, step, total, error):
        self.step, self.error = self._offset + step, error
        return self._keep_going()

    def _work(self):
        self.result = mm_training.train_prepared(self.prepared, self._progress)
        if self._check:
            self._offset = self.step
            self.held_out = mm_training.held_out(self.prepared, self._progress)


# ---- what was learned --------------------------------------------------------

def show_learned_curves(scene, model, prepared_piece, name=HELPER_NAME):
    """Creates (or replaces the animation of) the helper Empty ``name`` with
    custom properties '<hand>_<quantity>_target' / '_predicted' for mu_m,
    sigma_m, mu_v, sigma_v (metres, m^2) and peak, plus 'contour',
    'loudness', 'density_w1..3' of the piece's music, keyed on every frame
    (music time 0 at the scene's start frame); phrase ends become timeline
    markers. Returns the object."""
    from . import keyframes

    curves = mm_training.learned_curves(model, prepared_piece)
    frames = scene.frame_start + curves["times"] * scene_fps(scene)
    obj = bpy.data.objects.get(name)
    if obj is None:
        obj = bpy.data.objects.new(name, None)
        obj.empty_display_type = "PLAIN_AXES"
        scene.collection.objects.link(obj)
    if obj.animation_data and obj.animation_data.action:
        old = obj.animation_data.action
        obj.animation_data.action = None
        if old.users == 0:
            bpy.data.actions.remove(old)
    series = []  # (property, group, values)
    for key, values in curves["features"].items():
        if key.endswith("_s"):
            continue
        series.append((key, "Music", values))
    for hand in ("left", "right"):
        if hand not in curves:
            continue
        for kind in ("target", "predicted"):
            for q, values in curves[hand].get(kind, {}).items():
                series.append(("%s_%s_%s" % (hand, q, kind), "%s %s" % (hand.title(), q), values))
    for prop, _group, values in series:
        obj[prop] = float(values[0]) if len(values) else 0.0
    channels = keyframes.new_action(name + " Action", slot_name=name)
    for prop, group, values in series:
        keyframes.write_fcurve(channels, '["%s"]' % prop, 0, frames, np.asarray(values, dtype=np.float64),
                               group_name=group)
    keyframes.assign_action(obj, channels)
    obj["midimotion_piece"] = prepared_piece.name
    # Phrase ends as markers (ours replaced, the user's kept).
    for m in [m for m in scene.timeline_markers if m.name.startswith(MARKER_PREFIX)]:
        scene.timeline_markers.remove(m)
    for k, t in enumerate(curves["features"]["phrase_end_s"]):
        scene.timeline_markers.new("%s %d" % (MARKER_PREFIX, k + 1),
                                   frame=int(round(scene.frame_start + t * scene_fps(scene))))
    return obj
