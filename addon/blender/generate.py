"""Generate: a song's track(s) danced onto armatures as new Actions.

What the Generate operator calls. Per (track, armature) pair and per
variation (seed, seed + 1, ...):

1. the armature's bone mapping and its mapped bones' rest and current pose
   as arrays (rig.py), made the core's description of the rig
   (``_core.generate.RigAtRest``);
2. one native call per variation (``midimotion.generation.on_rig``, over
   ``_core.generate.RigGeneration``, the music features extracted once):
   the hands' motion from the model, retargeted to the rig's arm lengths;
   the body frame of the rig; the arm IK in armature space giving each pose
   bone's local rotation in its own rotation mode; and the keys to write:
   every frame, linear key reduction, or sparse Bezier keys at the
   generator's turning points and where needed, within a tolerance in
   degrees;
3. a guard: everything is solved before anything is written, and Generate
   refuses when most of a hand's targets are out of reach (_reach_guard);
4. the keys, in bulk, into a new Action (keyframes.py), named after the
   song, track, speed and seed, holding only the arms' channels (and, on a
   generated Rigify rig, its IK/FK switches keyed to FK); the first
   variation becomes the active Action, layered over the user's animation
   (the user's Action moves, unchanged, onto an unmuted NLA track below, so
   the rest of the body keeps moving) or, with Replace Everything, alone
   (the user's Action stashed on a muted track); the others go onto muted
   NLA tracks of their own. Regenerating replaces our own Actions and
   tracks, never the user's;
5. a check that the evaluated hands (constraints applied) follow the
   solution, with a loud warning naming the bone and the likely cause when
   they do not (check_hands_follow);
6. optionally timeline markers at the generated peaks.
All numbers come from the native core; this module moves arrays between it
and Blender. It is also what the tests and the benchmark call, with the same
settings the panel edits.
"""

import time

import numpy as np

import bpy

from .core import WARNING_PREFIX, error, midimotion, scene_fps
from . import keyframes, rig
from ..midimotion import generation

SIDES = tuple(rig.ARM_ROLES)  # "left", "right"


def chosen_track(song_pg, track_index):
    """The one choice of track for Generate, and why: (index, name, reason).
    A Track of -1 (Auto) takes the first track ticked in the Songs list,
    else the first track with notes; 0 and above is that track. (None, '',
    reason) when the song has no track with notes."""
    tracks = list(song_pg.tracks) if song_pg is not None else []
    if track_index >= 0:
        named = [t.name for t in tracks if t.index == track_index]
        return track_index, (named[0] if named else ""), "set in Generate"
    for t in tracks:
        if t.use:
            return t.index, t.name, "ticked in Songs"
    for t in tracks:
        if t.note_count:
            return t.index, t.name, "the first track with notes (tick one in Songs to choose)"
    return None, "", "the song has no track with notes"


def rig_arms(obj):
    """The armature's arms as generation needs them: the object, its bone
    mapping, the mapped bones' rest and pose arrays (rig.rest_pose), its
    IK/FK switches and the native description of the rig
    (``_core.generate.RigAtRest``, from which the core derives the body
    frame, the arm lengths and the chains of bones in between)."""
    bone_map = rig.mapping(obj)
    rest = rig.rest_pose(obj, bone_map)
    names, parents = rest["names"], rest["parent_names"]
    # The forearm and hand sit directly under the mapped bone above them, or with bones in between.
    direct = [True] * len(names)
    for side in SIDES:
        for above, role in zip(rig.ARM_ROLES[side], rig.ARM_ROLES[side][1:]):
            i = rig.ROLES.index(role)
            direct[i] = parents[i] == names[rig.ROLES.index(above)]
    native = midimotion._core.generate.RigAtRest(
        rest=rest["rest"], pose=rest["pose"], parent_rest=rest["parent_rest"], parent_pose=rest["parent_pose"],
        length=rest["length"], child_of_mapped_above=direct, rotation_modes=rest["rotation_modes"], names=names)
    return {"object": obj, "map": bone_map, "rest": rest, "switches": rig.fk_switches(obj, bone_map),
            "native": native}


