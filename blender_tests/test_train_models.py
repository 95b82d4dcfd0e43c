"""Training inside Blender: the Train operator on a tiny example set, models
stored in the .blend (save and reload keep them), JSON export/load, cancel,
and the learned curves on a helper Empty."""

import importlib
import json
import os

import bpy
import numpy as np
import pytest

from blender_version import ADDON, action_fcurves
from smf_bytes import legato_smf


def _models():
    return importlib.import_module(ADDON + ".blender.models")


def _manifest(mm, folder, pieces=2, seconds=24.0):
    """A tiny SYNTHETIC example set on disk: composed pieces, takes danced by
    the reference performer, written by ExampleSet.save."""
    ex = mm.examples
    rng = np.random.default_rng(1)
    out = ex.ExampleSet(fps=30.0)
    for k in range(pieces):
        n = int(seconds / 0.25)
        pitch = 60 + np.cumsum(rng.choice([-1, 1, 5], size=n)) % 24
        vel = np.where(rng.uniform(size=n) < 0.15, 115, 35)
        piece = ex.Piece("piece %d" % k, legato_smf(pitch, vel), track=0, midi_name="piece%d.mid" % k)
        notes, program, _d = piece.load_notes()
        for s in range(2):
            take = mm._core.motion.perform(notes, program, None, 10 * k + s, 30.0, -1, 0.5)
            piece.takes.append(ex.TakeRef(take=take, offset_s=0.5, trim_start_s=1.0, trim_end_s=0.5,
                                          name="take %d" % s))
        out.pieces.append(piece)
    path = os.path.join(folder, "examples.json")
    out.save(path)
    return path


@pytest.fixture
def scene_with_examples(mm, tmp_path):
    scene = bpy.context.scene
    importlib.import_module(ADDON + ".blender.examples").import_manifest(scene, _manifest(mm, str(tmp_path)))
    settings = scene.midimotion_train
    settings.max_iterations = 25
    settings.model_name = "Tiny"
    return scene


def test_train_operator_stores_the_model_and_shows_curves(mm, scene_with_examples):
    scene = scene_with_examples
    assert bpy.ops.midimotion.train() == {"FINISHED"}
    models = _models()
    assert models.model_names(scene) == ["Tiny"]
    model = models.load_model(scene, "Tiny")
    assert model.left.trained and model.right.trained
    assert model.learn.max_iterations == 25 and model.learn.fps == 30.0
    assert model.report["left"]["spatial"]["iterations"] == 25
    # The default method's peak model: its trees, all of them grown.
    assert model.report["left"]["temporal"]["iterations"] == model.learn.tree_rounds == 200
    # The default method, and its held-out fidelity in words, with the warning
    # that two pieces are few.
    assert mm.training.preset_of(model) == "fidelity"
    held = scene.midimotion_models["Tiny"].held_out
    assert "peaks follow the performer" in held and "reach follows the performer" in held
    assert "Too few pieces (2)" in held
    # The same training through the package gives the same networks.
    direct = mm.training.train_prepared(models.prepare_scene(scene))
    assert json.loads(direct.to_json())["hands"] == json.loads(model.to_json())["hands"]
    # Learned curves: an Empty with target and predicted curves keyed on every frame.
    obj = bpy.data.objects[models.HELPER_NAME]
    action = obj.animation_data.action
    fcurves = action_fcurves(action)
    paths = {fc.data_path for fc in fcurves}
    for q in ("peak", "mu_m", "sigma_m", "mu_v", "sigma_v"):
        assert '["left_%s_target"]' % q in paths and '["right_%s_predicted"]' % q in paths
    assert {'["contour"]', '["loudness"]', '["density_w3"]'} <= paths
    frames = models.prepare_scene(scene).pieces[0].frames
    fc = next(f for f in fcurves if f.data_path == '["left_peak_predicted"]')
    assert len(fc.keyframe_points) == frames
    # The curves generation follows (the default method's peaks at onset groups).
    pred = model.predicted_curves("left", models.prepare_scene(scene).pieces[0].features)["peak"]
    # Key i is at music time i / 30 s, i.e. scene frame start + (i / 30) * scene fps.
    scene_fps = scene.render.fps / scene.render.fps_base
    co = fc.keyframe_points[45].co
    assert abs(co[0] - (scene.frame_start + 45 / 30.0 * scene_fps)) < 1e-4
    assert abs(co[1] - pred[45]) < 1e-6
    assert any(m.name.startswith(models.MARKER_PREFIX) for m in scene.timeline_markers) or \
        len(models.prepare_scene(scene).pieces[0].features.phrase_end_s) == 0


