"""Pose maps (midimotion._core.posemap) against scikit-learn's Isomap and LLE
on the same input, up to sign and rotation (Procrustes), and the query's
documented properties. scikit-learn is a test reference only."""

import os

import numpy as np
import pytest

from midimotion import _core

pm = _core.posemap
sklearn_manifold = pytest.importorskip("sklearn.manifold", reason="scikit-learn (python3-sklearn) is the reference")
from scipy.spatial import procrustes  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

ARM_BONES = ["lhumerus", "lradius", "lwrist", "rhumerus", "rradius", "rwrist"]
# A correct embedding matches the reference to rounding; a wrong eigenvector
# in either column gives a disparity of order 0.1 to 1 (asserted below).
TOLERANCE = 1e-4


def disparity(a, b):
    return procrustes(np.asarray(a), np.asarray(b))[2]


def swiss_roll(n, seed):
    rng = np.random.default_rng(seed)
    t = 1.5 * np.pi * (1 + 2 * rng.random(n))
    h = 21 * rng.random(n)
    return np.c_[t * np.cos(t), h, t * np.sin(t)]


def angle_matrix(q, weights=None):
    """Independent reference of the posture distance: sum of per-bone angles."""
    w = np.ones(q.shape[1]) if weights is None else np.asarray(weights)
    dots = np.abs(np.einsum("ibc,jbc->ijb", q, q)).clip(0, 1)
    return (2 * np.arccos(dots) * w).sum(axis=2)


@pytest.fixture(scope="module")
def cmu_arms():
    base = os.environ.get("MIDIMOTION_SHARED_DATA") or os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "..", "shared", "data")
    amc = os.path.join(base, "mocap", "cmu_05_02.amc")
    if not os.path.isfile(amc):
        pytest.skip("../shared/data is not beside this checkout (set MIDIMOTION_SHARED_DATA); skipping the CMU clip")
    asf = _core.io.read_asf(os.path.join(base, "mocap", "cmu_05.asf"))
    clip = _core.io.read_amc(amc, asf)
    names = list(_core.io.armature_rest(clip.skeleton).names)
    quats = _core.io.pose_tracks(clip)["quaternions"][::2, [names.index(b) for b in ARM_BONES]]
    return pm.prepare_postures(np.ascontiguousarray(quats))


def test_isomap_equals_sklearn_on_a_swiss_roll_and_the_tolerance_catches_a_wrong_eigenvector():
    x = swiss_roll(800, 1)
    ours = pm.embed_points(x, params=dict(method="isomap", neighbours=10, landmarks=0))
    ref = sklearn_manifold.Isomap(n_neighbors=10, n_components=3).fit_transform(x)
    assert disparity(ref[:, :2], ours) < TOLERANCE
    assert disparity(ref[:, [0, 2]], ours) > 100 * TOLERANCE
    assert disparity(ref[:, [1, 2]], ours) > 100 * TOLERANCE


def test_lle_equals_sklearn_on_a_swiss_roll():
    x = swiss_roll(800, 2)
    ours = pm.embed_points(x, params=dict(method="lle", neighbours=12))
    lle = sklearn_manifold.LocallyLinearEmbedding(n_neighbors=12, n_components=3, eigen_solver="dense")
    ref = lle.fit_transform(x)
    assert disparity(ref[:, :2], ours) < TOLERANCE
    assert disparity(ref[:, [0, 2]], ours) > 100 * TOLERANCE
    np.testing.assert_allclose(np.linalg.norm(ours, axis=0), 1.0, atol=1e-9)


def test_isomap_of_a_cmu_clip_equals_sklearn_on_the_documented_distance(cmu_arms):
    ours = pm.embed_postures(cmu_arms, params=dict(method="isomap", neighbours=8, landmarks=0))
    dist = angle_matrix(cmu_arms)
    ref = sklearn_manifold.Isomap(n_neighbors=8, n_components=3, metric="precomputed").fit_transform(dist)
    assert disparity(ref[:, :2], ours) < TOLERANCE
    assert disparity(ref[:, [0, 2]], ours) > 100 * TOLERANCE


def test_lle_of_a_cmu_clip_equals_sklearn_on_its_quaternions(cmu_arms):
    features = cmu_arms.reshape(len(cmu_arms), -1)
    ours = pm.embed_points(features, params=dict(method="lle", neighbours=10))
    lle = sklearn_manifold.LocallyLinearEmbedding(n_neighbors=10, n_components=3, eigen_solver="dense")
    ref = lle.fit_transform(features)
    assert disparity(ref[:, :2], ours) < TOLERANCE
    assert disparity(ref[:, [0, 2]], ours) > 100 * TOLERANCE


