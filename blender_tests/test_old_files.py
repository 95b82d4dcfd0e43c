"""A file made with MIDI Motion in Debian's Blender 3.4, opened in a newer
Blender (4.5 / 5.0), as a user who upgrades Blender opens their work:
Blender 4.4+ turns its legacy Actions into slotted ones, and the rig must
move exactly as it did, from the active Action and from an NLA track; the
songs, models and bone mapping stay usable, and Generate works again on it.

old_file_driver.py makes the file in a second Blender (``blender`` on PATH,
with its own throw-away profile and the legacy add-on zip); about 10 s.
"""

import json
import os
import shutil
import subprocess

import bpy
import numpy as np
import pytest

from addon_install import addon_zip
from blender_version import ADDON, IS_MODULE, VERSION, VERSION_STRING
from old_file_driver import hand_positions

HERE = os.path.dirname(os.path.abspath(__file__))
DRIVER = os.path.join(HERE, "old_file_driver.py")


@pytest.fixture(scope="module")
def old_file(tmp_path_factory, build_dir):
    if not IS_MODULE:
        pytest.skip("the old file is made by Debian's Blender 3.4 (the executable) and opened in the newer "
                    "Blenders; this is Blender %s itself" % VERSION_STRING)
    blender = shutil.which("blender")
    if blender is None:
        pytest.skip("no older Blender on PATH (Debian's package blender) to make the old file with")
    tmp = tmp_path_factory.mktemp("old_file")
    blend, record = str(tmp / "made_in_3_4.blend"), str(tmp / "record.json")
    env = dict(os.environ, BLENDER_USER_CONFIG=str(tmp / "config"), BLENDER_USER_SCRIPTS=str(tmp / "scripts"),
               BLENDER_USER_DATAFILES=str(tmp / "datafiles"))
    proc = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", DRIVER, "--",
                           blend, record, addon_zip(build_dir), os.path.dirname(HERE)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, timeout=300)
    if proc.returncode != 0 or not os.path.isfile(record):
        pytest.fail("the older Blender could not make the file (exit %d):\n%s"
                    % (proc.returncode, "\n".join(proc.stdout.splitlines()[-40:])))
    with open(record) as f:
        data = json.load(f)
    if tuple(int(x) for x in data["blender"].split()[0].split(".")) >= VERSION:
        pytest.skip("Blender on PATH (%s) is not older than this one" % data["blender"])
    return blend, data


def _open(blend):
    bpy.ops.wm.open_mainfile(filepath=blend)
    return bpy.data.objects["MetarigDancer"]


def test_a_3_4_file_keeps_its_songs_models_and_motion(old_file):
    import importlib

    blend, rec = old_file
    rig = _open(blend)
    scene = bpy.context.scene
    models = importlib.import_module(ADDON + ".blender.models")
    assert [s.name for s in scene.midimotion_songs] == rec["songs"]
    assert models.model_names(scene) == rec["models"]
    anim = rig.animation_data
    assert anim.action.name == rec["action"] and [t.name for t in anim.nla_tracks] == rec["tracks"]
    if hasattr(anim, "action_slot"):
        assert anim.action_slot is not None  # 4.4+ versioning gave the legacy Action its slot
    np.testing.assert_allclose(hand_positions(rig), rec["as_saved"], atol=1e-5)
    for track in anim.nla_tracks:
        if hasattr(track.strips[0], "action_slot"):
            assert track.strips[0].action_slot is not None
    anim.action = None
    for track in anim.nla_tracks:
        track.mute = False
    np.testing.assert_allclose(hand_positions(rig), rec["second_variation"], atol=1e-5)


def test_generate_works_again_on_a_3_4_file(old_file):
    blend, rec = old_file
    rig = _open(blend)
    before = set(bpy.data.actions.keys())
    bpy.context.view_layer.objects.active = rig
    settings = bpy.context.scene.midimotion_generate
    settings.variations, settings.seed = 1, 11
    assert bpy.ops.midimotion.generate() == {"FINISHED"}
    new = set(bpy.data.actions.keys()) - before
    assert len(new) == 1 and rig.animation_data.action.name in new
    moved = np.ptp(np.array(hand_positions(rig)), axis=0).max()
    assert moved > 0.01  # the new Action moves the hands

