"""Background jobs: one native computation on its own thread, polled from
the UI thread by a modal operator (see ``ops/background.py``).

A job has ``step``/``total`` (its progress), ``done``, ``result`` and
``failure`` (the exception the computation raised, handed to the UI thread,
which reports it); ``cancel()`` makes the next progress call return False,
which the native code takes as "stop". Subclasses set ``step``/``total`` in
their ``__init__`` and compute ``result`` in ``_work()``, passing
``self._progress`` (or a wrapper that calls ``_keep_going()``) as the
native progress callback.
"""

import threading


class BackgroundJob:
    thread_name = "midimotion-job"

    def __init__(self, prepared):
        self.prepared = prepared
        self.step, self.total = 0, 1
        self.result = None
        self.failure = None
        self._cancel = threading.Event()
        self._thread = None

    def _work(self):
        raise NotImplementedError

    def _keep_going(self):
        return not self._cancel.is_set()

    def _run(self):
        try:
            self._work()
        except Exception as exc:  # handed to the UI thread, which reports it
            self.failure = exc

    def start(self):
        self._thread = threading.Thread(target=self._run, name=self.thread_name, daemon=True)
        self._thread.start()
        return self

    def run(self):
        """Synchronously, on the calling thread (scripts and tests)."""
        self._run()
        return self

    def cancel(self):
        self._cancel.set()

    @property
    def cancelled(self):
        return self._cancel.is_set()

    @property
    def done(self):
        return self._thread is None or not self._thread.is_alive()

    @property
    def fraction(self):
        return min(1.0, self.step / float(self.total))

    def join(self, timeout=None):
        if self._thread is not None:
            self._thread.join(timeout)
