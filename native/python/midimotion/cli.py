"""The ``midimotion`` command line.

Each sub-command lives in its own module under ``midimotion/commands/`` and
defines ``register(subparsers)``, which adds its parser and sets
``func(args) -> int`` as the parser's default. Every failure (errors from
the native core, bad values, files that cannot be opened, memory running
out) is printed as one line, "midimotion: error: ...", and exits with status
2; nothing prints a traceback.
"""

import argparse
import importlib
import pkgutil
import sys

from . import MidiMotionError, __version__
from . import commands as _commands


class _Parser(argparse.ArgumentParser):
    """Usage errors are one line too (the usage is one --help away)."""

    def error(self, message):
        self.exit(2, "%s: error: %s (see '%s --help')\n" % (self.prog, message, self.prog))


def build_parser():
    parser = _Parser(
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
    except KeyboardInterrupt:
        print("midimotion: interrupted", file=sys.stderr)
        return 130
    except SystemExit as exc:
        if isinstance(exc.code, str):  # a command's own one-line message
            return _fail(exc.code[len("midimotion: error: "):] if exc.code.startswith("midimotion: error: ")
                         else exc.code)
        raise
    except BaseException as exc:  # noqa: B902 (every failure is one line)
        return _fail(describe_error(exc, args))


def describe_error(exc, args=None):
    """One line for any exception: the core's errors and OSError already name
    their file; the rest get the command and the exception's kind."""
    if isinstance(exc, (MidiMotionError, OSError)):
        return str(exc)
    command = getattr(args, "command", None) or "midimotion"
    if isinstance(exc, MemoryError):
        return "%s: out of memory (%s)" % (command, str(exc) or "the input asks for more than this machine has")
    if isinstance(exc, ValueError):
        return "%s: %s" % (command, exc)
    return "%s: %s: %s" % (command, type(exc).__name__, exc)


def _fail(message):
    print("midimotion: error: %s" % " ".join(str(message).split()), file=sys.stderr)
    return 2
