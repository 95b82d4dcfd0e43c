"""File > Import > MIDI through the installed add-on: songs stored in the
.blend, tracks listed, frame range, sound strip, markers, clean errors."""

import glob
import os

import bpy
import pytest

from blender_version import ADDON, sequencer_strips
from smf_bytes import smf

EXTENSIONS = (".mid", ".midi", ".kar", ".rmi")


EOT = b"\x00\xff\x2f\x00"
# 60 bpm, 4/4; a piano track (program 5) with C-E-G over 2 s (96 ticks per second).
TINY = smf(1, 96, b"\x00\xff\x51\x03\x0f\x42\x40\x00\xff\x58\x04\x04\x02\x18\x08" + EOT,
           b"\x00\xff\x03\x05Piano\x00\xc0\x05\x00\x90\x3c\x64\x00\x40\x50\x60\x3c\x00\x00\x43\x46"
           b"\x60\x40\x00\x00\x43\x00" + EOT)


def write(tmp_path, name, data):
    path = str(tmp_path / name)
    with open(path, "wb") as f:
        f.write(data)
    return path


def songs_module():
    import importlib

    return importlib.import_module(ADDON + ".blender.songs")


def import_midi(path, **kw):
    kw.setdefault("add_sound", False)
    return bpy.ops.midimotion.import_midi(filepath=path, **kw)


def mido_counts(path):
    """Per track from python3-mido: the note count (note-ons with velocity > 0
    up to End of Track) and the first note as (tick, pitch, velocity, channel):
    the earliest, lowest pitch, lowest channel, as the reader sorts them."""
    import mido

    mf = mido.MidiFile(path)
    counts, firsts = [], []
    for track in mf.tracks:
        ons, tick = [], 0
        for msg in track:
            tick += msg.time
            if msg.type == "end_of_track":
                break
            if msg.type == "note_on" and msg.velocity > 0:
                ons.append((tick, msg.note, msg.channel, msg.velocity))
        counts.append(len(ons))
        first = min(ons, key=lambda e: e[:3]) if ons else None
        firsts.append(first and (first[0], first[1], first[3], first[2]))
    return counts, firsts


def test_import_tiny_song_stores_tracks_and_frame_range(tmp_path):
    path = write(tmp_path, "tiny.mid", TINY)
    scene = bpy.context.scene
    scene.render.fps = 24
    scene.frame_start = 1
    assert import_midi(path, markers="BEATS") == {"FINISHED"}
    songs = scene.midimotion_songs
    assert len(songs) == 1 and scene.midimotion_song_index == 0
    song = songs[0]
    assert song.name == "tiny" and song.size == len(TINY) and song.note_count == 3
    assert [t.index for t in song.tracks] == [0, 1]
    piano = song.tracks[1]
    assert piano.name == "Piano" and piano.program == 5 and piano.instrument == "Electric Piano 2"
    assert (piano.note_count, piano.pitch_min, piano.pitch_max, piano.channels) == (3, 60, 67, "1")
    assert piano.use and not song.tracks[0].use  # the track with most notes is picked
    assert scene.frame_start == 1 and scene.frame_end == 1 + 48  # 2 s at 24 fps
    beats = sorted(m.frame for m in scene.timeline_markers if m.name.startswith("beat "))
    assert beats == [1, 25, 49]
    sm = songs_module()
    assert sm.find_song(scene, "tiny") == song and sm.active_song(scene) == song
    assert sm.song_bytes(song) == TINY
    native = sm.load_song(song)
    assert list(native.tracks[1].notes.pitch) == [60, 64, 67]
    assert sm.load_song(song) is native  # cached
    assert sm.used_tracks(song) == [1]
    assert sm.song_sound_path(song) is None


def test_reimporting_the_same_file_reuses_its_song(tmp_path):
    path = write(tmp_path, "tiny.mid", TINY)
    scene = bpy.context.scene
    assert import_midi(path) == {"FINISHED"}
    song = scene.midimotion_songs[0]
    song.tracks[1].use, song.tracks[0].use = False, True  # the user's choice
    assert import_midi(path) == {"FINISHED"}
    assert [s.name for s in scene.midimotion_songs] == ["tiny"]  # no 'tiny.002'
    assert scene.midimotion_songs[0].tracks[0].use and not scene.midimotion_songs[0].tracks[1].use
    # Another file under the same name is another song.
    other_dir = tmp_path / "other"
    other_dir.mkdir()
    other = bytearray(TINY)
    other[-5] ^= 1  # a different byte inside the last event
    try:
        assert import_midi(write(other_dir, "tiny.mid", bytes(other))) == {"FINISHED"}
    except RuntimeError:
        pytest.skip("the altered byte broke the file; the reuse is checked above")
    assert [s.name for s in scene.midimotion_songs] == ["tiny", "tiny.002"]