def bone_rotations(arms, solution):
    """[(pose bone, rotation mode, values (frames x k))] for the six arm bones,
    each in its own rotation mode (quaternion, or Euler in its own order), as
    the core solved them (``solution["bones"]``)."""
    pose_bones = arms["object"].pose.bones
    names = arms["rest"]["names"]
    return [(pose_bones[names[b["role"]]], b["mode"], np.asarray(b["values"])) for b in solution["bones"]]


def _action_name(song_name, track_index, speed, seed):
    """'<song> - track <i> - <speed> - seed <n>', the song cut so the whole
    fits Blender's 63-character names (Blender adds .001 on clashes)."""
    rest = " - track %d - %s - seed %d" % (track_index, speed.replace("_", " "), seed)
    return song_name[:max(8, 63 - len(rest))] + rest


def make_params(scene, settings, seed):
    params = midimotion._core.GenerateParams()
    params.fps = scene_fps(scene)
    params.speed = list(generation.SPEEDS).index(settings["speed"])
    params.seed = int(seed)
    params.wrist_exaggeration = float(settings["wrist_exaggeration"])
    params.validate()
    return params


def _key_choice(settings):
    if settings.get("sparse_keys"):
        return "SPARSE"
    return "REDUCED" if settings.get("reduce_keys") else "EVERY_FRAME"


def solve_variations(scene, arms, model, notes, program, duration_s, settings, seed, count, start_frame):
    """Generation, IK and the choice of keys of ``count`` variations (seeds
    seed, seed + 1, ...) in one native call each (``midimotion.generation.
    on_rig``), nothing written. Returns per variation (peaks {side: times
    s}, report, solution {side: IK dict, 'bones': the six bones' curves and
    keys}, the native variation, seconds per stage)."""
    params = make_params(scene, settings, seed)
    out = []
    t0 = time.perf_counter()
    for result, variation in generation.on_rig(model, notes, arms["native"], program, params, count=count,
                                               duration_s=duration_s, keys=_key_choice(settings),
                                               tolerance_deg=settings.get("tolerance_deg", 0.5),
                                               first_frame=start_frame):
        report = dict(result.report)
        for side in SIDES:
            if not report.get("trained", {}).get(side, True):
                raise error("the model has no trained %s hand" % side, "model")
        solution = dict(variation.solution)
        solution["bones"] = variation.bones
        t1 = time.perf_counter()
        out.append((dict(result.peak_times_s), report, solution, variation, {"generate": t1 - t0}))
        t0 = t1
    return out


def solve_variation(scene, arms, model, notes, program, duration_s, settings, seed):
    """One variation of :func:`solve_variations` (seed), nothing written:
    (motion {side: frames x 3, body frame}, peaks, report, solution, seconds)."""
    peaks, report, solution, variation, seconds = solve_variations(
        scene, arms, model, notes, program, duration_s, settings, seed, 1, scene.frame_start)[0]
    take = variation.take
    return {"left": np.asarray(take.left), "right": np.asarray(take.right)}, peaks, report, solution, seconds


def _key_info(variation, solution, arms, choice):
    """The numbers for the report of the keys chosen: kept, total (every-frame
    keys), max_error_deg; for sparse keys also the keys per curve and
    'hand_mm', the largest distance between the wrist the keyed curves put
    and the solution's."""
    if choice == "EVERY_FRAME":
        return None
    info = {"kept": int(variation.keys), "total": int(variation.every_frame_keys),
            "max_error_deg": float(variation.max_error_deg)}
    if choice == "SPARSE":
        info.update(sparse=True, per_curve=[len(c["frames"]) for b in solution["bones"] for c in b["curves"]],
                    hand_mm=float(variation.hand_error) * rig.bone_map(arms["object"]).metres_per_unit * 1000.0)
    return info


def _write_keys(channels, rotations, solution, frames, settings, choice):
    """The six bones' keys into the Action: sparse Bezier keys as the core
    fitted them, reduced keys (Linear: the native bound holds for straight
    lines between them) or a key at every frame."""
    for (pb, mode, values), bone in zip(rotations, solution["bones"]):
        if choice == "SPARSE":
            path = pb.path_from_id(keyframes.rotation_property(mode)[0])
            for j, curve in enumerate(bone["curves"]):
                keyframes.write_bezier_fcurve(channels, path, j, curve["co"], curve["handle_left"],
                                              curve["handle_right"], group_name=pb.name)
        elif choice == "REDUCED":
            per_curve = [(frames[np.asarray(idx)], values[np.asarray(idx), j]) for j, idx in enumerate(bone["kept"])]
            keyframes.write_bone_rotation(channels, pb, None, per_curve, interpolation="LINEAR")
        else:
            keyframes.write_bone_rotation(channels, pb, frames, values, interpolation=settings["interpolation"])


