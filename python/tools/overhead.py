"""Call overhead of the Python module against the C++ API (python/tools/overhead.cpp).

    cmake --build build --target sdfmarch_python sdfmarch_python_overhead
    PYTHONPATH=build/python /usr/bin/python3 python/tools/overhead.py build/python/overhead

Median of many calls for each size and thread count; the difference is what a
Python call adds (argument handling, settings, NumPy allocation, GIL release).
Wall-clock numbers: rough on a busy machine.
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
        cpp[(w, h, t)] = float(out[1])
    print("%-12s %8s %12s %12s %12s" % ("frame", "threads", "C++ ms", "Python ms", "overhead us"))
    for w, h, t in CASES:
        sdfmarch.render("hero", width=w, height=h, threads=t)  # warm up
        n = reps[(w, h)]
        times = timeit.repeat(lambda: sdfmarch.render("hero", width=w, height=h, threads=t), number=1, repeat=n)
        py = sorted(times)[n // 2]
        c = cpp[(w, h, t)]
        print("%-12s %8s %12.3f %12.3f %12.1f" % ("%dx%d" % (w, h), t or "all", c * 1e3, py * 1e3, (py - c) * 1e6))


if __name__ == "__main__":
    main()
