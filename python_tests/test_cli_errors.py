"""Every failure of the command line is one line on stderr with exit status 2
(no traceback), and sizes beyond the policy of core/limits.h are refused
before anything is allocated; the module raises MidiMotionError for them."""

import os

import pytest

from midimotion import MidiMotionError, _core
from smf_bytes import smf, track

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
EXAMPLES = os.path.join(REPO, "examples", "synthetic", "examples.json")
HELDOUT = os.path.join(REPO, "examples", "synthetic", "songs", "synthetic_heldout.mid")
CSV_HEADER = "time,left_x,left_y,left_z,right_x,right_y,right_z\n"
BVH_HEAD = ("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
            " End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\n")


def one_line_failure(proc, *words):
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("midimotion: error: "), lines[0]
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


@pytest.fixture(scope="module")
def model_path(tmp_path_factory):
    if not os.path.exists(EXAMPLES) or not os.path.exists(HELDOUT):
        pytest.skip("the bundled synthetic example set is missing")
    from midimotion.examples import ExampleSet
    from midimotion.training import train_example_set

    model = train_example_set(ExampleSet.load(EXAMPLES), learn=_core.LearnParams(max_iterations=5))
    path = str(tmp_path_factory.mktemp("model") / "model.json")
    model.save(path)
    return path


def smf_without_notes(path):
    path.write_bytes(smf(0, 96, track([])))
    return path


def test_generate_failures_are_one_line(cli, model_path, tmp_path):
    out = tmp_path / "x.csv"
    empty = smf_without_notes(tmp_path / "empty.mid")
    one_line_failure(cli("generate", model_path, empty, "-o", out, check=False), "empty.mid", "no track with notes")
    one_line_failure(cli("generate", model_path, HELDOUT, "--track", "5", "-o", out, check=False),
                     "synthetic_heldout.mid", "track 5 does not exist")
    one_line_failure(cli("generate", model_path, HELDOUT, "--duration", "nan", "-o", out, check=False),
                     "--duration", "nan")
    one_line_failure(cli("generate", model_path, HELDOUT, "--duration", "1e6", "-o", out, check=False),
                     "--duration", "21600")
    one_line_failure(cli("generate", model_path, HELDOUT, "--fps", "1e7", "-o", out, check=False),
                     "--fps", "1000 fps")
    one_line_failure(cli("generate", model_path, HELDOUT, "--variations", "100000", "-o", out, check=False),
                     "--variations 100000", "1000")
    one_line_failure(cli("generate", tmp_path / "missing.json", HELDOUT, "-o", out, check=False), "missing.json")
    assert list(tmp_path.glob("x*.csv")) == []


def test_a_track_whose_notes_end_past_the_duration_limit_is_named(cli, model_path, tmp_path):
    # 96 ticks a beat at the default 120 bpm: a note held for 2^27 ticks ends
    # after about 8 days, past the 6-hour limit of core/limits.h.
    song = tmp_path / "endless.mid"
    song.write_bytes(smf(0, 96, track([(0, b"\x90\x3c\x64"), (1 << 27, b"\x80\x3c\x00")])))
    end_s = (1 << 27) / 192.0
    assert end_s > _core.MAX_DURATION_S
    for args in (("generate", model_path, song, "-o", tmp_path / "x.csv"),
                 ("features", song, "--track", "0", "-o", tmp_path / "f.csv")):
        line = one_line_failure(cli(*args, check=False), "endless.mid", "track 0", "%.1f s" % end_s, "21600 s")
        assert "field 'frames'" not in line, line
    assert not list(tmp_path.glob("*.csv"))


