"""MIDI helpers above the native reader: General MIDI names, bar and beat
times of a song, and rendering a song to a WAV file with fluidsynth.

Nothing here imports Blender; the add-on and the command line build on it.
"""

import os
import shutil
import subprocess
import tempfile

import numpy as np

from ._core import io as _io

# General MIDI level 1 program names, program numbers 0..127.
GM_PROGRAMS = (
    "Acoustic Grand Piano", "Bright Acoustic Piano", "Electric Grand Piano", "Honky-tonk Piano",
    "Electric Piano 1", "Electric Piano 2", "Harpsichord", "Clavinet",
    "Celesta", "Glockenspiel", "Music Box", "Vibraphone", "Marimba", "Xylophone", "Tubular Bells", "Dulcimer",
    "Drawbar Organ", "Percussive Organ", "Rock Organ", "Church Organ", "Reed Organ", "Accordion", "Harmonica",
    "Tango Accordion",
    "Acoustic Guitar (nylon)", "Acoustic Guitar (steel)", "Electric Guitar (jazz)", "Electric Guitar (clean)",
    "Electric Guitar (muted)", "Overdriven Guitar", "Distortion Guitar", "Guitar Harmonics",
    "Acoustic Bass", "Electric Bass (finger)", "Electric Bass (pick)", "Fretless Bass", "Slap Bass 1",
    "Slap Bass 2", "Synth Bass 1", "Synth Bass 2",
    "Violin", "Viola", "Cello", "Contrabass", "Tremolo Strings", "Pizzicato Strings", "Orchestral Harp",
    "Timpani",
    "String Ensemble 1", "String Ensemble 2", "Synth Strings 1", "Synth Strings 2", "Choir Aahs", "Voice Oohs",
    "Synth Voice", "Orchestra Hit",
    "Trumpet", "Trombone", "Tuba", "Muted Trumpet", "French Horn", "Brass Section", "Synth Brass 1",
    "Synth Brass 2",
    "Soprano Sax", "Alto Sax", "Tenor Sax", "Baritone Sax", "Oboe", "English Horn", "Bassoon", "Clarinet",
    "Piccolo", "Flute", "Recorder", "Pan Flute", "Blown Bottle", "Shakuhachi", "Whistle", "Ocarina",
    "Lead 1 (square)", "Lead 2 (sawtooth)", "Lead 3 (calliope)", "Lead 4 (chiff)", "Lead 5 (charang)",
    "Lead 6 (voice)", "Lead 7 (fifths)", "Lead 8 (bass + lead)",
    "Pad 1 (new age)", "Pad 2 (warm)", "Pad 3 (polysynth)", "Pad 4 (choir)", "Pad 5 (bowed)",
    "Pad 6 (metallic)", "Pad 7 (halo)", "Pad 8 (sweep)",
    "FX 1 (rain)", "FX 2 (soundtrack)", "FX 3 (crystal)", "FX 4 (atmosphere)", "FX 5 (brightness)",
    "FX 6 (goblins)", "FX 7 (echoes)", "FX 8 (sci-fi)",
    "Sitar", "Banjo", "Shamisen", "Koto", "Kalimba", "Bagpipe", "Fiddle", "Shanai",
    "Tinkle Bell", "Agogo", "Steel Drums", "Woodblock", "Taiko Drum", "Melodic Tom", "Synth Drum",
    "Reverse Cymbal",
    "Guitar Fret Noise", "Breath Noise", "Seashore", "Bird Tweet", "Telephone Ring", "Helicopter", "Applause",
    "Gunshot",
)
assert len(GM_PROGRAMS) == 128

DRUM_CHANNEL = 9  # channel 10 in 1-based numbering: General MIDI percussion
SOUNDFONT_PATHS = (
    "/usr/share/sounds/sf2/FluidR3_GM.sf2",
    "/usr/share/sounds/sf2/default-GM.sf2",
    "/usr/share/soundfonts/FluidR3_GM.sf2",
    "/usr/share/soundfonts/default.sf2",
)
INSTALL_HINT = "sudo apt-get install fluidsynth fluid-soundfont-gm"


def program_name(program, channels=()):
    """The General MIDI instrument of a program (0..127); "Drums" when the
    track plays only on the percussion channel."""
    channels = list(channels)
    if channels and all(c == DRUM_CHANNEL for c in channels):
        return "Drums"
    if 0 <= int(program) < 128:
        return GM_PROGRAMS[int(program)]
    return "Program %d" % program


def track_instrument(track):
    """The instrument name of a `_core.io.Track`."""
    return program_name(track.program, track.channels)


def bar_times(song, beats=False):
    """Times in seconds of every bar line (or every beat when beats=True)
    from the start of the song to its end, following its time signatures
    (4/4 until the first) and tempo map. Returns a float64 numpy array."""
    div = song.division
    if div["smpte"]:
        tpq = 0
    else:
        tpq = div["ticks_per_quarter"]
    end_tick = max([t.end_tick for t in song.tracks] + [0])
    signatures = [(s["tick"], s["numerator"], s["denominator"]) for s in song.time_signatures
                  if s["track"] == 0 or song.format != 2]
    if not signatures or signatures[0][0] > 0:
        signatures.insert(0, (0, 4, 4))
    if tpq <= 0:
        # SMPTE: no musical grid in the file; one "beat" per second.
        return np.arange(0.0, song.duration_s + 1e-9, 1.0)
    ticks = []
    for i, (start, num, den) in enumerate(signatures):
        stop = signatures[i + 1][0] if i + 1 < len(signatures) else end_tick + 1
        beat = tpq * 4 // max(den, 1) or 1
        step = beat if beats else beat * max(num, 1)
        t = start
        while t < stop and t <= end_tick:
            ticks.append(t)
            t += step
    return np.array([song.seconds_at(int(t)) for t in ticks], dtype=float)


def find_fluidsynth():
    """(fluidsynth executable, soundfont path), either None when missing."""
    exe = shutil.which("fluidsynth")
    sf2 = next((p for p in SOUNDFONT_PATHS if os.path.isfile(p)), None)
    return exe, sf2


def render_wav(midi_bytes, wav_path, sample_rate=48000, soundfont=None, timeout_s=600):
    """Renders MIDI bytes to a WAV file with fluidsynth and a General MIDI
    soundfont. Writes to a temporary file renamed into place. Raises
    RuntimeError saying how to install what is missing, or why it failed."""
    exe, found = find_fluidsynth()
    soundfont = soundfont or found
    if not exe or not soundfont:
        raise RuntimeError("rendering MIDI to sound needs fluidsynth and a General MIDI soundfont; "
                           "install them with: " + INSTALL_HINT)
    folder = os.path.dirname(os.path.abspath(wav_path))
    os.makedirs(folder, exist_ok=True)
    fd, mid_path = tempfile.mkstemp(suffix=".mid", dir=folder)
    part = wav_path + ".part.wav"
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(midi_bytes)
        proc = subprocess.run([exe, "-ni", "-q", "-F", part, "-r", str(int(sample_rate)), soundfont, mid_path],
                              stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=timeout_s)
        if proc.returncode != 0 or not os.path.isfile(part) or os.path.getsize(part) <= 44:
            raise RuntimeError("fluidsynth failed (%d): %s" % (proc.returncode, (proc.stderr or proc.stdout).strip()))
        os.replace(part, wav_path)
    finally:
        for p in (mid_path, part):
            try:
                os.remove(p)
            except OSError:
                pass
    return wav_path


def read(path, strict=False):
    """Reads a MIDI file (see `_core.io.read_midi`)."""
    return _io.read_midi(path, strict=strict)