def generate_variation(scene, arms, settings, solved, start_frame):
    """One solved variation (an item of :func:`solve_variations`) written
    into a new Action on its armature. Returns (channels, info dict)."""
    peaks, report, solution, variation, seconds = solved
    t2 = time.perf_counter()
    rotations = bone_rotations(arms, solution)
    n = solution["left"]["targets"].shape[0]
    frames = start_frame + np.arange(n, dtype=np.float64)
    choice = _key_choice(settings)
    channels = keyframes.new_action(settings["action_name"](int(variation.seed)), slot_name=arms["object"].name,
                                    generated=True)
    _write_keys(channels, rotations, solution, frames, settings, choice)
    report["control_times_s"] = {side: np.asarray(variation.hands[side]["control_times_s"]) for side in SIDES}
    switched = _key_fk_switches(channels, arms, frames[0], frames[-1])
    t3 = time.perf_counter()
    info = {
        "switched": switched,
        "action": channels.action.name,
        "frames": n,
        "keys": keyframes.count_keys(channels),
        "reduce": _key_info(variation, solution, arms, choice),
        "report": report,
        "peak_times_s": peaks,
        "unreachable": int(solution["left"]["unreachable"] + solution["right"]["unreachable"]),
        "solution": solution,
        "seconds": dict(seconds, keys=t3 - t2),
    }
    return channels, info


# Generate refuses when more than this fraction of a hand's wrist targets
# are out of the rig's reach (the motion would be mostly clamped: a model
# that learned amplitudes from too little data, or arm lengths and units
# that disagree), and warns loudly above REACH_WARN_FRACTION.
REACH_REFUSE_FRACTION = 0.5
REACH_WARN_FRACTION = 0.05


def _reach_guard(obj, seed, solution):
    """Raises when most targets of a hand are out of reach, with the fraction
    and the likely cause; returns warnings for a smaller share."""
    metres = rig.bone_map(obj).metres_per_unit
    warnings = []
    for side in SIDES:
        sol = solution[side]
        fraction, ratio = float(sol["unreachable_fraction"]), float(sol["max_reach_ratio"])
        if fraction <= REACH_WARN_FRACTION:
            continue
        if ratio > 1.5:
            cause = ("the generated motion is far larger than this rig's arms: check the model's training report "
                     "(too little music covered gives wild amplitudes), and that the examples' and the rig's "
                     "metres per unit are right")
        else:
            cause = "the performer reached further than this rig's proportions allow"
        what = ("%s (seed %d): %.0f%% of the %s hand's wrist targets are out of reach (up to %.2f m from the "
                "shoulder, %.1f times the arm's length %.2f m); likely cause: %s"
                % (obj.name, seed, 100.0 * fraction, side, sol["max_target_distance"] * metres, ratio,
                   (sol["upper_length"] + sol["lower_length"]) * metres, cause))
        if fraction > REACH_REFUSE_FRACTION:
            raise error("refusing to generate: " + what)
        warnings.append(what + "; those targets were clamped to full reach")
    return warnings


def _key_fk_switches(channels, arms, first_frame, last_frame):
    """Keys each arm's IK/FK switch (a generated Rigify rig's IK_FK on
    upper_arm_parent.L/.R) to FK, constant from the first to the last
    generated frame, so the keyed FK controls drive the arm. Returns
    ['bone["property"]'] keyed."""
    keyed = []
    for side in SIDES:
        switch = arms["switches"].get(side)
        if switch is None:
            continue
        path = 'pose.bones["%s"]["%s"]' % (bpy.utils.escape_identifier(switch["bone"]),
                                            bpy.utils.escape_identifier(switch["property"]))
        keyframes.write_fcurve(channels, path, 0, [first_frame, last_frame], [switch["fk_value"]] * 2,
                               group_name=switch["bone"], interpolation="CONSTANT")
        keyed.append('%s["%s"]' % (switch["bone"], switch["property"]))
    return keyed


