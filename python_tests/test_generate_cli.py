"""The generation pipeline and ``midimotion generate``: a small model is
trained in the test on the bundled synthetic example set (a second or two)."""

import json
import os

import numpy as np
import pytest

from midimotion import _core, generation

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
EXAMPLES = os.path.join(REPO, "examples", "synthetic", "examples.json")
HELDOUT = os.path.join(REPO, "examples", "synthetic", "songs", "synthetic_heldout.mid")


@pytest.fixture(scope="module")
def model_path(tmp_path_factory):
    if not os.path.exists(EXAMPLES) or not os.path.exists(HELDOUT):
        pytest.skip("the bundled synthetic example set is missing")
    from midimotion.examples import ExampleSet
    from midimotion.training import train_example_set

    learn = _core.LearnParams(max_iterations=40)
    model = train_example_set(ExampleSet.load(EXAMPLES), learn=learn)
    path = str(tmp_path_factory.mktemp("model") / "model.json")
    model.save(path)
    return path


def _track(path):
    song = _core.io.read_midi(path)
    for i, t in enumerate(song.tracks):
        if len(t.notes):
            return i, t
    raise AssertionError("no notes")


def test_pipeline_same_seed_same_motion_and_speeds(model_path):
    model = _core.learn.load_model(model_path)
    _, track = _track(HELDOUT)
    p = _core.GenerateParams(seed=5, speed=0)
    a = generation.generate(model, track.notes, track.program, p)
    b = generation.generate(model, track.notes, track.program, p)
    assert np.array_equal(np.asarray(a.take.left), np.asarray(b.take.left))
    assert a.take.frames == int(round(a.report["duration_s"] * 60))
    assert a.report["peaks"] == len(a.peak_times_s["left"]) + len(a.peak_times_s["right"])
    assert a.report["candidates"] == a.report["peaks"] + a.report["trimmed"]
    # Slower settings keep fewer peaks (summed over seeds).
    counts = []
    for speed in range(4):
        counts.append(sum(generation.generate(model, track.notes, track.program,
                                              _core.GenerateParams(seed=s, speed=speed)).report["peaks"]
                          for s in range(1, 9)))
    assert counts[0] > counts[1] > counts[3], counts
    # Retargeting to a longer arm scales the motion about the body origin.
    r = generation.generate(model, track.notes, track.program, p,
                            rig_arm_length=(2 * model.left.arm_length, 2 * model.right.arm_length))
    assert np.allclose(np.asarray(r.take.left), 2 * np.asarray(a.take.left), atol=1e-12)


def test_cli_writes_a_take_and_a_bvh_that_reach_the_targets(cli, model_path, tmp_path):
    out = tmp_path / "take.csv"
    bvh = tmp_path / "arms.bvh"
    proc = cli("generate", model_path, HELDOUT, "--speed", "fast", "--seed", "3", "--fps", "30",
               "-o", out, "--bvh", bvh, "--json")
    report = json.loads(proc.stdout)["variations"][0]
    assert report["seed"] == 3 and report["speed"] == "fast" and report["fps"] == 30
    take, meta = _core.io.read_take_csv(str(out))
    assert take.fps == 30 and take.frames == report["frames"]
    assert meta["seed"] == "3"
    # The BVH, read back by the project's own reader, puts the hands on the take.
    clip = _core.io.read_bvh(str(bvh), 1.0)
    names = list(clip.skeleton.names)
    world = clip.world_positions(0, -1)
    assert world.shape[0] == take.frames
    clamped = 0
    for side, target in (("Left", np.asarray(take.left)), ("Right", np.asarray(take.right))):
        hand = world[:, names.index(side + "Hand")]
        shoulder = world[:, names.index(side + "UpperArm")]
        reach = take.left_arm_length * (1 - 1e-3)  # upper arm + forearm, less the margin
        d = np.linalg.norm(target - shoulder, axis=1)
        ok = d <= reach
        assert np.abs(hand[ok] - target[ok]).max() < 1e-6
        # Targets out of reach: the hand at full reach, pointing at the target.
        far = ~ok
        clamped += int(far.sum())
        if far.any():
            assert np.allclose(np.linalg.norm(hand[far] - shoulder[far], axis=1), reach, atol=1e-6)
            u = (target[far] - shoulder[far]) / d[far, None]
            assert np.allclose(shoulder[far] + reach * u, hand[far], atol=1e-6)
    assert clamped == report["unreachable"]
    # Variations get their own files; the text report names them.
    proc = cli("generate", model_path, HELDOUT, "--seed", "7", "--variations", "2", "-o", tmp_path / "v.csv")
    assert (tmp_path / "v-seed7.csv").exists() and (tmp_path / "v-seed8.csv").exists()
    assert "peaks kept" in proc.stdout


def test_cli_errors_are_one_line(cli, model_path, tmp_path):
    proc = cli("generate", model_path, HELDOUT, "--track", "99", "-o", tmp_path / "x.csv", check=False)
    assert proc.returncode != 0
    assert "track 99" in proc.stderr
    assert not (tmp_path / "x.csv").exists()


def test_reduce_keys_and_ik_bindings():
    gen = _core.generate
    t = np.linspace(0, 4 * np.pi, 600)
    eul = np.stack([0.8 * np.sin(t), 0.3 * np.cos(2 * t), 0.1 * t], axis=1)
    red = gen.reduce_keys(eul, "XYZ", tolerance_deg=0.5)
    assert red["max_error_deg"] <= 0.5
    assert 10 < red["total_keys"] < eul.size
    for j, idx in enumerate(red["kept"]):
        rebuilt = np.interp(np.arange(600), idx, eul[idx, j])
        assert np.degrees(np.abs(rebuilt - eul[:, j])).max() <= 0.5 / 3 + 1e-9
    with pytest.raises(_core.MidiMotionError):
        gen.reduce_keys(eul, "AXIS_ANGLE", tolerance_deg=0.5)


def test_key_reduction_of_no_channels_is_refused():
    with pytest.raises(_core.MidiMotionError) as err:
        _core.generate.reduce_keys(np.zeros((5, 0)), "SCALAR", tolerance_deg=0.5)
    assert err.value.field == "values"
