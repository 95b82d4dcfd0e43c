"""Builds the sample rigs of MIDI Motion, reproducibly, from nothing.

    blender -b --factory-startup --python sample_rigs/make_rigs.py -- OUTDIR

writes ``OUTDIR/metarig_dancer.blend`` and ``OUTDIR/mixamo_dancer.blend``
(each holds one armature with a simple skinned mesh; see README.md for the
bone names, proportions and rotation modes). Every number is fixed in this
file, so two runs give the same rigs. Other scripts (the demo, the tests)
import this file and call :func:`build` to get a rig in the current scene.

Blender's armature convention is used throughout: the character faces -Y,
its left is +X and up is +Z; lengths are metres.
"""

import math
import os
import sys

import bpy
from mathutils import Matrix, Vector

# --------------------------------------------------------------------------
# Rig descriptions. Each bone: name -> (parent, head, tail, roll in degrees,
# rotation mode, mesh part). A mesh part is (shape, radius at head, radius at
# tail) with shape "box" or "tube", or None for no mesh.


def _arm_chain(side, names, shoulder_in, shoulder_out, lengths, direction, elbow_back, modes, rolls, radii):
    """Bones of one arm from the clavicle to the hand, mirrored by ``side``
    (+1 left, -1 right). ``direction`` is the left arm's unit direction from
    the shoulder joint; ``elbow_back`` moves the elbow backwards (+Y) so that
    the rest arm is slightly bent and its plane well defined."""
    sx = float(side)
    d = Vector((direction[0] * sx, direction[1], direction[2])).normalized()
    shoulder = Vector((shoulder_out[0] * sx, shoulder_out[1], shoulder_out[2]))
    elbow = shoulder + d * lengths[0] + Vector((0.0, elbow_back, 0.0))
    # Keep the upper arm's length exact after the backwards nudge.
    elbow = shoulder + (elbow - shoulder).normalized() * lengths[0]
    wrist = elbow + d * lengths[1]
    fingertip = wrist + d * lengths[2]
    clav_head = Vector((shoulder_in[0] * sx, shoulder_in[1], shoulder_in[2]))
    clav, upper, fore, hand = names
    roll_sign = sx  # mirrored rolls, as Blender's symmetrize does
    return [
        (clav, "chest", clav_head, shoulder, rolls[0] * roll_sign, modes[0], ("box", radii[0], radii[0])),
        (upper, clav, shoulder, elbow, rolls[1] * roll_sign, modes[1], ("tube", radii[1], radii[2])),
        (fore, upper, elbow, wrist, rolls[2] * roll_sign, modes[2], ("tube", radii[2], radii[3])),
        (hand, fore, wrist, fingertip, rolls[3] * roll_sign, modes[3], ("hand", radii[3], radii[3])),
    ]


def _metarig():
    """Upper-body humanoid with Rigify metarig names, A-pose, all quaternions."""
    z0 = 1.00
    spine = [
        ("spine", None, (0, 0.015, z0), (0, 0.01, z0 + 0.11), 0, "QUATERNION", ("box", 0.15, 0.14)),
        ("spine.001", "spine", (0, 0.01, z0 + 0.11), (0, 0.005, z0 + 0.23), 0, "QUATERNION", ("box", 0.14, 0.14)),
        ("spine.002", "spine.001", (0, 0.005, z0 + 0.23), (0, 0.0, z0 + 0.35), 0, "QUATERNION", ("box", 0.14, 0.16)),
        ("spine.003", "spine.002", (0, 0.0, z0 + 0.35), (0, 0.0, z0 + 0.49), 0, "QUATERNION", ("box", 0.16, 0.17)),
        ("spine.004", "spine.003", (0, 0.0, z0 + 0.49), (0, -0.01, z0 + 0.56), 0, "QUATERNION", ("tube", 0.05, 0.05)),
        ("spine.005", "spine.004", (0, -0.01, z0 + 0.56), (0, -0.015, z0 + 0.62), 0, "QUATERNION", ("tube", 0.05, 0.05)),
        ("spine.006", "spine.005", (0, -0.015, z0 + 0.62), (0, -0.015, z0 + 0.84), 0, "QUATERNION", ("head", 0.10, 0.10)),
    ]
    a = math.radians(40.0)  # A-pose: arms 40 degrees below horizontal
    direction = (math.cos(a), 0.0, -math.sin(a))
    bones = list(spine)
    for side, suffix in ((1, ".L"), (-1, ".R")):
        bones += _arm_chain(
            side,
            ("shoulder" + suffix, "upper_arm" + suffix, "forearm" + suffix, "hand" + suffix),
            shoulder_in=(0.02, -0.02, z0 + 0.44), shoulder_out=(0.18, 0.01, z0 + 0.44),
            lengths=(0.29, 0.26, 0.18), direction=direction, elbow_back=0.03,
            modes=("QUATERNION",) * 4, rolls=(0.0, 0.0, 0.0, 0.0),
            radii=(0.045, 0.048, 0.04, 0.032))
    # The clavicles hang off the chest bone.
    bones = [(n, "spine.003" if p == "chest" else p, h, t, r, m, s) for (n, p, h, t, r, m, s) in bones]
    return {
        "name": "MetarigDancer",
        "file": "metarig_dancer.blend",
        "bones": bones,
        "skin": (0.86, 0.68, 0.55, 1.0),
        "shirt": (0.15, 0.35, 0.75, 1.0),
    }


