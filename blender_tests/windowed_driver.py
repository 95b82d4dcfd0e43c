"""The plumbing of the drivers that windowed.py runs in a windowed Blender
(train_modal_driver.py, midi_record_modal_driver.py, pose_map_modal_driver.py).

A driver makes one ``Session``: its record (``results``, written atomically
to RESULTS.json by ``write()``; times are ``now()``, seconds since the
session began), and ``start()``, which installs and enables the add-on,
runs the driver's own setup, and registers the steps of its flow (a
generator: each value is the pause, in seconds, before the next step) as a
``bpy.app.timers`` callback, with a watchdog and optionally a separate
ticking timer. Blender's event loop runs between steps as usual.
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
