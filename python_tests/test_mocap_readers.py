"""Mocap readers on the real files of ../shared/data/mocap against independent
references: bvh-toolbox's and bvhio's world positions, 20tab's known values,
and the CMU ASF/AMC clip against the BVH conversion of the same trial."""

import csv
import glob
import os

import numpy as np
import pytest

from midimotion import MidiMotionError, _core

io = _core.io


def _mocap(shared_data):
    path = os.path.join(shared_data, "mocap")
    if not os.path.isdir(path):
        pytest.skip("no mocap folder in the shared data")
    return path


def test_walk01_world_positions_equal_bvh_toolbox(shared_data):
    d = _mocap(shared_data)
    clip = io.read_bvh(os.path.join(d, "bvhtoolbox_walk01.bvh"))
    pos = clip.world_positions()
    with open(os.path.join(d, "bvhtoolbox_walk01_pos.csv")) as f:
        rows = list(csv.reader(f))
    header = [h.strip() for h in rows[0]]
    ref = np.array([[float(x) for x in r] for r in rows[1:]])
    names = clip.skeleton.names
    assert pos.shape == (101, 24, 3) and ref.shape[0] == 101
    assert len(names) * 3 + 1 == len(header)  # every joint and end site has columns
    for j, name in enumerate(names):
        cols = [header.index(name + "." + a) for a in "xyz"]
        np.testing.assert_allclose(pos[:, j, :], ref[:, cols], atol=1e-4, rtol=0, err_msg=name)


def test_bvhio_frame0_equals_reference(shared_data):
    d = _mocap(shared_data)
    clip = io.read_bvh(os.path.join(d, "bvhio_example.bvh"))
    assert clip.frames == 2 and clip.frame_time == pytest.approx(0.033333, abs=0)
    pos = clip.world_positions(0, 1)[0]
    with open(os.path.join(d, "bvhio_example_pose0_world.csv")) as f:
        rows = list(csv.reader(f))[1:]
    assert len(rows) == 18
    for name, x, y, z in rows:
        j = clip.skeleton.find(name)
        assert j >= 0, name
        # The reference is printed with 6 significant digits (e.g. 56.599): 1e-4 absolute.
        np.testing.assert_allclose(pos[j], [float(x), float(y), float(z)], atol=1e-4, rtol=0, err_msg=name)


def test_20tab_known_values(shared_data):
    d = _mocap(shared_data)
    bank = io.read_bvh(os.path.join(d, "bvhpython_test_mocapbank.bvh"))
    assert bank.frames == 455
    assert bank.frame_time == 0.033333
    sk = bank.skeleton
    assert np.array_equal(sk.offsets[sk.find("Hips")], [0, 0, 0])
    assert np.array_equal(sk.offsets[sk.find("RightElbow")], [-2.6865, -25.0857, 1.2959])
    assert sk.channels[sk.find("LeftElbow")] == ["Zrotation", "Xrotation", "Yrotation"]
    assert sk.channels[sk.find("Hips")] == ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]
    assert sum(1 for n, e in zip(sk.names, sk.end_sites) if not e) - 1 == 18  # JOINTs besides the ROOT
    assert bank.values[22, bank.column("Hips", "Xrotation")] == -20.98
    assert bank.values[22, bank.column("Chest", "Xrotation")] == 17.65
    assert bank.values[22, bank.column("Neck", "Xrotation")] == -6.77
    assert bank.values[22, bank.column("Head", "Yrotation")] == 8.47
    assert [bank.values[30, bank.column("Head", c)] for c in ("Xrotation", "Yrotation", "Zrotation")] == [1.77, 13.94, -7.42]
    assert bank.channel("Hips", "Xposition").sum() == pytest.approx(-19735.9027, abs=1e-4)
    joints = [n for n, e in zip(sk.names, sk.end_sites) if not e]
    assert joints[17] == "RightKnee"
    parents = sk.parents
    assert parents[sk.find("Hips")] == -1 and parents[sk.find("Chest")] == 0 and parents[sk.find("LeftShoulder")] == 3
    assert [sk.names[i] for i in range(len(parents)) if parents[i] == 0] == ["Chest", "LeftHip", "RightHip"]

    free = io.read_bvh(os.path.join(d, "bvhpython_test_freebvh.bvh"))
    assert free.frames == 69 and free.frame_time == 0.0333333
    assert free.skeleton.names[0] == "mixamorig:Hips"
    assert free.values[22, free.column("mixamorig:Hips", "Xposition")] == 4.3314
    with pytest.raises(MidiMotionError):
        free.column("mixamorig:Hips", "Wrotation")


