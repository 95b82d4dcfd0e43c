"""Generation onto a rig in one native call (``_core.generate.RigGeneration``,
``midimotion.generation.on_rig``), checked against the separate native
steps it replaces: the motion alone (``generation.generate``), the arm IK
(``solve_arm`` on ``body_to_armature`` targets), key reduction and sparse
keys, and the BVH writer of a take. A small model is trained in the test on
the bundled synthetic example set."""

import os

import numpy as np
import pytest

from midimotion import MidiMotionError, _core, generation

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
EXAMPLES = os.path.join(REPO, "examples", "synthetic", "examples.json")
HELDOUT = os.path.join(REPO, "examples", "synthetic", "songs", "synthetic_heldout.mid")
gen = _core.generate


@pytest.fixture(scope="module")
def model():
    if not os.path.exists(EXAMPLES) or not os.path.exists(HELDOUT):
        pytest.skip("the bundled synthetic example set is missing")
    from midimotion.examples import ExampleSet
    from midimotion.training import train_example_set

    return train_example_set(ExampleSet.load(EXAMPLES), learn=_core.LearnParams(max_iterations=40))


@pytest.fixture(scope="module")
def track():
    song = _core.io.read_midi(HELDOUT)
    return next(t for t in song.tracks if len(t.notes))