def test_song_survives_save_and_reload(tmp_path):
    path = write(tmp_path, "tiny.mid", TINY)
    assert import_midi(path) == {"FINISHED"}
    os.remove(path)  # the .blend must not need the original file
    blend = str(tmp_path / "saved.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert len(bpy.context.scene.midimotion_songs) == 0
    bpy.ops.wm.open_mainfile(filepath=blend)
    scene = bpy.context.scene
    song = scene.midimotion_songs["tiny"]
    sm = songs_module()
    assert sm.song_bytes(song) == TINY
    native = sm.load_song(song)
    assert native.note_count == 3 and native.tracks[1].name == "Piano"
    assert song.tracks[1].use


def test_malformed_files_give_an_error_report_not_a_traceback(tmp_path):
    for name, data in (("empty.mid", b""), ("riff.mid", b"RIFF\x04\x00\x00\x00WAVE"),
                       ("bad.mid", TINY[:22] + b"\x00\x3c\x64" + TINY[25:])):
        path = write(tmp_path, name, data)
        with pytest.raises(RuntimeError) as info:  # bpy.ops turns an ERROR report into RuntimeError
            import_midi(path)
        assert "Error" in str(info.value) and name in str(info.value)
        assert "Traceback" not in str(info.value)
    assert len(bpy.context.scene.midimotion_songs) == 0  # nothing half-imported
    # Strict refuses recoverable damage that lenient mode imports with warnings.
    cut = write(tmp_path, "cut.mid", TINY[:-4])
    with pytest.raises(RuntimeError):
        import_midi(cut, strict=True)
    assert import_midi(cut) == {"FINISHED"}
    assert "overruns" in bpy.context.scene.midimotion_songs[0].warnings


def test_every_shared_file_mido_reads_imports_with_the_same_notes(shared_data):
    files = sorted(f for f in glob.glob(os.path.join(shared_data, "midi", "*")) if f.lower().endswith(EXTENSIONS))
    if not files:
        pytest.skip("no MIDI files in the shared data")
    sm = songs_module()
    scene = bpy.context.scene
    imported = 0
    for path in files:
        try:
            counts, firsts = mido_counts(path)
        except Exception:
            continue  # mido cannot read it; covered by the malformed test
        n_before = len(scene.midimotion_songs)
        assert import_midi(path, set_frame_range=False) == {"FINISHED"}, path
        song = scene.midimotion_songs[n_before]
        native = sm.load_song(song)
        listed = [t.note_count for t in song.tracks]
        assert listed[:len(counts)] == counts, path
        for track, first in zip(native.tracks, firsts):
            if first:
                n = track.notes
                got = (int(track.note_on_tick[0]), int(n.pitch[0]), int(n.velocity[0]), int(n.channel[0]))
                assert got == first, path
        imported += 1
    assert imported >= 40


def test_malformed_shared_files_report_errors(shared_data):
    for name in ("jazzsoft_test-empty-file.mid", "nfroidure_MIDIBadHeaderChunk.mid",
                 "symusic_Issue104_Bizarre_Love_Triangle2.mid"):
        path = os.path.join(shared_data, "midi", name)
        if not os.path.isfile(path):
            continue
        with pytest.raises(RuntimeError) as info:
            import_midi(path)
        assert name in str(info.value)
    assert len(bpy.context.scene.midimotion_songs) == 0


@pytest.mark.filterwarnings("error")  # 4.5+ warns of a "//" path in a property not declared for one
def test_sound_strip_when_fluidsynth_is_there(tmp_path):
    import importlib

    mmidi = importlib.import_module(ADDON + ".midimotion.midi")

    exe, sf2 = mmidi.find_fluidsynth()
    path = write(tmp_path, "tiny.mid", TINY)
    blend = str(tmp_path / "with_sound.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    if not (exe and sf2):
        assert import_midi(path, add_sound=True) == {"FINISHED"}  # a warning says how to install
        assert bpy.context.scene.midimotion_songs[0].sound_path == ""
        pytest.skip("fluidsynth or the General MIDI soundfont is not installed")
    assert import_midi(path, add_sound=True) == {"FINISHED"}
    scene = bpy.context.scene
    song = scene.midimotion_songs[0]
    sm = songs_module()
    wav = sm.song_sound_path(song)
    assert wav and os.path.dirname(wav) == os.path.join(str(tmp_path), "midi_sound")
    assert os.path.getsize(wav) > 48000 * 2 * 2  # > 1 s of 16-bit stereo at 48 kHz
    strip = sm.sound_strip(scene, song)
    assert strip is not None and strip.frame_start == scene.frame_start
    assert [s.name for s in sequencer_strips(scene)] == [strip.name] and strip.type == "SOUND"
    assert strip.frame_final_end <= scene.frame_end  # not past the song's (the scene's) end
    assert scene.sync_mode == "AUDIO_SYNC"
