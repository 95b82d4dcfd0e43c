"""The package's errors: MidiMotionError built in Python with the native ones' attributes.

The native module raises ``MidiMotionError`` with ``kind`` (invalid_argument,
invalid_data, not_format, io, unsupported, device, ...), ``message``,
``path``, ``byte_offset``, ``line`` and ``field``. The pure-Python modules
raise the same class with the same attributes, built here:

* ``make_error``: an error at a place in a file or in data (``path``,
  ``line``, ``field``); ``str()`` is "<where>: <message>", as the native
  errors' are.
* ``argument_error``: an error in what a caller asked for; ``field`` names
  the argument or setting at fault and ``str()`` is the message alone.

[D] ``byte_offset`` is always -1: Python code here reads no bytes itself.
"""

from ._core import MidiMotionError


def make_error(message, kind="invalid_data", path="", field="", line=-1, say_where=True):
    """A MidiMotionError with the native attributes (kind, message, path,
    byte_offset, line, field). ``str()`` is "<where>: <message>" like theirs
    (where: path, "line N" when ``line`` >= 0, "field 'F'"), or the message
    alone when ``say_where`` is false."""
    where = []
    if path:
        where.append(str(path))
    if line is not None and line >= 0:
        where.append("line %d" % line)
    if field:
        where.append("field '%s'" % field)
    text = (", ".join(where) + ": " + message) if where and say_where else message
    err = MidiMotionError(text)
    err.kind = kind
    err.message = message
    err.path = str(path or "")
    err.byte_offset = -1
    err.line = line if line is not None else -1
    err.field = field or ""
    return err


def argument_error(message, field="", kind="invalid_argument"):
    """A MidiMotionError about a caller's argument or setting ``field``;
    ``str()`` is ``message`` alone."""
    return make_error(message, kind=kind, field=field, say_where=False)
