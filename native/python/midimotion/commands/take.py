"""``midimotion take CLIP -o TAKE.csv``: a skeletal clip as a CSV take.

Reads a BVH file, or an Acclaim AMC with its ASF skeleton (``--asf``), finds
the arm joints (or uses the ones given), computes each hand's path in the
performer's body frame (SPEC 1.2, metres) at ``--fps`` and writes the CSV
take. Prints what it detected: naming convention, joints, frames, duration,
units and arm lengths.
"""

import os
import sys

from .. import _core
from .._core import io as _io
from ..roles import JOINT_MAP_ROLES

# The roles in the native joint map's order: the options, the output and the CSV metadata list them so.
ROLES = JOINT_MAP_ROLES


def register(subparsers):
    p = subparsers.add_parser("take", help="convert a BVH or ASF/AMC clip into a CSV take",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("clip", metavar="CLIP", help="a .bvh file, or an .amc file with --asf")
    p.add_argument("-o", "--output", metavar="TAKE.csv", help="the CSV take to write (default: CLIP with .csv)")
    p.add_argument("--asf", metavar="SKELETON.asf", help="the ASF skeleton of an AMC clip")
    p.add_argument("--fps", type=float, default=60.0, help="frame rate of the take (default 60)")
    p.add_argument("--clip-fps", type=float, default=0.0,
                   help="capture rate of an AMC clip (default 120, as CMU), or override a BVH's Frame Time")
    p.add_argument("--metres-per-unit", type=float, default=0.0,
                   help="file units in metres (default: detected; see 'units' in the output)")
    for role in ROLES:
        p.add_argument("--" + role.replace("_", "-"), metavar="JOINT", help="the %s joint (default: detected)" % role)
    p.add_argument("--joints", metavar="ROLE=JOINT,...", help="joint roles in one option, e.g. chest=Spine2,left_hand=LHand")
    p.add_argument("--dry-run", action="store_true", help="print what was detected, write nothing")
    p.set_defaults(func=run)


def _joints(args):
    given = {}
    if args.joints:
        for item in args.joints.split(","):
            if not item.strip():
                continue
            key, sep, value = item.partition("=")
            key = key.strip().replace("-", "_")
            if not sep or key not in ROLES:
                raise SystemExit("midimotion: error: --joints expects ROLE=JOINT pairs with roles %s, got '%s'"
                                 % (", ".join(ROLES), item))
            given[key] = value.strip()
    for role in ROLES:
        value = getattr(args, role)
        if value:
            given[role] = value
    return given


def load_clip(path, asf=None, clip_fps=0.0, metres_per_unit=0.0):
    """A Clip from a BVH, or an AMC with its ASF (path or Asf)."""
    if path.lower().endswith(".amc") or asf:
        if not asf:
            raise SystemExit("midimotion: error: %s is an AMC clip: give its skeleton with --asf" % path)
        skeleton = _io.read_asf(asf, metres_per_unit) if isinstance(asf, str) else asf
        return _io.read_amc(path, skeleton, clip_fps or 120.0)
    clip = _io.read_bvh(path, metres_per_unit)
    if clip_fps:
        clip.frame_time = 1.0 / clip_fps
    return clip


def run(args, out=None):
    out = out or sys.stdout
    _core.check_frame_rate(args.fps, "--fps")
    if args.clip_fps:
        _core.check_frame_rate(args.clip_fps, "--clip-fps")
    clip = load_clip(args.clip, args.asf, args.clip_fps, args.metres_per_unit)
    joints = _io.resolve_arm_joints(clip.skeleton.names, _joints(args))
    take = _io.extract_take(clip, joints, args.fps)
    w = out.write
    w("%s: %d frames at %.6g fps (%.3f s), %d joints\n" % (args.clip, clip.frames, clip.fps, clip.duration_s,
                                                        len(clip.skeleton.names)))
    w("units: %.6g m per unit (%s)\n" % (clip.skeleton.metres_per_unit, clip.skeleton.units_note))
    w("convention: %s\n" % joints["convention"])
    for role in ROLES:
        w("  %-16s %s\n" % (role, joints[role]))
    w("take: %d frames at %.6g fps (%.3f s); arm lengths left %.3f m, right %.3f m\n"
      % (take.frames, take.fps, take.duration_s, take.left_arm_length, take.right_arm_length))
    for warning in clip.warnings:
        w("warning: %s\n" % warning["text"])
    if args.dry_run:
        return 0
    output = args.output or os.path.splitext(args.clip)[0] + ".csv"
    metadata = {"convention": joints["convention"]}
    for role in ROLES:
        metadata[role] = joints[role]
    if args.asf:
        metadata["skeleton"] = os.path.basename(args.asf)
    take.source = os.path.basename(args.clip)
    _io.write_take_csv(output, take, metadata)
    w("wrote %s\n" % output)
    return 0
