"""Call overhead of the Python module against the C++ API (python/tools/overhead.cpp).

    cmake --build build --target sdfmarch_python sdfmarch_python_overhead
    PYTHONPATH=build/python /usr/bin/python3 python/tools/overhead.py build/python/overhead

Median of many calls for each size and thread count, two ways: the whole call
(C++ against Python: the difference is what a Python call adds, but at
1280x720 it drowns in the render's own noise on a busy machine), and the part
of each call outside the render's own timer (RenderStats::seconds, which
times runFrame): arguments, settings, NumPy allocation, GIL release and the
first touch of fresh pages on one side, the same call's edges on the other.
Wall-clock numbers: rough.
"""
import subprocess
import sys
import timeit

import sdfmarch

CASES = [(64, 36, 1), (64, 36, 0), (1280, 720, 0)]


def main():
    exe = sys.argv[1]
    reps = {(64, 36): 400, (1280, 720): 15}
    cpp = {}
    for w, h, t in CASES:
        out = subprocess.run([exe, str(reps[(w, h)]), "%dx%d:%d" % (w, h, t)], capture_output=True, text=True,
                             check=True).stdout.split()
        cpp[(w, h, t)] = (float(out[1]), float(out[2]))
    print("%-10s %7s %10s %10s %12s %14s %14s" % ("frame", "threads", "C++ ms", "Python ms", "diff us",
                                                   "C++ outside us", "Py outside us"))
    for w, h, t in CASES:
        sdfmarch.render("hero", width=w, height=h, threads=t)  # warm up
        n = reps[(w, h)]
        times, outside = [], []
        for _ in range(n):
            t0 = timeit.default_timer()
            r = sdfmarch.render("hero", width=w, height=h, threads=t)
            dt = timeit.default_timer() - t0
            times.append(dt)
            outside.append(dt - r.stats.seconds)
        py, po = sorted(times)[n // 2], sorted(outside)[n // 2]
        c, co = cpp[(w, h, t)]
        print("%-10s %7s %10.3f %10.3f %12.1f %14.1f %14.1f" % ("%dx%d" % (w, h), t or "all", c * 1e3, py * 1e3,
                                                                (py - c) * 1e6, co * 1e6, po * 1e6))


if __name__ == "__main__":
    main()