def _mixamo():
    """Mixamo names, shorter torso, longer arms, T-pose, mixed rotation modes
    (upper arms Euler XYZ, forearms Euler YZX, hands quaternion) and rolled
    arm bones, so that mapping and retargeting are tested on unlike rigs."""
    p = "mixamorig:"
    z0 = 0.95
    spine = [
        (p + "Hips", None, (0, 0.0, z0), (0, 0.0, z0 + 0.08), 0, "QUATERNION", ("box", 0.16, 0.15)),
        (p + "Spine", p + "Hips", (0, 0.0, z0 + 0.08), (0, 0.0, z0 + 0.17), 0, "QUATERNION", ("box", 0.15, 0.15)),
        (p + "Spine1", p + "Spine", (0, 0.0, z0 + 0.17), (0, 0.0, z0 + 0.26), 0, "QUATERNION", ("box", 0.15, 0.17)),
        (p + "Spine2", p + "Spine1", (0, 0.0, z0 + 0.26), (0, 0.0, z0 + 0.37), 0, "QUATERNION", ("box", 0.17, 0.18)),
        (p + "Neck", p + "Spine2", (0, 0.0, z0 + 0.37), (0, -0.01, z0 + 0.46), 0, "QUATERNION", ("tube", 0.055, 0.05)),
        (p + "Head", p + "Neck", (0, -0.01, z0 + 0.46), (0, -0.01, z0 + 0.68), 0, "QUATERNION", ("head", 0.11, 0.11)),
    ]
    bones = list(spine)
    for side, word in ((1, "Left"), (-1, "Right")):
        bones += _arm_chain(
            side,
            (p + word + "Shoulder", p + word + "Arm", p + word + "ForeArm", p + word + "Hand"),
            shoulder_in=(0.03, 0.0, z0 + 0.33), shoulder_out=(0.16, 0.0, z0 + 0.33),
            lengths=(0.32, 0.295, 0.20), direction=(1.0, 0.0, 0.0), elbow_back=0.02,
            modes=("QUATERNION", "XYZ", "YZX", "QUATERNION"), rolls=(0.0, 90.0, -35.0, 180.0),
            radii=(0.05, 0.05, 0.042, 0.034))
    bones = [(n, p + "Spine2" if par == "chest" else par, h, t, r, m, s) for (n, par, h, t, r, m, s) in bones]
    return {
        "name": "MixamoDancer",
        "file": "mixamo_dancer.blend",
        "bones": bones,
        "skin": (0.55, 0.38, 0.28, 1.0),
        "shirt": (0.20, 0.55, 0.30, 1.0),
    }


RIGS = {"metarig": _metarig, "mixamo": _mixamo}


# --------------------------------------------------------------------------
# Mesh parts: small closed prisms around a bone, one vertex group each.


def _frame(head, tail):
    """An orthonormal frame with its y axis along the bone (head -> tail)."""
    y = (tail - head).normalized()
    ref = Vector((0.0, 0.0, 1.0)) if abs(y.z) < 0.9 else Vector((0.0, 1.0, 0.0))
    x = ref.cross(y).normalized()
    z = x.cross(y).normalized()
    return x, y, z