def test_generation_past_six_hours_at_sixty_fps_is_refused_before_any_feature(cli, model_path, tmp_path):
    # Two hours of music at 240 fps is 1,728,001 frames of motion: about 3.2 GB
    # at the measured 1.9 KB a frame, above the limit (core/limits.h).
    song = tmp_path / "two_hours.mid"
    song.write_bytes(smf(0, 96, track([(0, b"\x90\x3c\x64"), (2 * 3600 * 192, b"\x80\x3c\x00")])))
    for extra in ((), ("--bvh", tmp_path / "x.bvh")):
        line = one_line_failure(cli("generate", model_path, song, "--fps", "240", "-o", tmp_path / "x.csv", *extra,
                                    check=False), "1728001 frames", "2.00 hours at 240 fps",
                                "limit of %d" % _core.MAX_GENERATED_FRAMES, "lower the frame rate")
        assert line
    assert not list(tmp_path.glob("x*"))
    # The module refuses as early: the frames are checked before the features.
    from midimotion import generation

    notes = _core.io.read_midi(str(song)).tracks[0].notes
    with pytest.raises(MidiMotionError, match="1728001 frames"):
        generation.features_for(_core.learn.load_model(model_path), notes, 0, 240.0)
    # A part of it at 240 fps is generated.
    cli("generate", model_path, song, "--fps", "240", "--duration", "5", "-o", tmp_path / "part.csv")
    assert (tmp_path / "part.csv").exists()


def test_generate_variations_are_streamed_to_their_files(cli, model_path, tmp_path):
    from midimotion import generation

    model = _core.learn.load_model(model_path)
    song = _core.io.read_midi(HELDOUT)
    track = next(t for t in song.tracks if len(t.notes))
    it = generation.iter_variations(model, track.notes, track.program, _core.GenerateParams(seed=3), count=3)
    assert iter(it) is it  # a generator: one variation in memory at a time
    seeds = [int(r.report["seed"]) for r in it]
    assert seeds == [3, 4, 5]
    cli("generate", model_path, HELDOUT, "--seed", "3", "--variations", "3", "--duration", "4", "-o", tmp_path / "v.csv")
    assert sorted(p.name for p in tmp_path.glob("v-seed*.csv")) == ["v-seed3.csv", "v-seed4.csv", "v-seed5.csv"]


def test_take_and_capture_frame_rates_are_bounded(cli, tmp_path):
    bvh = tmp_path / "a.bvh"
    bvh.write_text(BVH_HEAD + "Frames: 2\nFrame Time: 0.01\n0 0 0\n0 0 0\n")
    one_line_failure(cli("take", bvh, "--fps", "1e7", "-o", tmp_path / "t.csv", check=False), "--fps", "1000 fps")
    one_line_failure(cli("take", bvh, "--fps", "inf", "-o", tmp_path / "t.csv", check=False), "--fps")
    huge = tmp_path / "huge.bvh"
    huge.write_text(BVH_HEAD + "Frames: 2\nFrame Time: 1e300\n0 0 0\n0 0 0\n")
    one_line_failure(cli("take", huge, "-o", tmp_path / "t.csv", check=False), "huge.bvh", "Frame Time")
    tiny = tmp_path / "tiny.bvh"
    tiny.write_text(BVH_HEAD + "Frames: 1\nFrame Time: 1e-300\n0 0 0\n")
    one_line_failure(cli("take", tiny, "-o", tmp_path / "t.csv", check=False), "tiny.bvh", "1000 fps")
    raw = tmp_path / "f.mmraw"
    cli("capture", "fake", "-o", raw, "--seconds", "3", "--rate", "60")
    one_line_failure(cli("capture", "replay", raw, "--fps", "1e7", "-o", tmp_path / "r.csv", check=False),
                     "--fps", "1000 fps")
    one_line_failure(cli("capture", "fake", "-o", tmp_path / "g.mmraw", "--seconds", "1e9", check=False),
                     "--seconds", "21600")
    assert not (tmp_path / "t.csv").exists() and not (tmp_path / "r.csv").exists()


