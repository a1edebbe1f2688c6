"""Ctrl-C during a render: KeyboardInterrupt within about 100 ms, not after the whole frame.

The render runs on its own thread with the GIL released; the calling thread
checks for signals every 10 ms and, when a handler raises, sets the render's
cancel flag (RenderOptions::cancel), which stops it between tiles."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import sdfmarch

# A frame the scalar renderer spends tens of seconds on (of 32 x 32 tiles of
# 9 rays a pixel, each well under 100 ms).
BIG = dict(width=2048, height=2048, aa=3, isa="scalar")


def _interrupt_after(seconds):
    sent = {}

    def fire():
        sent["at"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    t = threading.Timer(seconds, fire)
    t.start()
    return t, sent


@pytest.mark.parametrize("threads", [1, 0])
def test_ctrl_c_stops_a_render_at_once(threads):
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    timer, sent = _interrupt_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        sdfmarch.render("hero", threads=threads, **BIG)
    end = time.monotonic()
    timer.join()
    # Measured about 20 ms on an idle machine; 1 s leaves room for a loaded one
    # and is still 30x less than the render takes.
    assert end - sent["at"] < 1.0, "KeyboardInterrupt %.3f s after SIGINT" % (end - sent["at"])
    assert end - start < 2.0
    # The module is usable at once and renders as before.
    a = sdfmarch.render("hero", width=32, height=18)
    b = sdfmarch.render("hero", width=32, height=18)
    assert np.array_equal(a.rgba, b.rgba)


def test_ctrl_c_stops_a_compare():
    timer, sent = _interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        # Seconds of scalar work on both sides, with records of a modest size (37 MB a side).
        sdfmarch.compare("hero", width=960, height=540, ao_samples=64, threads=1, isa_a="scalar", isa_b="scalar")
    end = time.monotonic()
    timer.join()
    assert end - sent["at"] < 1.0, "KeyboardInterrupt %.3f s after SIGINT" % (end - sent["at"])


def test_a_handler_that_does_not_raise_lets_the_render_finish():
    got = []
    old = signal.signal(signal.SIGUSR1, lambda *a: got.append(1))
    try:
        timer = threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGUSR1))
        timer.start()
        r = sdfmarch.render("hero", width=160, height=90, aa=2, isa="scalar", threads=1)
        timer.join()
        ref = sdfmarch.render("hero", width=160, height=90, aa=2, isa="scalar", threads=1)
        assert np.array_equal(r.rgba, ref.rgba)
    finally:
        signal.signal(signal.SIGUSR1, old)
    assert got == [1]  # the handler ran (during the render or at its end)


def test_an_exception_in_the_render_thread_is_raised_here():
    with pytest.raises(ValueError, match="invalid option tileSize = 6"):
        sdfmarch.render("hero", width=8, height=8, tile=6)
