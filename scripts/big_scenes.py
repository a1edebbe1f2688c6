#!/usr/bin/env python3
"""The big-scene rows of sdfmarch_bench (big_scene/..., one JSON file a scene)
as a markdown section and a log-log plot of ns per field sample against the
scene's primitives, beside the curve before the adaptive octree
(docs/big_scenes_before.tsv, measured once and kept).

    python3 scripts/big_scenes.py OUT.md OUT.png run1.json [run2.json ...]

OUT.md gets the section (replacing an earlier one, or appended); OUT.png needs gnuplot.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BEFORE = os.path.join(ROOT, "docs", "big_scenes_before.tsv")
START, END = "<!-- big-scenes -->", "<!-- /big-scenes -->"


def rows(paths):
    out = []
    for p in paths:
        with open(p) as f:
            data = json.load(f)
        for b in data.get("benchmarks", []):
            if b.get("run_type") == "aggregate" or not b["name"].startswith("big_scene/"):
                continue
            if b.get("error_occurred"):
                raise SystemExit(f"big_scenes: {b['name']} failed: {b.get('error_message')}")
            name = b["name"].replace("/manual_time", "").replace("/iterations:3", "").replace("/iterations:1", "")
            out.append((name, b))
    out.sort(key=lambda r: (r[1]["primitives"], r[0]))
    return out


def before():
    pts = []
    if os.path.exists(BEFORE):
        with open(BEFORE) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                scene, prims, ns = line.split()[:3]
                pts.append((scene, float(prims), float(ns)))
    return pts


def section(rs, png_name):
    lines = [START, "## Big scenes", "",
             "`scripts/bench.sh` (`scripts/gen_field_scene.py --size N`, `scripts/gen_scatter_scene.py --count N`),",
             "pruned tapes on the widest ISA, each scene in a process of its own. *ns / sample*: a steady frame's",
             "CPU time over its field samples (every stage); *first / steady*: the first frame (it builds the",
             "cells it meets) over a steady one.", "",
             "| case | primitives | load | first frame | steady frame | first / steady | samples / px | ns / sample "
             "| cells | mean tape | deepest level | cells MB | peak RSS MB |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, b in rs:
        lines.append("| {} | {:,.0f} | {:.0f} ms | {:.0f} ms | {:.1f} ms | {:.2f} | {:.1f} | {:.1f} | {:,.0f} | {:.0f} | {:.0f} "
                     "| {:.1f} | {:.0f} |".format(
                         name.replace("big_scene/", ""), b["primitives"], b["load_ms"], b["first_frame_ms"],
                         b["frame_ms"], b["first_vs_steady"], b["samples_px"], b["ns_per_sample"], b["pruned_cells"],
                         b["pruned_mean_length"], b["deepest_level"], b["cells_mb"], b["peak_rss_mb"]))
    bp = before()
    if bp:
        lines += ["", "Before the adaptive octree (fixed 64 leaves an axis; docs/big_scenes_before.tsv): "
                  + ", ".join(f"{s} {p:,.0f} primitives {ns:.1f} ns" for s, p, ns in bp) + " a sample."]
    lines += ["", f"![ns per sample against primitives]({png_name})", END]
    return "\n".join(lines) + "\n"


def plot(rs, png):
    gnuplot = shutil.which("gnuplot")
    if not gnuplot:
        print("big_scenes: gnuplot not found, no plot written", file=sys.stderr)
        return
    with tempfile.TemporaryDirectory() as tmp:
        now = os.path.join(tmp, "now.dat")
        with open(now, "w") as f:
            for name, b in rs:
                if "640x360" in name and "field" in name:
                    f.write(f"{b['primitives']} {b['ns_per_sample']}\n")
        scat = os.path.join(tmp, "scatter.dat")
        with open(scat, "w") as f:
            for name, b in rs:
                if "640x360" in name and "scatter" in name:
                    f.write(f"{b['primitives']} {b['ns_per_sample']}\n")
        old = os.path.join(tmp, "before.dat")
        with open(old, "w") as f:
            for s, p, ns in before():
                if s.startswith("field"):
                    f.write(f"{p} {ns}\n")
        olds = os.path.join(tmp, "before_scatter.dat")
        with open(olds, "w") as f:
            for s, p, ns in before():
                if s.startswith("scatter"):
                    f.write(f"{p} {ns}\n")
        g = ["set terminal pngcairo size 900,560 font 'Sans,10' noenhanced", f"set output '{os.path.abspath(png)}'",
             "set logscale xy", "set grid", "set key top left", "set xlabel 'primitives'",
             "set ylabel 'ns per field sample (steady frame, 640x360, one thread)'",
             "set title 'sdfmarch: cost of a field sample against the scene size'",
             f"plot '{old}' with linespoints lw 2 pt 7 lc rgb '#d62728' title 'field, before (fixed octree)', "
             f"'{now}' with linespoints lw 2 pt 7 lc rgb '#2ca02c' title 'field, adaptive octree', "
             f"'{scat}' with linespoints lw 2 pt 5 lc rgb '#1f77b4' title 'scatter, adaptive octree', "
             f"'{olds}' with linespoints lw 2 pt 5 dt 2 lc rgb '#ff7f0e' title 'scatter, before'"]
        script = os.path.join(tmp, "big.gp")
        with open(script, "w") as f:
            f.write("\n".join(g) + "\n")
        r = subprocess.run([gnuplot, script], capture_output=True, text=True)
        if r.returncode != 0:
            print("big_scenes: gnuplot failed:\n" + r.stderr, file=sys.stderr)


def main():
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    md, png, paths = sys.argv[1], sys.argv[2], sys.argv[3:]
    rs = rows(paths)
    if not rs:
        print("big_scenes: no big_scene rows in " + " ".join(paths), file=sys.stderr)
        return 1
    text = section(rs, os.path.basename(png))
    old = open(md).read() if os.path.exists(md) else ""
    if START in old and END in old:
        old = old[: old.index(START)] + old[old.index(END) + len(END) + 1:]
    with open(md, "w") as f:
        f.write(old.rstrip("\n") + "\n\n" + text)
    plot(rs, png)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
