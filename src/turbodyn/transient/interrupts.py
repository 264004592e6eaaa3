"""Deferred interrupts: signals that stop a run-up at the next safe point.

A signal handler runs between any two Python bytecodes, so a KeyboardInterrupt (or a process
ended by SIGTERM) can land in the middle of updating the sample buffer or the file. Within
`DeferredInterrupts(signals)` the given signals only record themselves (`received`); the
run-up loop (`transient.runup.run_up`) looks at the record at its safe points (between chunks,
after the samples of a chunk are in the buffer and in the file, and after `progress`) and then
ends the run with status 'interrupted'. The compiled chunk itself cannot be interrupted, so
the response time is at most one chunk (about `chunk_wall_s`, 0.2 s by default) plus the time
to compute and write one block of samples.

Handlers can only be installed from the main thread; elsewhere (`active` False) nothing is
installed, and signals act as they would without the context (CPython delivers them to the
main thread anyway). The previous handlers are restored on exit.
"""
from __future__ import annotations

import logging
import signal
import threading

log = logging.getLogger(__name__)

#: the signals the `turbodyn runup` command turns into an orderly stop
TERMINATING = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP")
                    if hasattr(signal, n))


def signal_name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:
        return f"signal {signum}"


class DeferredInterrupts:
    """Context manager: the given signals set `received` instead of acting at once.

    Parameters
    ----------
    signals : sequence of int
        Signal numbers (default SIGINT only). An empty sequence installs nothing.
    repeat_raises : bool
        A second SIGINT while the first one waits raises KeyboardInterrupt at once (press
        Ctrl-C twice to stop without waiting for the safe point). Other signals never do.

    Attributes
    ----------
    received : int or None
        The first signal received inside the context (later ones are counted in `count`).
    active : bool
        Whether the handlers are installed (main thread only).
    """

    def __init__(self, signals=(signal.SIGINT,), repeat_raises: bool = True):
        self.signals = tuple(int(s) for s in signals)
        self.repeat_raises = bool(repeat_raises)
        self.received: int | None = None
        self.count = 0
        self.active = False
        self._previous: dict[int, object] = {}

    def _handler(self, signum, frame) -> None:  # noqa: ARG002 - the signal module's signature
        # only assignments: nothing here can be left half done by a second signal
        first = self.received is None
        if first:
            self.received = signum
        self.count += 1
        if not first and signum == signal.SIGINT and self.repeat_raises:
            # Ctrl-C pressed again while waiting for the safe point (e.g. a long set-up):
            # act at once, as without the context (the sample sink commits whole blocks, and
            # the file's record count follows its records, so both stay consistent)
            raise KeyboardInterrupt

    def __enter__(self) -> DeferredInterrupts:
        if not self.signals or threading.current_thread() is not threading.main_thread():
            if self.signals:
                log.debug("not in the main thread: signals are not deferred")
            return self
        try:
            for s in self.signals:
                self._previous[s] = signal.signal(s, self._handler)
        except (ValueError, OSError):  # pragma: no cover - e.g. an embedded interpreter
            self._restore()
            return self
        self.active = True
        return self

    def _restore(self) -> None:
        for s, h in self._previous.items():
            signal.signal(s, h if h is not None else signal.SIG_DFL)
        self._previous = {}

    def __exit__(self, *exc) -> None:
        if self.active:
            self._restore()
            self.active = False

    @property
    def name(self) -> str | None:
        """Name of the received signal ('SIGTERM'), None if none arrived."""
        return None if self.received is None else signal_name(self.received)