def test_module_raises_midimotion_error_for_sizes_beyond_the_policy(tmp_path):
    far = tmp_path / "far.csv"
    far.write_text("# fps: 60\n" + CSV_HEADER + "0,0,0,0,0,0,0\n1e6,0,0,0,0,0,0\n")  # 60 M frames
    with pytest.raises(MidiMotionError, match="21600"):
        _core.io.read_take_csv(str(far))
    fast = tmp_path / "fast.csv"
    fast.write_text("# fps: 1e7\n" + CSV_HEADER + "0,0,0,0,0,0,0\n")
    with pytest.raises(MidiMotionError) as e:
        _core.io.read_take_csv(str(fast))
    assert e.value.line == 1 and e.value.field == "fps"
    frames = tmp_path / "frames.bvh"
    frames.write_text(BVH_HEAD + "Frames: 100000000\nFrame Time: 0.01\n0 0 0\n")
    with pytest.raises(MidiMotionError) as e:
        _core.io.read_bvh(str(frames))
    assert e.value.field == "Frames"
    with pytest.raises(MidiMotionError, match="1000 fps"):
        _core.GenerateParams(fps=1e7).validate()
    assert _core.MAX_FRAME_RATE == 1000.0 and _core.MAX_DURATION_S == 21600.0 and _core.MAX_FRAMES == 1 << 24


def test_model_weight_beyond_double_is_a_midimotion_error(model_path, tmp_path):
    with open(model_path) as f:
        text = f.read()
    key = '"a_max": '
    at = text.index(key) + len(key)
    end = at
    while text[end] not in ",\n}":
        end += 1
    bad = tmp_path / "bad.json"
    bad.write_text(text[:at] + "1e999" + text[end:])
    with pytest.raises(MidiMotionError) as e:
        _core.learn.load_model(str(bad))
    assert e.value.field == "hands.left.a_max", str(e.value)


def test_a_failed_cli_read_names_the_file(cli, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "midimotion-model", "version": 1e999}')
    line = one_line_failure(cli("generate", bad, HELDOUT, "-o", tmp_path / "x.csv", check=False), "bad.json")
    assert "version" in line


def test_example_set_rates_are_bounded(tmp_path):
    from midimotion import examples

    doc = {"format": "midimotion-examples", "version": 1, "fps": 1e9, "pieces": []}
    path = tmp_path / "examples.json"
    path.write_text(__import__("json").dumps(doc))
    with pytest.raises(MidiMotionError, match="frame-rate limit") as e:
        examples.ExampleSet.load(str(path))
    assert e.value.field == "fps"
    take = _core.Take(fps=60.0, left=[[0, 0, 0], [1, 1, 1]], right=[[0, 0, 0], [1, 1, 1]])
    with pytest.raises(MidiMotionError, match="1000 fps"):
        examples.resample_take(take, 1e9)


def test_usage_errors_are_one_line(cli):
    proc = cli("take", "--fps", "abc", "x.bvh", check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "--fps" in proc.stderr and "Traceback" not in proc.stderr
    proc = cli("generate", check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "required" in proc.stderr and "Traceback" not in proc.stderr


def test_a_folder_given_as_a_file_is_named_in_one_line(cli, model_path, tmp_path):
    # Read as a file: before, the MIDI reader asked for the folder's "size"
    # (out of memory) and the raw-recording reader let a stream error out.
    folder = tmp_path / "a_folder"
    folder.mkdir()
    for args in (("midi", folder), ("take", folder, "-o", tmp_path / "x.csv"),
                 ("generate", folder, HELDOUT, "-o", tmp_path / "x.csv"),
                 ("capture", "replay", folder, "-o", tmp_path / "x.csv")):
        one_line_failure(cli(*args, check=False), str(folder), "it is a folder, not a file")
    # Written to as a file: refused before a temporary file is made beside it.
    one_line_failure(cli("features", HELDOUT, "--track", "0", "-o", folder, check=False), str(folder),
                     "it is a folder, not a file")
    one_line_failure(cli("generate", model_path, HELDOUT, "-o", folder, check=False), str(folder),
                     "it is a folder, not a file")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_folder"]
    assert list(folder.iterdir()) == []
