"""Access to the bundled ``midimotion`` package and error reporting for operators."""

import functools

from .. import midimotion  # noqa: F401  (the bundled package with its compiled core)
from ..midimotion import MidiMotionError


def report_errors(method):
    """Decorates an operator's execute/invoke/modal so that a MidiMotionError
    (or an OSError) becomes an error report and ``{'CANCELLED'}`` instead of a
    traceback. Other exceptions still propagate: they are bugs."""

    @functools.wraps(method)
    def wrapper(self, context, *args, **kwargs):
        try:
            return method(self, context, *args, **kwargs)
        except (MidiMotionError, OSError, ValueError) as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}

    return wrapper