def test_thesis_method_is_selectable_and_the_check_can_be_skipped(mm, scene_with_examples):
    scene = scene_with_examples
    scene.midimotion_train.preset = "thesis"
    scene.midimotion_train.held_out_check = False
    assert bpy.ops.midimotion.train() == {"FINISHED"}
    model = _models().load_model(scene, "Tiny")
    assert mm.training.preset_of(model) == "thesis" and model.music.note_cues == 0
    assert model.hand("left").temporal.inputs == 22
    assert scene.midimotion_models["Tiny"].held_out == ""


def test_model_survives_save_and_reload_and_json_round_trips(mm, scene_with_examples, tmp_path):
    scene = scene_with_examples
    assert bpy.ops.midimotion.train() == {"FINISHED"}
    models = _models()
    text = scene.midimotion_models["Tiny"].json
    blend = str(tmp_path / "trained.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert len(bpy.context.scene.midimotion_models) == 0
    bpy.ops.wm.open_mainfile(filepath=blend)
    scene = bpy.context.scene
    assert models.model_names(scene) == ["Tiny"]
    assert scene.midimotion_models["Tiny"].json == text
    assert models.load_model(scene, "Tiny").to_json() == text
    # Export, then load back under another name: identical JSON.
    out = str(tmp_path / "tiny.json")
    assert bpy.ops.midimotion.model_export(filepath=out) == {"FINISHED"}
    with open(out) as f:
        assert f.read() == text
    assert bpy.ops.midimotion.model_import(filepath=out) == {"FINISHED"}
    assert models.model_names(scene) == ["Tiny", "tiny"]
    assert scene.midimotion_models["tiny"].json == text
    # A broken file is refused with a clear error and changes nothing.
    doc = json.loads(text)
    doc["hands"]["left"]["spatial"]["w1"][0][0] = "x"
    bad = str(tmp_path / "bad.json")
    with open(bad, "w") as f:
        json.dump(doc, f)
    with pytest.raises(RuntimeError, match="w1"):
        bpy.ops.midimotion.model_import(filepath=bad)
    assert len(scene.midimotion_models) == 2


def test_cancel_stops_training_and_stores_nothing(mm, scene_with_examples):
    scene = scene_with_examples
    scene.midimotion_train.max_iterations = 100000
    models = _models()
    job = models.TrainingJob(models.prepare_scene(scene)).start()
    while job.step < 5 and not job.done:
        job.join(0.01)
    job.cancel()
    job.join(30.0)
    assert job.done
    assert job.result is None and getattr(job.failure, "kind", "") == "cancelled"
    assert job.step < 4 * 100000
    assert len(scene.midimotion_models) == 0


def test_train_needs_an_example_set():
    assert not bpy.ops.midimotion.train.poll()


def test_a_file_saved_during_a_training_opens_with_the_training_stopped(tmp_path):
    # The modal operator's state is saved with the file like every field; no
    # training survives a load, so the panel must not stay locked.
    scene = bpy.context.scene
    settings = scene.midimotion_train
    settings.running, settings.progress, settings.status = True, 0.4, "Training..."
    blend = str(tmp_path / "mid_training.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    bpy.ops.wm.open_mainfile(filepath=blend)
    settings = bpy.context.scene.midimotion_train
    assert settings.running is False
    assert settings.status == "Training cancelled"
