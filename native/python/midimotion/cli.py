"""The ``midimotion`` command line.

Each sub-command lives in its own module under ``midimotion/commands/`` and
defines ``register(subparsers)``, which adds its parser and sets
``func(args) -> int`` as the parser's default. Errors from the native core
(MidiMotionError) are printed as one clear line and exit with status 2.
"""

import argparse
import importlib
import pkgutil
import sys

from . import MidiMotionError, __version__
from . import commands as _commands


def build_parser():
    parser = argparse.ArgumentParser(
        prog="midimotion",
        description="MIDI Motion: learn arm motion to music by example, and dance to new music.",
    )
    parser.add_argument("--version", action="version", version="midimotion " + __version__)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(_commands.__path__), key=lambda i: i.name):
        module = importlib.import_module(_commands.__name__ + "." + info.name)
        module.register(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 1
    try:
        return int(args.func(args) or 0)
    except MidiMotionError as exc:
        print("midimotion: error: %s" % exc, file=sys.stderr)
        return 2
    except OSError as exc:
        print("midimotion: error: %s" % exc, file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("midimotion: interrupted", file=sys.stderr)
        return 130