def test_every_file_reads_and_detects_arms(shared_data):
    d = _mocap(shared_data)
    expected = {
        "bvh11_131_03.bvh": "cmu_bvh_max",
        "bvhio_example.bvh": "biovision",
        "bvhpython_test_freebvh.bvh": "mixamo",
        "bvhpython_test_mocapbank.bvh": "cmu_bvh_max",
        "bvhtoolbox_walk01.bvh": "motionbuilder",
        "cmu_60_10_scaled.bvh": "cmu_bvh_daz",
    }
    seen = set()
    for path in sorted(glob.glob(os.path.join(d, "*.bvh"))):
        clip = io.read_bvh(path)
        base = os.path.basename(path)
        j = io.detect_arm_joints(clip.skeleton.names)
        assert j["convention"] == expected.get(base, j["convention"]), base
        take = io.extract_take(clip, None, 60.0)
        # A human-sized figure after unit detection: arms 0.35-0.8 m, hands within reach.
        for arm, hand in ((take.left_arm_length, take.left), (take.right_arm_length, take.right)):
            assert 0.35 < arm < 0.8, (base, arm, clip.skeleton.units_note)
            assert np.linalg.norm(hand, axis=1).max() < 2 * arm, base
        assert take.left[:, 0].mean() > 0 > take.right[:, 0].mean(), base
        seen.add(base)
    assert expected.keys() <= seen
    for asf_name, amcs in (("cmu_05.asf", ["cmu_05_02.amc", "cmu_05_03.amc", "cmu_05_11.amc"]),
                           ("cmu_60.asf", ["cmu_60_10.amc"])):
        asf = io.read_asf(os.path.join(d, asf_name))
        assert len(asf.bones) == 30
        for amc in amcs:
            clip = io.read_amc(os.path.join(d, amc), asf)
            j = io.detect_arm_joints(clip.skeleton.names)
            assert j["convention"] == "cmu_asf" and j["left_hand"] == "lwrist" and j["chest"] == "thorax"
            take = io.extract_take(clip, None, 60.0)
            assert 0.4 < take.left_arm_length < 0.7
            assert take.left[:, 0].mean() > 0 > take.right[:, 0].mean()
    frames = {"cmu_05_02.amc": 1123, "cmu_05_03.amc": 434, "cmu_05_11.amc": 591, "cmu_60_10.amc": 1197}
    for amc, n in frames.items():
        assert io.read_amc(os.path.join(d, amc), os.path.join(d, amc[:6] + ".asf")).frames == n


def test_fk_properties_on_cmu_clip(shared_data):
    d = _mocap(shared_data)
    clip = io.read_amc(os.path.join(d, "cmu_60_10.amc"), os.path.join(d, "cmu_60.asf"))
    pos = clip.world_positions()
    sk = clip.skeleton
    parents = sk.parents
    lengths = np.linalg.norm(sk.offsets, axis=1)
    for j in range(1, len(parents)):
        bone = np.linalg.norm(pos[:, j] - pos[:, parents[j]], axis=1)
        np.testing.assert_allclose(bone, lengths[j], atol=1e-9, rtol=0)