# A hand counts as following when its evaluated pose (constraints applied)
# is within these of the IK's hand pose (head distance and rotation);
# checked at FOLLOW_SAMPLES frames spread over the generated range.
FOLLOW_TOLERANCE_M = 1e-3
FOLLOW_TOLERANCE_DEG = 0.5
FOLLOW_SAMPLES = 24


def _fit_allowance(arms, solution, reduce_info):
    """How far reduced or sparse keys may put each hand from the every-frame
    solution: (metres, degrees). The hand's orientation is the product of
    three bones' rotations, each within the fit's largest error; its head
    moves by at most the native wrist bound."""
    if not reduce_info:
        return 0.0, 0.0
    err = float(reduce_info["max_error_deg"])
    metres = rig.bone_map(arms["object"]).metres_per_unit
    bound = max(midimotion._core.generate.wrist_error_bound(err, err, float(solution[side]["upper_length"]),
                                                            float(solution[side]["lower_length"]))
                for side in SIDES)
    return bound * metres, 3.0 * err


def _role_index(side, part):
    """Where the bone of a side's 'upper_arm', 'forearm' or 'hand' stands in
    the mapped bones (rig.ROLES order)."""
    return rig.ROLES.index("%s_%s" % (side, part))


def check_hands_follow(scene, arms, solution, start_frame, reduce_info=None):
    """Evaluates the rig (constraints applied) at frames spread over the
    generated range and compares the mapped hand bones' pose matrices with
    the IK's (native ``check_follow``), allowing for what key reduction or
    sparse keys may change (``reduce_info``). Returns {side: dict of the
    check plus 'bone', 'metres_per_unit', 'tolerance_m', 'tolerance_deg' and
    'constraints' (what drives the bone, when it is not followed)}."""
    from . import armature_io

    obj = arms["object"]
    rest = arms["rest"]
    names = rest["names"]
    hand_index = [_role_index(side, "hand") for side in SIDES]
    upper_index = [_role_index(side, "upper_arm") for side in SIDES]
    hands = [names[i] for i in hand_index]
    # The upper arms' real parents: the hands are compared in their frames,
    # so a body the user animates under the arms does not count.
    parents = [rest["parent_names"][i] for i in upper_index]
    n = solution["left"]["wrist"].shape[0]
    index = np.unique(np.linspace(0, n - 1, min(FOLLOW_SAMPLES, n)).round().astype(np.int64))
    sampled = hands + [p for p in parents if p]
    matrices = armature_io.sample_bone_matrices(scene, obj, sampled, start_frame + index, armature_space=True)
    metres = rig.bone_map(obj).metres_per_unit
    extra_m, extra_deg = _fit_allowance(arms, solution, reduce_info)
    tol_m, tol_deg = FOLLOW_TOLERANCE_M + extra_m, FOLLOW_TOLERANCE_DEG + extra_deg
    out = {}
    for s, side in enumerate(SIDES):
        frames_parent = {}
        if parents[s]:
            assumed = solution[side]["parent_pose"]
            assumed = (np.asarray(assumed)[index] if assumed is not None
                       else np.repeat(rest["parent_pose"][upper_index[s]][None], index.size, axis=0))
            frames_parent = {"expected_parent": np.ascontiguousarray(assumed),
                             "evaluated_parent": np.ascontiguousarray(matrices[:, sampled.index(parents[s])])}
        check = dict(midimotion._core.generate.check_follow(
            np.ascontiguousarray(solution[side]["hand_matrix"][index]), np.ascontiguousarray(matrices[:, s]),
            tol_m / metres, tol_deg, **frames_parent))
        check["bone"] = hands[s]
        check["metres_per_unit"] = metres
        check["tolerance_m"], check["tolerance_deg"] = tol_m, tol_deg
        check["constraints"] = rig.driving_constraints(obj, hands[s]) if check["frames_off"] else []
        out[side] = check
    return out


