"""Generate with a model trained on a real CMU clip (the issue's case: one
take covering a few seconds of a long song) onto the Mixamo-named sample
rig, whose arm bones use Euler rotation modes: the Euler curves are
continuous, take at every frame the smallest step any equivalent Euler
triple allows, and do not wind up; the training report warns that the take
covers too little of the song.

Needs ../shared/data (skipped without it).
"""

import importlib
import json
import math
import os

import bpy
import numpy as np
import pytest

from blender_version import ADDON

FPS = 30


@pytest.fixture(scope="module")
def cmu_model(tmp_path_factory):
    path = os.environ.get("MIDIMOTION_SHARED_DATA") or os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), os.pardir, "shared", "data")
    if not os.path.isdir(path):
        pytest.skip("../shared/data is not beside this checkout (set MIDIMOTION_SHARED_DATA); skipping a real-file test")
    examples = importlib.import_module(ADDON + ".midimotion.examples")
    training = importlib.import_module(ADDON + ".midimotion.training")
    song = os.path.join(path, "midi", "tonejs_debussy_claire_de_lune.mid")
    manifest = {"format": "midimotion-examples", "version": 1, "fps": FPS,
                "pieces": [{"name": "claire", "midi": song, "track": 1,
                            "takes": [{"motion": os.path.join(path, "mocap", "cmu_60_10.amc"),
                                       "skeleton": os.path.join(path, "mocap", "cmu_60.asf")}]}]}
    out = tmp_path_factory.mktemp("cmu") / "examples.json"
    out.write_text(json.dumps(manifest))
    model = training.train_example_set(examples.ExampleSet.load(str(out)))
    return model, song, training


def _equivalent_steps(prev, cur):
    """Smallest L1 step from prev to any Euler triple giving cur's rotation:
    cur and its twin (a + pi, pi - b, g + pi), each angle shifted by 2 pi."""
    a, b, g = cur
    twin = np.array([a + math.pi, math.pi - b, g + math.pi])
    best = np.inf
    for e in (np.asarray(cur), twin):
        shifted = e + 2.0 * math.pi * np.round((prev - e) / (2.0 * math.pi))
        best = min(best, float(np.abs(shifted - prev).sum()))
    return best


def test_cmu_model_euler_curves_take_the_smallest_steps_and_do_not_wind_up(cmu_model, make_rigs):
    model, song_path, training = cmu_model
    # The take: 5 s of a 248 s song; the report says so.
    assert any("below the 30 s minimum" in w for w in training.coverage_warnings(model))
    mm = importlib.import_module(ADDON + ".midimotion")
    models = importlib.import_module(ADDON + ".blender.models")
    gen = importlib.import_module(ADDON + ".blender.generate")
    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base, scene.frame_start = FPS, 1.0, 1
    rig = make_rigs.build("mixamo")
    bpy.context.view_layer.objects.active = rig
    assert "FINISHED" in bpy.ops.midimotion.import_midi(filepath=song_path, add_sound=False)
    models.store_model(scene, model, "cmu")
    s = scene.midimotion_generate
    s.model, s.song, s.track, s.speed = "cmu", scene.midimotion_songs[0].name, 1, "medium"
    checked = 0
    for seed in (1, 2, 3):
        s.seed = seed
        result = gen.generate(bpy.context)
        solution = result["actions"][0]["solution"]
        for pb, mode, values in gen.bone_rotations(gen.rig_arms(rig), solution):
            if mode == "QUATERNION":
                continue
            # Every row is the quaternion's rotation.
            side = "left" if "Left" in pb.name else "right"
            part = {"Arm": "upper_arm", "ForeArm": "forearm", "Hand": "hand"}[pb.name.split(side.title())[1]]
            q = solution[side][part + "_quaternion"]
            m_e = mm._core.generate.euler_to_matrix(np.ascontiguousarray(values), mode)
            w, x, y, z = q.T
            m_q = np.stack([
                np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)
            np.testing.assert_allclose(m_e, m_q, atol=1e-9)
            # Each step is the smallest any equivalent triple allows.
            steps = np.abs(np.diff(values, axis=0)).sum(axis=1)
            for i in range(1, values.shape[0]):
                assert steps[i - 1] <= _equivalent_steps(values[i - 1], values[i]) + 1e-9, (pb.name, i)
            # No wind-up: the curves stay within a turn of zero.
            assert np.abs(values).max() < 2.0 * math.pi, (pb.name, np.degrees(np.abs(values).max()))
            checked += 1
    assert checked == 12  # two Euler bones per side, both sides, three seeds
