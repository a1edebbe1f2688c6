"""Renders release the GIL; renders from several Python threads at once equal sequential ones."""
import sys
import threading
import time

import numpy as np

import sdfmarch

JOBS = [dict(scene="hero", width=96, height=54), dict(scene="grid", width=80, height=40, view="normals"),
        dict(scene="rings", width=64, height=48, aa=2), dict(scene="hero", width=72, height=40, isa="scalar"),
        dict(scene="grid", width=64, height=64, isa="avx2", threads=1), dict(scene="rings", width=50, height=30)]


def _render(job):
    job = dict(job)
    return sdfmarch.render(job.pop("scene"), aovs=True, **job)


def test_concurrent_renders_equal_sequential():
    seq = [_render(j) for j in JOBS]
    for _ in range(2):
        out = [None] * (3 * len(JOBS))
        barrier = threading.Barrier(len(out))

        def work(i):
            barrier.wait()
            out[i] = _render(JOBS[i % len(JOBS)])

        ts = [threading.Thread(target=work, args=(i,)) for i in range(len(out))]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        for i, r in enumerate(out):
            ref = seq[i % len(JOBS)]
            assert np.array_equal(r.rgba, ref.rgba) and np.array_equal(r.rgb, ref.rgb)
            for k, v in ref.aovs.items():
                assert np.array_equal(r.aovs[k], v), k
            assert r.stats.primary_steps == ref.stats.primary_steps and r.stats.samples == ref.stats.samples


def test_the_gil_is_released_during_a_render():
    # With a huge switch interval no thread is ever forced off the GIL: the
    # counting thread can run during the render only if the render let go of it.
    count = [0]
    done = threading.Event()
    seen = {}

    def counter():
        while not done.is_set():
            count[0] += 1
            time.sleep(0.0005)  # releases the GIL itself, so the main thread gets it back

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=counter)
        t.start()
        time.sleep(0.01)
        seen["before"] = count[0]
        r = sdfmarch.render("rings", width=320, height=180, aa=2, threads=1, isa="scalar")
        seen["after"] = count[0]
        done.set()
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert seen["after"] - seen["before"] >= 5, seen
