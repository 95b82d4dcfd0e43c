"""Access to the bundled ``midimotion`` package and error reporting for operators."""

import functools

from .. import midimotion  # noqa: F401  (the bundled package with its compiled core)
from ..midimotion import MidiMotionError

# Lines of a kept report (Generate's last_report, Train's status) that are
# warnings start with this; the panels show them with a warning icon until
# the next run.
WARNING_PREFIX = "Warning: "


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