@pytest.mark.parametrize("bone", range(len(ARM_BONES)))
def test_posture_lle_of_one_cmu_bone_equals_sklearn_on_its_quaternions(cmu_arms, bone):
    # For one bone the chord |a - b| grows with the angle, so the posture
    # distance and scikit-learn's Euclidean one pick the same neighbours,
    # and neighbours share a hemisphere: the posture LLE itself is compared.
    q = np.ascontiguousarray(cmu_arms[:, [bone]])
    ours = pm.embed_postures(q, params=dict(method="lle", neighbours=10))
    lle = sklearn_manifold.LocallyLinearEmbedding(n_neighbors=10, n_components=3, eigen_solver="dense")
    ref = lle.fit_transform(q.reshape(len(q), 4))
    assert disparity(ref[:, :2], ours) < TOLERANCE
    assert disparity(ref[:, [0, 2]], ours) > 100 * TOLERANCE


def test_landmark_isomap_of_a_cmu_clip_keeps_the_shape_of_exact_isomap(cmu_arms):
    # 200 landmarks of 562 frames: measured disparities 0.022 and 0.016
    # for seeds 1 and 2 (a wrong axis gives about 0.5, see above).
    exact = pm.embed_postures(cmu_arms, params=dict(neighbours=8, landmarks=0))
    for seed in (1, 2):
        approx = pm.embed_postures(cmu_arms, params=dict(neighbours=8, landmarks=200, seed=seed))
        assert disparity(exact, approx) < 0.05


def test_distance_is_the_sum_of_rotation_angles(cmu_arms):
    a, b = cmu_arms[3], cmu_arms[200]
    ref = sum((Rotation.from_quat(a[j, [1, 2, 3, 0]]).inv() * Rotation.from_quat(b[j, [1, 2, 3, 0]])).magnitude()
              for j in range(len(ARM_BONES)))
    assert pm.posture_distance(a, b) == pytest.approx(ref, abs=1e-10)
    assert pm.posture_distance(a, -b) == pytest.approx(ref, abs=1e-10)


def test_k1_at_an_embedded_frame_gives_exactly_that_frame(cmu_arms):
    points = pm.embed_postures(cmu_arms, params=dict(method="lle", neighbours=10))
    pose_map = pm.PoseMap(points, cmu_arms)
    for i in (0, 57, len(cmu_arms) - 1):
        for k in (1, 6):
            np.testing.assert_array_equal(pose_map.blend(points[i, 0], points[i, 1], k), cmu_arms[i])
        frames, _, weights = pose_map.query(points[i, 0], points[i, 1], 1)
        assert list(frames) == [i] and list(weights) == [1.0]


def test_blending_two_frames_stays_on_the_arc_between_them(cmu_arms):
    a, b = cmu_arms[10], cmu_arms[300]
    pose_map = pm.PoseMap(np.array([[0.0, 0.0], [1.0, 0.0]]), np.stack([a, b]))
    ra = Rotation.from_quat(a[:, [1, 2, 3, 0]])
    rb = Rotation.from_quat(b[:, [1, 2, 3, 0]])
    total = (ra.inv() * rb).magnitude()
    for t in np.linspace(0.05, 0.95, 10):
        _, _, w = pose_map.query(t, 0.0, 2)
        assert w[0] == pytest.approx((1 / t) / (1 / t + 1 / (1 - t)) if t < 0.5 else (1 / (1 - t)) / (1 / t + 1 / (1 - t)))
        r = Rotation.from_quat(pose_map.blend(t, 0.0, 2)[:, [1, 2, 3, 0]])
        np.testing.assert_allclose((ra.inv() * r).magnitude() + (r.inv() * rb).magnitude(), total, atol=1e-9)


def test_a_disconnected_graph_is_an_error_with_its_component_count():
    rng = np.random.default_rng(3)
    x = np.r_[rng.random((50, 3)), rng.random((50, 3)) + 100.0]
    with pytest.raises(_core.MidiMotionError, match="has 2 separate components") as err:
        pm.embed_points(x, params=dict(neighbours=5))
    assert err.value.kind == "invalid_data" or "data" in err.value.kind


def test_unknown_or_bad_parameters_name_their_field():
    x = swiss_roll(50, 4)
    with pytest.raises(_core.MidiMotionError) as err:
        pm.embed_points(x, params=dict(neighbors=5))
    assert err.value.field == "EmbedParams.neighbors"
    with pytest.raises(_core.MidiMotionError) as err:
        pm.embed_points(x, params=dict(method="pca"))
    assert err.value.field == "EmbedParams.method"
    assert set(pm.default_params()) >= {"method", "neighbours", "landmarks", "regularisation"}


def test_progress_reaches_the_end_and_cancel_stops():
    x = swiss_roll(300, 5)
    steps = []
    pm.embed_points(x, progress=lambda s, total, phase: steps.append(s))
    assert steps[-1] == 1000 and steps == sorted(steps)
    with pytest.raises(_core.MidiMotionError, match="cancelled"):
        pm.embed_points(x, progress=lambda s, total, phase: False)


def test_postures_without_whole_quaternions_are_refused_by_every_method():
    for method in ("isomap", "lle"):
        with pytest.raises(_core.MidiMotionError) as err:
            pm.embed_postures(np.random.default_rng(0).random((50, 6)), params={"method": method})
        assert err.value.field == "postures" and "4 columns" in str(err.value)
