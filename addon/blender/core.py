"""What every add-on module shares: the bundled ``midimotion`` package, the
add-on's errors and their reporting by operators, and the scene's frame rate.

``from .. import midimotion`` is the package staged inside the add-on (see
addon/README.md): native/python/midimotion plus its compiled ``_core``."""

import functools

from .. import midimotion  # noqa: F401  (the bundled package with its compiled core)
from ..midimotion import MidiMotionError
from ..midimotion.errors import argument_error

# Lines of a kept report (Generate's last_report, Train's status) that are
# warnings start with this; the panels show them with a warning icon until
# the next run.
WARNING_PREFIX = "Warning: "


def error(message, field="", kind="invalid_argument"):
    """The add-on's error: a MidiMotionError with the native attributes, its
    ``kind`` (invalid_argument unless told) and ``field`` (the setting or
    argument at fault, "" when none); ``str()`` is ``message`` alone, which
    report_errors shows. Errors at a place in a file use the package's
    ``midimotion.errors.make_error``."""
    return argument_error(message, field=field, kind=kind)


def unique_name(names, wanted):
    """``wanted``, or the first of "wanted.002", "wanted.003"... (Blender's
    own numbering) that is not among ``names``."""
    names = set(names)
    if wanted not in names:
        return wanted
    n = 2
    while "%s.%03d" % (wanted, n) in names:
        n += 1
    return "%s.%03d" % (wanted, n)


def scene_fps(scene):
    """The scene's frame rate, frames per second: fps / fps_base (an
    fps_base of 0 counts as 1)."""
    return scene.render.fps / (scene.render.fps_base or 1.0)


def report_errors(method):
    """Decorates an operator's execute/invoke/modal so that a MidiMotionError
    (or an OSError or ValueError) becomes an error report and ``{'CANCELLED'}``
    instead of a traceback. Other exceptions still propagate: they are bugs.

    Blender checks the argument count of ``invoke`` and ``modal`` (self,
    context, event) and of ``execute`` (self, context), so the wrapper keeps
    the wrapped method's exact arity rather than taking ``*args``."""

    def _guard(self, call):
        try:
            return call()
        except (MidiMotionError, OSError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}

    arity = method.__code__.co_argcount
    if arity == 2:
        @functools.wraps(method)
        def wrapper(self, context):
            return _guard(self, lambda: method(self, context))
    elif arity == 3:
        @functools.wraps(method)
        def wrapper(self, context, event):
            return _guard(self, lambda: method(self, context, event))
    else:
        raise TypeError("report_errors wraps (self, context) or (self, context, event) methods, "
                        "not %s with %d arguments" % (method.__name__, arity))
    return wrapper