def _prism(head, tail, r0, r1, sides, squash=1.0, rotate=0.0):
    """Vertices and faces of a closed prism from head to tail with ring radii
    r0 and r1; ``squash`` scales the rings along the frame's z axis."""
    x, _, z = _frame(head, tail)
    verts, faces = [], []
    for centre, r in ((head, r0), (tail, r1)):
        for k in range(sides):
            a = rotate + 2.0 * math.pi * k / sides
            verts.append(centre + x * (r * math.cos(a)) + z * (r * squash * math.sin(a)))
    for k in range(sides):
        k1 = (k + 1) % sides
        faces.append((k, k1, sides + k1, sides + k))
    faces.append(tuple(reversed(range(sides))))
    faces.append(tuple(range(sides, 2 * sides)))
    return verts, faces


def _part(shape, head, tail, r0, r1):
    if shape == "box":
        return _prism(head, tail, r0 * math.sqrt(2.0), r1 * math.sqrt(2.0), 4, squash=0.6, rotate=math.pi / 4)
    if shape == "tube":
        return _prism(head, tail, r0, r1, 10)
    if shape == "hand":  # a flat paddle: thin across the palm
        return _prism(head, tail, r0 * 1.8, r1 * 1.6, 8, squash=0.3)
    if shape == "head":
        return _prism(head, tail, r0 * 0.8, r1 * 0.9, 12)
    raise ValueError("unknown mesh part %r" % shape)


def build(kind="metarig", scene=None, collection=None):
    """Builds one sample rig into ``scene`` (default: the context's) and
    returns the armature object; the mesh is its child with an Armature
    modifier and one vertex group per bone (rigid weights, so each part
    follows its bone exactly)."""
    desc = RIGS[kind]()
    scene = scene or bpy.context.scene
    collection = collection or scene.collection
    name = desc["name"]

    arm_data = bpy.data.armatures.new(name)
    arm_data.display_type = "OCTAHEDRAL"
    rig = bpy.data.objects.new(name, arm_data)
    rig.show_in_front = True
    collection.objects.link(rig)

    # Edit bones need edit mode on an active object.
    view_layer = bpy.context.view_layer
    prev_active = view_layer.objects.active
    view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    for bname, parent, head, tail, roll, _mode, _part_desc in desc["bones"]:
        eb = arm_data.edit_bones.new(bname)
        eb.head = Vector(head)
        eb.tail = Vector(tail)
        eb.roll = math.radians(roll)
        if parent:
            eb.parent = arm_data.edit_bones[parent]
            eb.use_connect = (Vector(eb.parent.tail) - Vector(head)).length < 1e-6
    bpy.ops.object.mode_set(mode="OBJECT")
    for bname, _p, _h, _t, _r, mode, _s in desc["bones"]:
        rig.pose.bones[bname].rotation_mode = mode

    # The mesh, one closed part per bone.
    verts, faces, groups, mats = [], [], [], []
    for bname, _p, head, tail, _r, _m, part in desc["bones"]:
        if part is None:
            continue
        v, f = _part(part[0], Vector(head), Vector(tail), part[1], part[2])
        base = len(verts)
        verts += [tuple(p) for p in v]
        faces += [tuple(base + i for i in face) for face in f]
        groups.append((bname, range(base, base + len(v))))
        is_skin = part[0] in ("hand", "head") or bname.endswith(("Neck", "spine.004", "spine.005")) \
            or "Fore" in bname or "forearm" in bname
        mats += [0 if is_skin else 1] * len(f)
    mesh = bpy.data.meshes.new(name + "Mesh")
    mesh.from_pydata(verts, [], faces)
    mesh.update()
    for label, colour in (("skin", desc["skin"]), ("shirt", desc["shirt"])):
        mat = bpy.data.materials.new("%s_%s" % (name, label))
        mat.diffuse_color = colour
        mesh.materials.append(mat)
    mesh.polygons.foreach_set("material_index", mats)
    body = bpy.data.objects.new(name + "Body", mesh)
    collection.objects.link(body)
    body.parent = rig
    for bname, idx in groups:
        vg = body.vertex_groups.new(name=bname)
        vg.add(list(idx), 1.0, "REPLACE")
    mod = body.modifiers.new("Armature", "ARMATURE")
    mod.object = rig
    view_layer.objects.active = prev_active if prev_active else rig
    return rig


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out = os.path.abspath(argv[0] if argv else "sample_rigs_out")
    os.makedirs(out, exist_ok=True)
    for kind in ("metarig", "mixamo"):
        bpy.ops.wm.read_homefile(use_empty=True)
        rig = build(kind)
        path = os.path.join(out, RIGS[kind]()["file"])
        bpy.ops.wm.save_as_mainfile(filepath=path, compress=False)
        print("sample rig %s: %d bones -> %s" % (rig.name, len(rig.data.bones), path))


if __name__ == "__main__":
    main()
