"""Makes a .blend with an older Blender (Debian's 3.4), as a user of it
would have: test_old_files.py runs it, then opens the file in the Blender
under test (4.5 / 5.0), where 4.4+ turns the legacy Actions into slotted ones.

    blender -b --factory-startup --python-exit-code 1 \\
        --python blender_tests/old_file_driver.py -- OUT.blend RECORD.json ADDON.zip REPO

The scene: the metarig sample rig, the held-out synthetic song imported, a
tiny model trained and stored, and Generate with two variations (the first
Action active, the second on a muted NLA track). RECORD.json holds what the
old Blender saw: the songs and models, the evaluated hand positions at a few
frames as saved, and the same with the Action cleared and the second
variation's NLA track unmuted.
"""

import importlib
import json
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from addon_install import ADDON, install_and_enable  # noqa: E402

FRAMES = (10, 45, 90, 150)
HANDS = ("hand.L", "hand.R")


def hand_positions(rig):
    scene = bpy.context.scene
    out = []
    for frame in FRAMES:
        scene.frame_set(frame)
        out.append([list(rig.matrix_world @ rig.pose.bones[b].head) for b in HANDS])
    return out


def solo_second_variation(rig):
    """The Action cleared and the (only) NLA track of the generated variations unmuted."""
    anim = rig.animation_data
    anim.action = None
    for track in anim.nla_tracks:
        track.mute = False
    return [t.name for t in anim.nla_tracks]


def main():
    out_blend, record_path, addon_zip, repo = sys.argv[sys.argv.index("--") + 1:][:4]
    install_and_enable(addon_zip)
    bpy.ops.wm.read_homefile(use_empty=True)
    sys.path.insert(0, os.path.join(repo, "sample_rigs"))
    import make_rigs

    mm = importlib.import_module(ADDON + ".midimotion")
    examples = importlib.import_module(ADDON + ".midimotion.examples")
    training = importlib.import_module(ADDON + ".midimotion.training")
    models = importlib.import_module(ADDON + ".blender.models")

    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base, scene.frame_start = 30, 1.0, 1
    rig = make_rigs.build("metarig")
    song = os.path.join(repo, "examples", "synthetic", "songs", "synthetic_heldout.mid")
    assert "FINISHED" in bpy.ops.midimotion.import_midi(filepath=song, add_sound=False)
    learn = mm._core.LearnParams()
    learn.max_iterations, learn.hidden_units = 15, 4
    model = training.train_example_set(
        examples.ExampleSet.load(os.path.join(repo, "examples", "synthetic", "examples.json")), learn=learn)
    models.store_model(scene, model, "tiny")
    settings = scene.midimotion_generate
    settings.model, settings.song, settings.track = "tiny", scene.midimotion_songs[0].name, 1
    settings.speed, settings.seed, settings.variations = "fast", 3, 2
    bpy.context.view_layer.objects.active = rig
    assert "FINISHED" in bpy.ops.midimotion.generate()
    bpy.ops.wm.save_as_mainfile(filepath=out_blend)

    record = {
        "blender": bpy.app.version_string,
        "songs": [s.name for s in scene.midimotion_songs],
        "models": models.model_names(scene),
        "action": rig.animation_data.action.name,
        "tracks": [t.name for t in rig.animation_data.nla_tracks],
        "as_saved": hand_positions(rig),
    }
    solo_second_variation(rig)
    record["second_variation"] = hand_positions(rig)
    with open(record_path, "w") as f:
        json.dump(record, f)


if __name__ == "__main__":
    main()