def _bone(head, tail, roll_axis=(0.0, 0.0, 1.0)):
    """A rest matrix in Blender's convention (local Y from head to tail)."""
    head, tail = np.asarray(head, float), np.asarray(tail, float)
    y = (tail - head) / np.linalg.norm(tail - head)
    x = np.cross(y, roll_axis)
    x /= np.linalg.norm(x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, np.cross(x, y), head
    return m


def _blender_rig(modes=("QUATERNION", "XYZ", "YXZ", "QUATERNION", "ZXY", "XZY"), twist=False):
    """Arrays of a character facing -Y, Z up, in metres: the chest, then per
    side upper arm, forearm, hand. With twist, each forearm hangs under a
    twist bone (rotated 20 degrees about the upper arm) instead of the upper
    arm: a bone in between."""
    chest = _bone((0, 0, 1.2), (0, 0, 1.5), (1, 0, 0))
    rest, parent_rest, length, direct = [chest], [np.eye(4)], [0.3], [True]
    for sx in (1.0, -1.0):
        sh, el, wr, tip = [(sx * x, 0.02 * k, 1.4) for k, x in enumerate((0.18, 0.47, 0.74, 0.84))]
        upper, fore, hand = _bone(sh, el), _bone(el, wr), _bone(wr, tip)
        twist_bone = upper.copy()
        if twist:
            c, s = np.cos(np.radians(20)), np.sin(np.radians(20))
            spin = np.eye(4)
            spin[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
            twist_bone = upper @ spin
        rest += [upper, fore, hand]
        parent_rest += [chest, twist_bone, fore]
        length += [np.linalg.norm(np.subtract(el, sh)), np.linalg.norm(np.subtract(wr, el)),
                   np.linalg.norm(np.subtract(tip, wr))]
        direct += [True, not twist, True]
    rest, parent_rest = np.array(rest), np.array(parent_rest)
    return dict(rest=rest, pose=rest.copy(), parent_rest=parent_rest, parent_pose=parent_rest.copy(),
                length=np.array(length), child_of_mapped_above=direct, rotation_modes=["XYZ"] + list(modes),
                names=["chest", "upper_arm.L", "forearm.L", "hand.L", "upper_arm.R", "forearm.R", "hand.R"])


def _params(seed=5):
    p = _core.GenerateParams()
    p.fps, p.speed, p.seed = 30.0, 0, seed
    return p


def test_each_variation_is_the_one_its_seed_gives_alone(model, track):
    rig = gen.RigAtRest(**_blender_rig())
    job = gen.RigGeneration(model, track.notes, rig, program=track.program, params=_params(5), variations=3,
                            duration_s=8.0)
    assert len(job) == 3
    for k in range(3):
        alone = gen.RigGeneration(model, track.notes, rig, program=track.program, params=_params(5 + k),
                                  duration_s=8.0).variation(0)
        together = job.variation(k)
        assert together.seed == 5 + k
        np.testing.assert_array_equal(np.asarray(together.take.left), np.asarray(alone.take.left))
        for a, b in zip(together.bones, alone.bones):
            np.testing.assert_array_equal(a["values"], b["values"])


def test_the_motion_is_the_motion_alone_retargeted_to_the_rigs_arms(model, track):
    arrays = _blender_rig()
    rig = gen.RigAtRest(**arrays)
    arm = rig.arms()["arm_length"]
    np.testing.assert_allclose(arm, [arrays["length"][1] + arrays["length"][2],
                                     arrays["length"][4] + arrays["length"][5]])
    result, v = next(generation.on_rig(model, track.notes, rig, track.program, _params(), duration_s=8.0))
    alone = generation.generate(model, track.notes, track.program, _params(), duration_s=8.0, rig_arm_length=arm)
    np.testing.assert_array_equal(np.asarray(v.take.left), np.asarray(alone.take.left))
    np.testing.assert_array_equal(np.asarray(v.take.right), np.asarray(alone.take.right))
    assert result.report == alone.report
    np.testing.assert_array_equal(result.phrases, alone.phrases)


@pytest.mark.parametrize("twist", [False, True], ids=["direct children", "a twist bone in between"])
def test_the_arms_are_solve_arm_on_the_body_frame_targets(model, track, twist):
    arrays = _blender_rig(twist=twist)
    rig = gen.RigAtRest(**arrays)
    frame = rig.arms()
    # The body frame of a character facing -Y with Z up.
    np.testing.assert_allclose(frame["rotation"], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)
    _result, v = next(generation.on_rig(model, track.notes, rig, track.program, _params(), duration_s=6.0))
    motion = {"left": np.asarray(v.take.left), "right": np.asarray(v.take.right)}
    for s, side in enumerate(("left", "right")):
        u, f, h = 1 + 3 * s, 2 + 3 * s, 3 + 3 * s
        targets = gen.body_to_armature(motion[side], frame["origin"], frame["rotation"])
        chain = (None if not twist else
                 gen.chain_offset(arrays["pose"][u], arrays["parent_rest"][f], arrays["parent_pose"][f],
                                  arrays["rest"][f]))
        ref = gen.solve_arm(arrays["rest"][u], arrays["rest"][f], arrays["rest"][h], targets,
                            parent=arrays["parent_rest"][u], forearm_chain=chain, body=frame["rotation"], fps=30.0,
                            euler_orders=[m if m != "QUATERNION" else "XYZ" for m in
                                          arrays["rotation_modes"][u:h + 1]], matrices=True)
        sol = v.solution[side]
        np.testing.assert_array_equal(sol["targets"], targets)
        assert sol["parent_pose"] is None
        for part in ("upper_arm", "forearm", "hand"):
            np.testing.assert_array_equal(sol[part + "_matrix"], ref[part + "_matrix"])
        for b, part in enumerate(("upper_arm", "forearm", "hand")):
            bone = v.bones[3 * s + b]
            assert bone["role"] == u + b and bone["mode"] == arrays["rotation_modes"][u + b]
            key = "_quaternion" if bone["mode"] == "QUATERNION" else "_euler"
            np.testing.assert_array_equal(bone["values"], ref[part + key])


def test_a_posed_clavicle_is_held_over_the_whole_range(model, track):
    arrays = _blender_rig()
    posed = arrays["parent_pose"].copy()
    posed[1][:3, 3] += (0.0, 0.0, 0.05)  # the left upper arm's parent raised by 5 cm
    arrays["parent_pose"] = posed
    arrays["pose"][1][:3, 3] += (0.0, 0.0, 0.05)
    _result, v = next(generation.on_rig(model, track.notes, gen.RigAtRest(**arrays), track.program, _params(),
                                        duration_s=4.0))
    held = v.solution["left"]["parent_pose"]
    assert held.shape == (v.take.frames, 4, 4)
    np.testing.assert_array_equal(held, np.repeat(posed[1][None], v.take.frames, axis=0))
    assert v.solution["right"]["parent_pose"] is None


def test_reduced_keys_are_those_of_reduce_keys_and_sparse_keys_those_of_fit_sparse_keys(model, track):
    rig = gen.RigAtRest(**_blender_rig())
    _r, every = next(generation.on_rig(model, track.notes, rig, track.program, _params(), duration_s=8.0))
    _r, reduced = next(generation.on_rig(model, track.notes, rig, track.program, _params(), duration_s=8.0,
                                         keys="REDUCED", tolerance_deg=0.25))
    _r, sparse = next(generation.on_rig(model, track.notes, rig, track.program, _params(), duration_s=8.0,
                                        keys="SPARSE", tolerance_deg=0.25, first_frame=10.0))
    assert every.keys == every.every_frame_keys == sum(b["values"].size for b in every.bones)
    for b_every, b_red, b_sparse in zip(every.bones, reduced.bones, sparse.bones):
        ref = gen.reduce_keys(b_every["values"], b_every["mode"], tolerance_deg=0.25)
        for got, want in zip(b_red["kept"], ref["kept"]):
            np.testing.assert_array_equal(got, want)
        side = "left" if b_every["role"] <= 3 else "right"
        fit = gen.fit_sparse_keys(b_every["values"], b_every["mode"], 0.25,
                                  np.asarray(every.hands[side]["control_times_s"]), 30.0, first_frame=10.0)
        for got, want in zip(b_sparse["curves"], fit["curves"]):
            np.testing.assert_array_equal(got["co"], want["co"])
            np.testing.assert_array_equal(got["handle_right"], want["handle_right"])
    assert reduced.keys == sum(len(k) for b in reduced.bones for k in b["kept"]) < every.keys
    assert sparse.keys < reduced.keys
    assert 0.0 < sparse.max_error_deg <= 0.25 + 1e-9
    # The keyed curves put the wrist within the bound the angles allow.
    s = sparse.solution["left"]
    bound = gen.wrist_error_bound(sparse.max_error_deg, sparse.max_error_deg, s["upper_length"], s["lower_length"])
    assert 0.0 < sparse.hand_error <= bound


def test_generate_bvh_writes_what_the_takes_writer_writes(model, track, tmp_path):
    rig = gen.RigAtRest.bvh_arms((model.left.arm_length, model.right.arm_length))
    _result, v = next(generation.on_rig(model, track.notes, rig, track.program, _params(), duration_s=6.0))
    gen.write_arms_bvh(str(tmp_path / "rig.bvh"), rig, v, 30.0)
    gen.write_bvh(str(tmp_path / "take.bvh"), v.take)
    assert (tmp_path / "rig.bvh").read_text() == (tmp_path / "take.bvh").read_text()


def test_bad_rigs_and_jobs_are_refused_naming_the_field(model, track):
    arrays = _blender_rig()
    arrays["rotation_modes"][2] = "AXIS_ANGLE"
    with pytest.raises(MidiMotionError, match="bone 'forearm.L' uses rotation mode AXIS_ANGLE") as err:
        gen.RigAtRest(**arrays)
    assert err.value.field == "left_forearm.rotation_mode"
    arrays = _blender_rig()
    arrays["length"][5] = 0.0
    with pytest.raises(MidiMotionError, match="'forearm.R' has no length") as err:
        gen.RigAtRest(**arrays)
    assert err.value.field == "right_forearm.length"
    with pytest.raises(MidiMotionError, match="7 x 4 x 4"):
        gen.RigAtRest(**dict(_blender_rig(), rest=np.eye(4)))
    rig = gen.RigAtRest(**_blender_rig())
    for kwargs, field in (({"variations": 0}, "variations"), ({"keys": "SOME"}, "keys"),
                          ({"keys": "SPARSE", "tolerance_deg": 0.0}, "tolerance_deg"),
                          ({"duration_s": 1e12}, "duration_s")):
        with pytest.raises(MidiMotionError) as err:
            gen.RigGeneration(model, track.notes, rig, **kwargs)
        assert err.value.field == field
    with pytest.raises(MidiMotionError) as err:
        gen.RigGeneration(model, track.notes, rig, duration_s=2.0).variation(1)
    assert err.value.field == "variation"
