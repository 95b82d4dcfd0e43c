"""``midimotion take``: clips to CSV takes from the command line."""

import os

import numpy as np
import pytest

from midimotion import _core

BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 100 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine1
  {
    OFFSET 0 40 0
    CHANNELS 3 Zrotation Xrotation Yrotation
%s  }
}
MOTION
Frames: 4
Frame Time: 0.25
%s"""

ARM = """    JOINT %(s)sArm
    {
      OFFSET %(x)g 10 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT %(s)sForeArm
      {
        OFFSET %(u)g 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT %(s)sHand
        {
          OFFSET %(f)g 0 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          End Site
          {
            OFFSET 10 0 0
          }
        }
      }
    }
"""


@pytest.fixture
def clip_path(tmp_path):
    arms = ARM % dict(s="Left", x=20, u=30, f=28) + ARM % dict(s="Right", x=-20, u=-30, f=-28)
    frames = "".join("%d 100 0 0 0 %d  0 0 0  0 0 0  %d 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n" % (10 * i, 30 * i, -20 * i)
                     for i in range(4))
    path = tmp_path / "figure.bvh"
    path.write_text(BVH % (arms, frames))
    return path


def test_take_from_bvh(cli, clip_path, tmp_path):
    out = tmp_path / "take.csv"
    proc = cli("take", clip_path, "-o", out, "--fps", "8")
    assert "convention: motionbuilder" in proc.stdout
    assert "left_hand        LeftHand" in proc.stdout
    assert "4 frames at 4 fps" in proc.stdout
    assert "centimetres" in proc.stdout
    assert "arm lengths left 0.580 m, right 0.580 m" in proc.stdout
    take, md = _core.io.read_take_csv(str(out))
    assert take.fps == 8 and take.frames == 7
    assert md["left_hand"] == "LeftHand" and md["convention"] == "motionbuilder"
    # Frame 0 is the rest pose: the left hand straight out to the left, 0.2 + 0.58 m.
    np.testing.assert_allclose(take.left[0], [0.78, 0, 0], atol=1e-12)
    np.testing.assert_allclose(take.right[0], [-0.78, 0, 0], atol=1e-12)
    # Turning and walking the root does not move the hands in the body frame.
    np.testing.assert_allclose(take.right, np.tile([-0.78, 0, 0], (7, 1)), atol=1e-12)


def test_take_joint_options_and_errors(cli, clip_path, tmp_path):
    proc = cli("take", clip_path, "--joints", "chest=Hips", "--dry-run")
    assert "chest            Hips" in proc.stdout and "motionbuilder+custom" in proc.stdout
    assert not os.path.exists(str(clip_path)[:-4] + ".csv")
    proc = cli("take", clip_path, "--left-hand", "Nope", check=False)
    assert proc.returncode == 2 and "no joint named 'Nope'" in proc.stderr and "LeftForeArm" in proc.stderr
    proc = cli("take", tmp_path / "x.amc", check=False)
    assert proc.returncode != 0 and "--asf" in proc.stderr


def test_take_from_cmu_amc(cli, shared_data, tmp_path):
    d = os.path.join(shared_data, "mocap")
    out = tmp_path / "t.csv"
    proc = cli("take", os.path.join(d, "cmu_05_03.amc"), "--asf", os.path.join(d, "cmu_05.asf"), "-o", out)
    assert "convention: cmu_asf" in proc.stdout and "434 frames at 120 fps" in proc.stdout
    take, md = _core.io.read_take_csv(str(out))
    assert take.frames == 217 and md["skeleton"] == "cmu_05.asf"
