"""The Blender half of the demo: a sample rig dancing to a song, saved and rendered.

    blender -b --factory-startup --python tools/demo_scene.py -- \
        --addon-zip BUILD/midi_motion-X-addon.zip --model MODEL.json --song SONG.mid \
        [--track N] [--rig metarig|mixamo] [--seconds 12] [--seed 3] [--speed fast] \
        --out OUTDIR

or, with Blender 4.2+ as the bpy module (tools/demo.sh does so with 5.0),
``python tools/demo_scene.py -- --addon-zip BUILD/midi_motion-X-extension.zip ...``.

Run it through tools/demo.sh, which gives Blender a throw-away user profile
so installing the add-on touches nothing of the user's. An extension zip is
installed as 4.2+ users do (Install from Disk), an add-on zip as on 3.4. Everything goes
through the add-on as an animator would use it: install the zip, import the
MIDI file (File > Import > MIDI, which also renders the sound), load the
model into the scene, select the rig and press Generate. Then the scene is
saved as OUTDIR/<rig>_dance.blend and a preview is rendered with the
Workbench engine to OUTDIR/<rig>_dance.mp4 (H.264 with the song's audio),
or to a strip of PNG frames when FFMPEG output is unavailable.
"""

import argparse
import math
import os
import sys

import bpy
from mathutils import Vector

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ADDON = "midi_motion"  # as installed from an add-on zip; install_addon() sets it
EXTENSION_REPO = "user_default"


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="demo_scene.py")
    p.add_argument("--addon-zip", required=True)
    p.add_argument("--model", required=True, help="trained model JSON")
    p.add_argument("--song", required=True, help="MIDI file to dance to")
    p.add_argument("--track", type=int, default=-1, help="track index; -1 = first track with notes")
    p.add_argument("--rig", default="metarig", choices=("metarig", "mixamo"))
    p.add_argument("--seconds", type=float, default=10.0, help="length of the rendered preview")
    p.add_argument("--fps", type=int, default=24)
    p.add_argument("--seed", type=int, default=3)
    p.add_argument("--speed", default="fast")
    p.add_argument("--resolution", type=int, nargs=2, default=(480, 360))
    p.add_argument("--out", required=True)
    return p.parse_args(argv)


def install_addon(zip_path):
    global ADDON
    if zip_path.endswith("-extension.zip"):
        result = bpy.ops.extensions.package_install_files(filepath=os.path.abspath(zip_path), repo=EXTENSION_REPO,
                                                          enable_on_install=True)
        ADDON = "bl_ext.%s.midi_motion" % EXTENSION_REPO
    else:
        result = bpy.ops.preferences.addon_install(filepath=os.path.abspath(zip_path), overwrite=True)
        if "FINISHED" in result:
            result = bpy.ops.preferences.addon_enable(module=ADDON)
    if "FINISHED" not in result:
        raise SystemExit("demo: installing the add-on failed: %s" % result)
    if ADDON not in bpy.context.preferences.addons:
        raise SystemExit("demo: the add-on did not enable")


def build_rig(kind):
    sys.path.insert(0, os.path.join(REPO, "sample_rigs"))
    import make_rigs

    rig = make_rigs.build(kind)
    for obj in bpy.context.view_layer.objects:
        obj.select_set(False)
    bpy.context.view_layer.objects.active = rig
    rig.select_set(True)
    return rig


def import_song(path, scene):
    """Imports the MIDI file with the add-on's File > Import > MIDI (the song
    is kept in the .blend; music time 0 is at scene.frame_start). The sound
    is rendered later, once the .blend is saved, so the WAV lands beside it.
    Returns the song's property group."""
    before = {s.name for s in scene.midimotion_songs}
    result = bpy.ops.midimotion.import_midi(filepath=os.path.abspath(path), set_frame_range=True,
                                            add_sound=False)
    if "FINISHED" not in result:
        raise SystemExit("demo: importing %s failed" % path)
    new = [s for s in scene.midimotion_songs if s.name not in before]
    return new[0] if new else scene.midimotion_songs[-1]


def add_sound(scene, song_pg):
    """Renders the song with fluidsynth beside the saved .blend and adds it as
    a sound strip at scene.frame_start. Returns the WAV path or None."""
    from importlib import import_module

    songs = import_module(ADDON + ".blender.songs")
    try:
        wav, _note = songs.render_sound(scene, song_pg)
    except RuntimeError as exc:
        print("demo: no sound (%s); the video will be silent" % exc)
        return None
    return wav


def load_model(scene, path):
    from importlib import import_module

    models = import_module(ADDON + ".blender.models")
    mm = import_module(ADDON + ".midimotion")
    model = mm._core.learn.load_model(os.path.abspath(path))
    pg = models.store_model(scene, model, os.path.splitext(os.path.basename(path))[0])
    return pg.name