def test_cmu_asf_amc_and_bvh_conversion_give_the_same_hand_paths(shared_data):
    """The BVH is the same trial retargeted to another figure (the Daz-friendly
    conversion: shoulders 0.18 m apart instead of 0.45, forearm bent 17 degrees at
    rest, figure scaled), so positions cannot agree to millimetres. Measured
    here: per-axis correlation 0.94-0.99, residual after a per-axis scale and
    offset 1.9-3.6 cm (std of the paths 9-12 cm). A rotation-order or
    axis mistake in either reader gives correlations far below 0.9."""
    d = _mocap(shared_data)
    amc = io.read_amc(os.path.join(d, "cmu_60_10.amc"), os.path.join(d, "cmu_60.asf"))
    bvh = io.read_bvh(os.path.join(d, "cmu_60_10_scaled.bvh"))
    assert amc.frames == bvh.frames == 1197
    bvh.frame_time = amc.frame_time  # 0.008333 printed; the capture is 120 fps
    a = io.extract_take(amc, None, 120.0)
    b = io.extract_take(bvh, None, 120.0)
    assert a.frames == b.frames == 1197
    skip = 5  # the conversion blends in from its rest pose over the first frames
    for side in ("left", "right"):
        x, y = getattr(a, side)[skip:], getattr(b, side)[skip:]
        for k in range(3):
            r = np.corrcoef(x[:, k], y[:, k])[0, 1]
            assert r > 0.9, (side, k, r)
            m = np.c_[y[:, k], np.ones(len(y))]
            coef = np.linalg.lstsq(m, x[:, k], rcond=None)[0]
            rms = np.sqrt(np.mean((m @ coef - x[:, k]) ** 2))
            assert rms < 0.045, (side, k, rms)
            assert 0.5 < coef[0] < 2.0  # same direction of motion, similar size


def _quat_matrix(q):
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], -2)


@pytest.mark.parametrize("which", ["bvh", "asf"])
def test_pose_tracks_replay_forward_kinematics(shared_data, which):
    """Blender's pose-bone rule M_b = M_parent (R_parent^-1 R_b) L_b, evaluated
    here with the arrays pose_tracks returns, puts every bone's head and axes
    where forward kinematics puts the joint (armature space, Z up, metres)."""
    d = _mocap(shared_data)
    if which == "bvh":
        clip = io.read_bvh(os.path.join(d, "bvhtoolbox_walk01.bvh"))
    else:
        clip = io.read_amc(os.path.join(d, "cmu_05_03.amc"), os.path.join(d, "cmu_05.asf"))
    rest = io.armature_rest(clip.skeleton)
    tracks = io.pose_tracks(clip, rest)
    q, loc = tracks["quaternions"], tracks["locations"]
    nb = len(rest)
    assert q.shape == (clip.frames, nb, 4) and loc.shape == (clip.frames, nb, 3)
    np.testing.assert_allclose(np.linalg.norm(q, axis=2), 1.0, atol=1e-12)
    assert (np.einsum("fbk,fbk->fb", q[1:], q[:-1]) >= 0).all()  # no sign flips between frames
    R = rest.matrices
    np.testing.assert_allclose(R[:, :3, 3], rest.heads, atol=1e-12)
    ydir = rest.tails - rest.heads
    np.testing.assert_allclose(R[:, :3, 1], ydir / np.linalg.norm(ydir, axis=1)[:, None], rtol=0, atol=1e-9)
    L = np.zeros((clip.frames, nb, 4, 4))
    L[..., :3, :3] = _quat_matrix(q)
    L[..., :3, 3] = loc
    L[..., 3, 3] = 1
    M = np.zeros_like(L)
    parents = rest.parents
    for b in range(nb):
        p = parents[b]
        local = R[b] if p < 0 else np.linalg.inv(R[p]) @ R[b]
        M[:, b] = (local @ L[:, b]) if p < 0 else M[:, p] @ local @ L[:, b]
    A = rest.axes
    fk = clip.world_positions()[:, rest.joints] * clip.skeleton.metres_per_unit @ A.T
    np.testing.assert_allclose(M[:, :, :3, 3], fk, atol=1e-9)
    rot = clip.world_rotations()[:, rest.joints]
    want = np.einsum("ij,fbjk,kl,blm->fbim", A, rot, A.T, R[:, :3, :3])
    np.testing.assert_allclose(M[:, :, :3, :3], want, atol=1e-9)
    # Bones without position channels get no location.
    moving = [b for b, j in enumerate(rest.joints) if any(c.endswith("position") or c in ("tx", "ty", "tz")
                                                         for c in clip.skeleton.channels[j])]
    still = [b for b in range(nb) if b not in moving]
    assert np.abs(loc[:, still]).max() < 1e-9