def _follow_warnings(obj, checks):
    """Loud warnings for hands that do not follow the generated motion."""
    warnings = []
    for side, c in checks.items():
        if not c["frames_off"]:
            continue
        mm = 1000.0 * c["metres_per_unit"]
        cause = ("it is driven by constraints (%s), so its keys do not move it: map the bones an animator "
                 "animates (for a Rigify rig its FK controls; Detect Bones finds them)" % ", ".join(c["constraints"])
                 if c["constraints"] else "something else moves it (drivers, a parent's constraints or an "
                 "IK/FK switch not set to FK)")
        warnings.append("%s: the %s hand %r does NOT follow the generated motion: at %d of %d checked frames it is "
                        "more than %.0f mm or %.1f degrees off (up to %.0f mm, %.0f degrees); %s"
                        % (obj.name, side, c["bone"], c["frames_off"], c["frames"], c["tolerance_m"] * 1000.0,
                           c["tolerance_deg"], c["max_error"] * mm, c["max_angle_deg"], cause))
    return warnings


def _keyed_line(obj, arms, info):
    """What was keyed on the armature, for the report."""
    names = arms["rest"]["names"]
    convention = rig.bone_map(obj).convention
    what = "Rigify rig %r: keyed the FK controls" % obj.name if convention == "rigify_fk" else "%r: keyed" % obj.name
    line = "%s %s" % (what, ", ".join(names[1:]))
    if info["switched"]:
        line += "; %s = FK over frames %d-%d" % (", ".join(info["switched"]), info["first_frame"], info["last_frame"])
    return line


def _add_markers(scene, peak_times_s, start_frame, fps, prefix):
    """Timeline markers at the generated peaks ('L'/'R' plus the armature)."""
    count = 0
    if isinstance(peak_times_s, dict):
        items = peak_times_s.items()
    else:
        items = zip(SIDES, peak_times_s)
    for side, times in items:
        label = "%s %s" % (prefix, side[0].upper())
        for t in np.asarray(times, dtype=np.float64):
            scene.timeline_markers.new(label, frame=int(round(start_frame + t * fps)))
            count += 1
    return count


def _make_room(obj, layering):
    """Before the new Action is assigned: our own earlier layer goes (the
    NLA tracks of earlier variations; the active Action when it is ours is
    replaced by the assignment), and the user's Action is kept playing under
    ours ('LAYER': an unmuted NLA track below the generated arms) or kept
    safe on a muted stash track ('REPLACE': only the generated arms play)."""
    keyframes.remove_generated_tracks(obj)
    if layering == "LAYER":
        keyframes.layer_user_action(obj)
        keyframes.set_user_tracks_muted(obj, False)
    else:
        keyframes.stash_current_action(obj)
        keyframes.set_user_tracks_muted(obj, True)


def jobs(context, settings):
    """[(track index, armature object)] to generate: the performers list when
    it has any in use, else the chosen track on the active armature."""
    pairs = [(p.track, p.armature) for p in settings.performers if p.use and p.armature is not None]
    if pairs:
        return pairs
    obj = context.active_object
    if obj is None or obj.type != "ARMATURE":
        raise error("select an armature to dance, or add performers")
    return [(settings.track, obj)]


def _inputs(scene, settings):
    """The model, the song (its PropertyGroup and native Song) and the
    options Generate runs with."""
    from . import models, songs

    if not settings.model:
        raise error("choose a trained model", "model")
    model = models.load_model(scene, settings.model)
    song_pg = songs.find_song(scene, settings.song)
    if song_pg is None:
        raise error("no song named %r in this scene" % settings.song, "song")
    opts = {
        "speed": settings.speed,
        "wrist_exaggeration": settings.wrist_exaggeration,
        "reduce_keys": settings.reduce_keys,
        "tolerance_deg": settings.tolerance_deg,
        "interpolation": settings.interpolation,
        "sparse_keys": settings.sparse_keys,
        "fps": scene_fps(scene),
    }
    return model, song_pg, songs.load_song(song_pg), opts