def stage(scene, rig, kind, resolution):
    """Camera and Workbench settings for a readable preview (front view, a little from the side)."""
    top = max(b.tail_local.z for b in rig.data.bones)
    centre = Vector((0.0, 0.0, top * 0.78))
    cam_data = bpy.data.cameras.new("DemoCamera")
    cam_data.lens = 45.0
    cam = bpy.data.objects.new("DemoCamera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = centre + Vector((0.7, -2.9, 0.2))
    cam.rotation_euler = (centre - cam.location).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    shading = scene.display.shading
    shading.light = "STUDIO"
    shading.color_type = "MATERIAL"
    shading.show_shadows = False
    shading.show_cavity = False
    if scene.world is None:
        scene.world = bpy.data.worlds.new("DemoWorld")
    scene.world.color = (0.06, 0.07, 0.09)
    shading.background_type = "WORLD"
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False
    rig.hide_render = True  # the mesh reads better without the bones


def set_file_format(fmt, name):
    """Blender 5.0+ picks the media type (image or video) before the format."""
    if hasattr(fmt, "media_type"):
        fmt.media_type = "VIDEO" if name == "FFMPEG" else "IMAGE"
    fmt.file_format = name


def set_output(scene, out_dir, stem, has_sound):
    """FFMPEG H.264 in an MP4 with AAC audio when available, else PNG frames."""
    fmt = scene.render.image_settings
    try:
        set_file_format(fmt, "FFMPEG")
        ff = scene.render.ffmpeg
        ff.format = "MPEG4"
        ff.codec = "H264"
        ff.constant_rate_factor = "MEDIUM"
        ff.ffmpeg_preset = "REALTIME"
        ff.gopsize = scene.render.fps
        ff.audio_codec = "AAC" if has_sound else "NONE"
        ff.audio_bitrate = 160
        ff.audio_channels = "STEREO"
        scene.render.use_file_extension = False
        scene.render.filepath = os.path.join(out_dir, stem + ".mp4")
        return scene.render.filepath
    except TypeError:  # FFMPEG not compiled in
        set_file_format(fmt, "PNG")
        frames = os.path.join(out_dir, stem + "_frames")
        os.makedirs(frames, exist_ok=True)
        scene.render.filepath = os.path.join(frames, "frame_")
        return frames


def render_stills(scene, out_dir, stem, frames):
    """A few PNG stills (to look at without a video player)."""
    fmt = scene.render.image_settings
    saved = (fmt.file_format, scene.render.filepath, scene.frame_current)
    set_file_format(fmt, "PNG")
    paths = []
    for f in frames:
        scene.frame_set(f)
        scene.render.filepath = os.path.join(out_dir, "%s_frame%04d.png" % (stem, f))
        bpy.ops.render.render(write_still=True)
        paths.append(scene.render.filepath)
    set_file_format(fmt, saved[0])
    scene.render.filepath = saved[1]
    scene.frame_set(saved[2])
    return paths


def main():
    args = parse_args()
    out_dir = os.path.abspath(args.out)
    os.makedirs(out_dir, exist_ok=True)
    install_addon(args.addon_zip)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = args.fps
    scene.render.fps_base = 1.0
    scene.frame_start = 1

    rig = build_rig(args.rig)
    song_pg = import_song(args.song, scene)
    song_name = song_pg.name
    model_name = load_model(scene, args.model)

    settings = scene.midimotion_generate
    settings.model = model_name
    settings.song = song_name
    settings.track = args.track
    settings.speed = args.speed
    settings.seed = args.seed
    settings.variations = 1
    settings.add_markers = True
    bpy.context.view_layer.objects.active = rig
    result = bpy.ops.midimotion.generate()
    if "FINISHED" not in result:
        raise SystemExit("demo: Generate failed")
    print("demo: generate: %s" % settings.last_report.replace("\n", "; "))

    stage(scene, rig, args.rig, args.resolution)
    scene.frame_end = scene.frame_start + int(round(args.seconds * args.fps)) - 1
    stem = "%s_dance" % args.rig
    blend = os.path.join(out_dir, stem + ".blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, compress=True)
    wav = add_sound(scene, scene.midimotion_songs[song_name])
    has_sound = wav is not None
    bpy.ops.wm.save_as_mainfile(filepath=blend, compress=True, relative_remap=True)
    length = scene.frame_end - scene.frame_start
    stills = render_stills(scene, out_dir, stem, [scene.frame_start + int(length * k) for k in (0.2, 0.4, 0.6, 0.8)])
    target = set_output(scene, out_dir, stem, has_sound)
    bpy.ops.render.render(animation=True)
    print("demo: saved %s" % blend)
    print("demo: rendered %s" % target)
    print("demo: stills %s" % ", ".join(stills))


if __name__ == "__main__":
    try:
        main()
    except SystemExit as exc:
        print(exc, file=sys.stderr)
        sys.exit(1)
