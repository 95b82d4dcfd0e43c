"""The plumbing of the drivers that windowed.py runs in a windowed Blender
(train_modal_driver.py, midi_record_modal_driver.py, pose_map_modal_driver.py).

A driver makes one ``Session``: its record (``results``, written atomically
to RESULTS.json by ``write()``; times are ``now()``, seconds since the
session began), and ``start()``, which installs and enables the add-on,
runs the driver's own setup, and registers the steps of its flow (a
generator: each value is the pause, in seconds, before the next step) as a
``bpy.app.timers`` callback, with a watchdog and optionally a separate
ticking timer. Blender's event loop runs between steps as usual. Also
shared by the drivers: ``window()``, ``press_in_view3d(kind)`` (a simulated
key or button over the 3D View) and ``spy_operator(cls, record)`` (what a
modal operator returned, into the scenario's record).
Exit status: 0 when the flow ran (it ends by quitting Blender), 1 when the
setup or a step raised (``error`` says where), 2 when the watchdog stopped
a stuck run (``watchdog``).
"""

import json
import os
import sys
import time
import traceback

import bpy

from addon_install import install_and_enable


class Session:
    def __init__(self, results_path, **extra):
        """`extra`: the driver's own fields of the record (e.g. ticks=[])."""
        self.path = results_path
        self.t0 = time.monotonic()
        self.results = {"blender": bpy.app.version_string, "scenarios": {}}
        self.results.update(extra)
        self.results.update(error=None, watchdog=False, ran=[])
        self.tick_s = None

    def now(self):
        return round(time.monotonic() - self.t0, 4)

    def write(self):
        tmp = self.path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(self.results, f, indent=1)
        os.replace(tmp, self.path)

    def _fail(self, error, status):
        self.results["error"] = error
        self.write()
        sys.exit(status)

    def _watchdog(self):
        self.results["watchdog"] = True
        self.write()
        sys.exit(2)

    def _tick(self):
        self.results["ticks"].append(self.now())
        return self.tick_s

    def _steps(self, steps, where):
        def step():
            try:
                return next(steps)
            except StopIteration:
                return None
            except Exception:
                self._fail("%s (%s)" % (traceback.format_exc(), where()), 1)
        return step

    def start(self, addon_zip, flow, watchdog_s, setup=None, tick_s=None, where=lambda: ""):
        """Installs the add-on, calls setup(), then runs flow() from a timer.
        With tick_s, a separate timer appends now() to results['ticks'] every
        tick_s (gaps show a blocked UI thread). where() names the place of a
        failing step (e.g. its scenario). The timers are persistent: they
        survive a file load."""
        try:
            install_and_enable(addon_zip)
            if setup is not None:
                setup()
        except Exception:
            self._fail(traceback.format_exc(), 1)
        if tick_s is not None:
            self.tick_s = tick_s
            bpy.app.timers.register(self._tick, first_interval=tick_s, persistent=True)
        bpy.app.timers.register(self._watchdog, first_interval=watchdog_s, persistent=True)
        bpy.app.timers.register(self._steps(flow(), where), first_interval=0.5, persistent=True)


def window():
    """The windowed Blender's first window."""
    return bpy.context.window_manager.windows[0]


def press_in_view3d(kind):
    """A simulated press and release of `kind` ("ESC", "RIGHTMOUSE", ...) over the 3D View's centre."""
    area = next(a for a in window().screen.areas if a.type == "VIEW_3D")
    x, y = area.x + area.width // 2, area.y + area.height // 2
    window().event_simulate(kind, "PRESS", x=x, y=y)
    window().event_simulate(kind, "RELEASE", x=x, y=y)


def spy_operator(cls, record, events=(("ESC", "esc_returned"),)):
    """Wraps a modal operator class so that record() (the scenario's record)
    notes what it returned: 'invoke_returned'; for each event type of
    `events` ((type, key) pairs), [value, returned...] under key; and, when
    it ends, 'modal_returned' and 'timer_removed' (its _timer is None)."""
    invoke, modal = cls.invoke, cls.modal
    keys = dict(events)

    def spied_invoke(self, context, event):
        result = invoke(self, context, event)
        record()["invoke_returned"] = sorted(result)
        return result

    def spied_modal(self, context, event):
        result = modal(self, context, event)
        if event.type in keys:
            record().setdefault(keys[event.type], []).append([event.value] + sorted(result))
        if result & {"FINISHED", "CANCELLED"}:
            record()["modal_returned"] = sorted(result)
            record()["timer_removed"] = self._timer is None
        return result

    cls.invoke, cls.modal = spied_invoke, spied_modal