def _plan(context, settings, model, song_pg, song, opts, warnings):
    """Every (track, armature, variation) solved and checked before anything
    is written, so a refusal leaves the file as it was. Returns
    [(track index, track, object, arms, k, solved)]."""
    scene = context.scene
    planned = []
    for track_index, obj in jobs(context, settings):
        if track_index < 0:
            track_index = chosen_track(song_pg, track_index)[0]
            track_index = -1 if track_index is None else track_index
        track_index, track = generation.song_track(song, track_index, "song '%s'" % song_pg.name)
        arms = rig_arms(obj)
        solved = solve_variations(scene, arms, model, track.notes, int(track.program), float(song.duration_s), opts,
                                  settings.seed, settings.variations, scene.frame_start)
        for k, one in enumerate(solved):
            warnings += _reach_guard(obj, settings.seed + k, one[2])
            planned.append((track_index, track, obj, arms, k, one))
    return planned


def _keys_summary(actions):
    """The report's words on the keys: sparse, reduced, or nothing."""
    reduced = [a["reduce"] for a in actions if a["reduce"]]
    if reduced and reduced[0].get("sparse"):
        per_curve = np.concatenate([np.asarray(r["per_curve"]) for r in reduced])
        return ("; sparse Bezier keys: %d of %d (keys per curve: median %d, %d to %d), largest error %.3f deg, "
                "at the hand %.2f mm" % (
                    sum(r["kept"] for r in reduced), sum(r["total"] for r in reduced), int(np.median(per_curve)),
                    int(per_curve.min()), int(per_curve.max()), max(r["max_error_deg"] for r in reduced),
                    max(r["hand_mm"] for r in reduced)))
    if reduced:
        kept = sum(r["kept"] for r in reduced)
        total = sum(r["total"] for r in reduced)
        return "; key reduction kept %d of %d keys (%.1f%%), largest error %.3f deg" % (
            kept, total, 100.0 * kept / max(total, 1), max(r["max_error_deg"] for r in reduced))
    return ""


def generate(context):
    """Runs Generate with the scene's settings (scene.midimotion_generate).
    Returns a report dict: 'summary' (one line), 'warnings', 'actions' and
    per action the numbers; the report (and its warnings) is also kept in
    settings.last_report for the panel."""
    scene = context.scene
    settings = scene.midimotion_generate
    model, song_pg, song, opts = _inputs(scene, settings)
    fps, start_frame = opts["fps"], scene.frame_start
    actions, warnings, markers, keyed = [], [], 0, []
    if settings.reduce_keys and not settings.sparse_keys and settings.interpolation == "BEZIER":
        warnings.append("reduced keys are written Linear, not Bezier: the tolerance holds for straight lines "
                        "between them; for Bezier keys within the tolerance use Sparse Keys")
    t_start = time.perf_counter()
    for track_index, track, obj, arms, k, solved in _plan(context, settings, model, song_pg, song, opts, warnings):
        if k == 0:
            _make_room(obj, settings.layering)
        opts["action_name"] = lambda s, ti=track_index: _action_name(song_pg.name, ti, settings.speed, s)
        channels, info = generate_variation(scene, arms, opts, solved, start_frame)
        info["first_frame"], info["last_frame"] = start_frame, start_frame + info["frames"] - 1
        if k == 0:
            keyframes.assign_action(obj, channels)
            info["follow"] = check_hands_follow(scene, arms, info["solution"], start_frame, info["reduce"])
            warnings += _follow_warnings(obj, info["follow"])
            keyed.append(_keyed_line(obj, arms, info))
            if settings.add_markers:
                markers += _add_markers(scene, info["peak_times_s"], start_frame, fps, obj.name)
        else:
            keyframes.push_to_nla(obj, channels, start_frame)
        info["armature"] = obj.name
        info["track"] = track_index
        actions.append(info)
    elapsed = time.perf_counter() - t_start
    keys = sum(a["keys"] for a in actions)
    summary = "Generated %d Action%s, %d keys in %.2f s" % (len(actions), "" if len(actions) == 1 else "s", keys, elapsed)
    summary += _keys_summary(actions)
    clamped = sum(a["unreachable"] for a in actions)
    if clamped:
        summary += "; %d wrist targets clamped to the arms' reach" % clamped
    if markers:
        summary += "; %d markers" % markers
    lines = [summary] + keyed + ["%s on %s" % (a["action"], a["armature"]) for a in actions[:6]]
    settings.last_report = "\n".join(lines + [WARNING_PREFIX + w for w in warnings])
    return {"summary": summary, "warnings": warnings, "actions": actions, "seconds": elapsed, "keys": keys}
