#!/usr/bin/env python3
"""Turn sdfmarch_bench JSON output into docs/bench.md (tables) and docs/bench.png (gnuplot).

    python3 scripts/bench_table.py BENCH.json --md docs/bench.md --png docs/bench.png

Standard library only. Benchmark names are parsed as written by bench/bench_main.cpp:
    bare_field/<scene>/<isa>
    bare_march/<scene>/<isa>
    render/<scene>/<config>/<isa>/<W>x<H>/threads:<n>[/packets:<mode>][/march:<mode>]
(packets/march only where they differ from the library's defaults). With --benchmark_repetitions the fastest repetition of each benchmark gives all its
figures (programs sharing the cores only ever add time; the suite's speedup,
thread and efficiency references are likewise the fastest runs).
"""
import argparse
import textwrap
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections import OrderedDict

ISAS = ["scalar", "sse4", "avx2", "avx512"]
CONFIGS = ["primary", "normals", "shadows", "ao", "everything"]
SCENES = ["hero", "grid", "rings"]
RENDER_RE = re.compile(r"^render/([^/]+)/([^/]+)/([^/]+)/(\d+)x(\d+)/threads:(\d+)"
                       r"(?:/packets:([^/]+))?(?:/march:([^/]+))?$")
BARE_RE = re.compile(r"^bare_field/([^/]+)/([^/]+)$")
MARCH_RE = re.compile(r"^bare_march/([^/]+)/([^/]+)$")


def base_name(b):
    name = b.get("run_name") or b["name"]
    for suffix in ("/manual_time", "/real_time"):
        if name.endswith(suffix):
            name = name[: -len(suffix)]
    return name


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs, errors = OrderedDict(), []
    for b in data.get("benchmarks", []):
        name = base_name(b)
        if b.get("error_occurred"):
            errors.append((name, b.get("error_message", "")))
            continue
        if b.get("run_type") == "aggregate":
            continue  # mean/median/stddev: the repetitions themselves are used
        runs.setdefault(name, []).append(b)
    figures = OrderedDict((name, min(rs, key=lambda r: float(r["real_time"]))) for name, rs in runs.items())
    return data.get("context", {}), figures, errors, runs


class Results:
    def __init__(self, figures):
        self.figures = figures  # every benchmark's fastest repetition, by name
        self.render = {}    # (scene, config, isa, w, h, threads) -> figures, default packets and march
        self.variant = {}   # (scene, config, isa, w, h, threads, packets, march) -> figures, other modes
        self.bare = {}      # (scene, isa) -> figures
        self.march = {}     # (scene, isa) -> figures of the bare march
        for name, f in figures.items():
            m = RENDER_RE.match(name)
            if m:
                s, c, i, w, h, t, pk, mr = m.groups()
                key = (s, c, i, int(w), int(h), int(t))
                if pk or mr:
                    self.variant[key + (pk or "", mr or "")] = f
                else:
                    self.render[key] = f
                continue
            m = BARE_RE.match(name)
            if m:
                self.bare[m.groups()] = f
                continue
            m = MARCH_RE.match(name)
            if m:
                self.march[m.groups()] = f
        sizes = {}
        for (s, c, i, w, h, t) in self.render:
            sizes[(w, h)] = sizes.get((w, h), 0) + 1
        # The default size is the one with the most benchmarks (640x360, or the smoke size).
        self.size = max(sizes, key=sizes.get) if sizes else (640, 360)
        self.isas = [i for i in ISAS if any(k[2] == i for k in self.render) or any(k[1] == i for k in self.bare)]
        self.scenes = [s for s in SCENES if any(k[0] == s for k in self.render)]
        self.scenes += sorted({k[0] for k in self.render} - set(self.scenes))
        self.configs = [c for c in CONFIGS if any(k[1] == c for k in self.render)]
        self.sizes = sorted({(k[3], k[4]) for k in self.render if k[0] == "hero" and k[1] == "everything"},
                            key=lambda z: z[0] * z[1])
        self.thread_counts = sorted({k[5] for k in self.render})

    def get(self, scene, config, isa, size=None, threads=1, packets="", march=""):
        w, h = size or self.size
        if packets or march:
            return self.variant.get((scene, config, isa, w, h, threads, packets, march))
        return self.render.get((scene, config, isa, w, h, threads))

    def variant_modes(self, which):
        """Non-default packet modes (which=6) or march modes (which=7) that were measured."""
        return sorted({k[which] for k in self.variant if k[which]})


def fmt(v, digits=1, suffix=""):
    if v is None:
        return "–"
    if abs(v) >= 1000:
        return f"{v:,.0f}{suffix}"
    return f"{v:.{digits}f}{suffix}"


def counter(f, key):
    if f is None:
        return None
    v = f.get(key)
    return float(v) if isinstance(v, (int, float)) else None


def ms(f):
    """Frame time in milliseconds (the benchmarks report manual time in ms)."""
    if f is None:
        return None
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}.get(f.get("time_unit", "ms"), 1.0)
    return float(f["real_time"]) * scale


def table(header, rows, align=None):
    align = align or ["l"] + ["r"] * (len(header) - 1)
    out = ["| " + " | ".join(header) + " |",
           "|" + "|".join(":---" if a == "l" else "---:" for a in align) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def cpu_flags_summary():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    flags = set(line.split(":", 1)[1].split())
                    wanted = ["sse4_2", "avx2", "fma", "avx512f", "avx512bw", "avx512dq", "avx512vl"]
                    return " ".join(w for w in wanted if w in flags)
    except OSError:
        pass
    return None


def busy_ratio(runs):
    """Median share of wall time the benchmark thread spent on a CPU, over single-thread renders."""
    ratios = []
    for name, rs in runs.items():
        m = RENDER_RE.match(name)
        if not m or m.group(6) != "1":
            continue
        for r in rs:
            if r.get("real_time"):
                ratios.append(float(r["cpu_time"]) / float(r["real_time"]))
    if not ratios:
        return None
    ratios.sort()
    return ratios[len(ratios) // 2]


def markdown(ctx, res, errors, runs, json_name):
    W, H = res.size
    packet = [i for i in res.isas if i != "scalar"]
    L = []
    L.append("# sdfmarch benchmarks")
    L.append("")
    L.append(f"Generated by `scripts/bench.sh` from `{json_name}` (Google Benchmark JSON of `sdfmarch_bench`).")
    L.append("A snapshot of one machine on one day: rerun `scripts/bench.sh` for your own.")
    L.append("")
    L.append("## Machine")
    L.append("")
    model = cpu_model() or ctx.get("cpu_model", "unknown")
    rows = [["CPU", model],
            ["cores used", f"{ctx.get('sdfmarch_cores', ctx.get('num_cpus', '?'))} (of {ctx.get('num_cpus', '?')} online), "
                           f"{ctx.get('mhz_per_cpu', '?')} MHz"],
            ["ISA flags", cpu_flags_summary() or "?"],
            ["backends measured", ctx.get("sdfmarch_backends", " ".join(res.isas))],
            ["default backend", ctx.get("sdfmarch_default_backend", "?")],
            ["date", ctx.get("date", "?")],
            ["load average at start", ", ".join(f"{x:.2f}" for x in ctx.get("load_avg", [])) or "?"]]
    br = busy_ratio(runs)
    if br is not None:
        note = " (other programs shared the cores: figures are pessimistic and noisy)" if br < 0.95 else ""
        rows.append(["CPU time / wall time, 1-thread runs (median)", f"{br:.2f}{note}"])
    if ctx.get("sdfmarch_mode") == "smoke":
        rows.append(["mode", "**smoke** (tiny images: not a measurement)"])
    L.append(table(["", ""], rows, ["l", "l"]))
    L.append("")
    L.append("Stage configurations (cumulative; each row adds one stage to the one above):")
    L.append("")
    for c in res.configs:
        L.append(f"- `{c}`: {ctx.get('sdfmarch_stages_' + c, '')}")
    L.append("")
    reps = max((len(rs) for rs in runs.values()), default=1)
    L.append(f"All figures: {W}x{H}, one thread, unless a table says otherwise. Time is wall time per frame (manual "
             f"time around each render call); each benchmark ran {reps} repetition(s) and its fastest one is shown.")
    L.append("")
    if errors:
        L.append("**Benchmarks that failed:**")
        L.append("")
        for name, msg in errors:
            L.append(f"- `{name}`: {msg}")
        L.append("")

    # Key figures.
    L.append("## Key figures")
    L.append("")
    hero = {i: res.get("hero", "everything", i) for i in res.isas}
    items = []
    sp = ", ".join(f"{i} {fmt(counter(hero[i], 'speedup'), 2)}x" for i in packet if hero[i])
    if sp:
        items.append(f"Hero, every stage, speedup over scalar: {sp}.")
    st = ", ".join(f"{s} {fmt(counter(res.get(s, 'everything', 'scalar') or res.get(s, 'primary', 'scalar'), 'steps_px'), 2)}"
                   for s in res.scenes)
    items.append(f"Primary steps per pixel: {st}.")
    ef = ", ".join(f"{i} {fmt(counter(hero[i], 'efficiency'), 2)}" for i in res.isas if counter(hero[i], "efficiency"))
    if ef:
        items.append(f"Hero, every stage, efficiency (renderer field samples/s over the bare field's): {ef}.")
    mc = ", ".join(f"{i} {fmt(counter(res.march.get(('hero', i)), 'of_field'), 2)}" for i in res.isas
                   if counter(res.march.get(("hero", i)), "of_field"))
    if mc:
        items.append(f"Hero, the bare march's rate over the bare field's (the march step's own ceiling): {mc}.")
    for t in res.thread_counts:
        if t == 1:
            continue
        best = ctx.get("sdfmarch_default_backend", packet[-1] if packet else "scalar")
        ts = ", ".join(f"{s} {fmt(counter(res.get(s, 'everything', best, threads=t), 'thread_speedup'), 2)}x"
                       for s in res.scenes if res.get(s, "everything", best, threads=t))
        if ts:
            items.append(f"{t} threads over 1 ({best}, every stage): {ts}.")
    for other in res.variant_modes(7):
        red = []
        for s in res.scenes:
            a, b = res.get(s, "everything", "scalar"), res.get(s, "everything", "scalar", march=other)
            if counter(a, "steps_px") and counter(b, "steps_px"):
                red.append(f"{s} {(1 - counter(b, 'steps_px') / counter(a, 'steps_px')) * 100:.1f}%")
        if red:
            items.append(f"{other.capitalize()} march, fewer primary steps per pixel: {', '.join(red)}.")
    for other in res.variant_modes(6):
        g = []
        for i in packet:
            a, b = res.get("hero", "everything", i), res.get("hero", "everything", i, packets=other)
            if counter(a, "ns_per_px") and counter(b, "ns_per_px"):
                g.append(f"{i} {counter(b, 'ns_per_px') / counter(a, 'ns_per_px'):.2f}x")
        if g:
            items.append(f"Hero, every stage, {ctx.get('sdfmarch_default_packets', 'default')} packets over "
                         f"{other} packets: {', '.join(g)}.")
    for it in items:
        L.append(f"- {it}")
    L.append("")

    # Speedups.
    L.append("## Speedup over scalar")
    L.append("")
    L.append("Scalar frame time in ms, then each packet backend's speedup over it (same configuration, same run).")
    L.append("")
    rows = []
    for s in res.scenes:
        for c in res.configs:
            r = [s, c, fmt(ms(res.get(s, c, "scalar")), 1)]
            r += [fmt(counter(res.get(s, c, i), "speedup"), 2, "x") for i in packet]
            rows.append(r)
    L.append(table(["scene", "stages", "scalar ms"] + packet, rows, ["l", "l"] + ["r"] * (1 + len(packet))))
    L.append("")

    # ns per pixel.
    L.append("## Nanoseconds per pixel")
    L.append("")
    def per_backend(key, digits):  # one row per scene and stage configuration, one column per backend
        rows = [[s, c] + [fmt(counter(res.get(s, c, i), key), digits) for i in res.isas]
                for s in res.scenes for c in res.configs]
        L.append(table(["scene", "stages"] + res.isas, rows, ["l", "l"] + ["r"] * len(res.isas)))
        L.append("")

    per_backend("ns_per_px", 1)
    L.append("Nanoseconds per field sample (frame time over every `map` evaluation of the frame):")
    L.append("")
    per_backend("ns_per_sample", 2)

    # Work per pixel.
    L.append("## Work per pixel")
    L.append("")
    L.append("Primary steps and field samples per pixel for each stage, as counted by the scalar oracle. The last "
             "column is the largest relative difference in primary steps per pixel between any backend and scalar "
             "(the contract lets a few samples differ by a step).")
    L.append("")
    rows = []
    for s in res.scenes:
        for c in res.configs:
            f = res.get(s, c, "scalar") or next((res.get(s, c, i) for i in res.isas if res.get(s, c, i)), None)
            ref = counter(f, "steps_px")
            diffs = [abs(counter(res.get(s, c, i), "steps_px") - ref) / ref
                     for i in res.isas if res.get(s, c, i) and ref]
            rows.append([s, c, fmt(counter(f, "steps_px"), 2), fmt(counter(f, "normal_spp"), 2),
                         fmt(counter(f, "shadow_spp"), 2), fmt(counter(f, "ao_spp"), 2),
                         fmt(counter(f, "samples_px"), 2), f"{max(diffs) * 100:.3f}%" if diffs else "–"])
    L.append(table(["scene", "stages", "primary steps/px", "normal samples/px", "shadow samples/px",
                    "AO samples/px", "all samples/px", "steps: max backend diff"], rows,
                   ["l", "l"] + ["r"] * 6))
    L.append("")

    # Utilisation.
    if packet:
        L.append("## Lane utilisation")
        L.append("")
        L.append("Live lanes over lanes evaluated, per stage (1.00 = every lane of every packet evaluation did useful "
                 "work). Every stage on.")
        L.append("")
        rows = []
        for s in res.scenes:
            for i in packet:
                f = res.get(s, "everything", i)
                rows.append([s, i] + [fmt(counter(f, k), 3) for k in
                                      ("util_primary", "util_normal", "util_shadow", "util_ao")])
        L.append(table(["scene", "backend", "primary", "normal", "shadow", "AO"], rows, ["l", "l"] + ["r"] * 4))
        L.append("")

    # Resolution.
    if len(res.sizes) > 1:
        L.append("## Resolution")
        L.append("")
        L.append("Hero, every stage, one thread: ns per pixel (speedup over scalar at that size).")
        L.append("")
        rows = []
        for z in res.sizes:
            r = [f"{z[0]}x{z[1]}"]
            for i in res.isas:
                f = res.get("hero", "everything", i, size=z)
                cell = fmt(counter(f, "ns_per_px"), 1)
                if i != "scalar" and f:
                    cell += f" ({fmt(counter(f, 'speedup'), 2)}x)"
                r.append(cell)
            rows.append(r)
        L.append(table(["size"] + res.isas, rows))
        L.append("")

    # Threads.
    if len(res.thread_counts) > 1:
        best = ctx.get("sdfmarch_default_backend", packet[-1] if packet else "scalar")
        L.append("## Threads")
        L.append("")
        L.append(f"Default backend ({best}), every stage: ms per frame and Mpx/s per thread count, and the speedup "
                 "over one thread. Each multi-thread benchmark first times one thread again, pinned to each core in "
                 "turn, and divides the fastest core's time by its own: the speedup is over the best single core, "
                 "measured minutes closer than the matrix's 1T run. A slowest core well behind the fastest means "
                 "unequal cores (a virtual machine's vCPUs can be), which also makes the matrix's 1T figures depend "
                 "on where the scheduler ran them.")
        load = ctx.get("load_avg", [])
        cores = int(ctx.get("sdfmarch_cores", ctx.get("num_cpus", 0)) or 0)
        if load and cores and load[0] > 0.5:
            L.append(f"The 1-minute load average was {load[0]:.2f} on {cores} cores when the suite started (a build "
                     "just before it counts too). Where other programs keep cores busy, extra threads find no free "
                     "core and the speedup shows the sharing, not the renderer.")
        L.append("")
        hdr = ["scene"]
        for t in res.thread_counts:
            hdr += [f"{t}T ms", f"{t}T Mpx/s"] if t == 1 else ["1T ms: fastest / slowest core", f"{t}T ms",
                                                              f"{t}T Mpx/s", f"{t}T speedup"]
        rows = []
        for s in res.scenes:
            r = [s]
            for t in res.thread_counts:
                f = res.get(s, "everything", best, threads=t)
                if t == 1:
                    r += [fmt(ms(f), 1), fmt(counter(f, "Mpx_s"), 2)]
                else:
                    r += [f"{fmt(counter(f, 'ref_1thread_ms'), 1)} / {fmt(counter(f, 'ref_1thread_slowest_core_ms'), 1)}",
                          fmt(ms(f), 1), fmt(counter(f, "Mpx_s"), 2),
                          fmt(counter(f, "thread_speedup"), 2, "x")]
            rows.append(r)
        L.append(table(hdr, rows))
        L.append("")

    # Packet modes and march modes, side by side with the defaults.
    dp = ctx.get("sdfmarch_default_packets", "default")
    for other in res.variant_modes(6):
        L.append(f"## Packet modes: {dp} (default) and {other}")
        L.append("")
        L.append(f"Every stage on: ns per pixel, speedup over scalar, and lane utilisation of the primary and shadow "
                 f"marches, for each way of feeding packets. Gain: {other} time over {dp} time (above 1: {dp} is faster).")
        L.append("")
        rows = []
        for s in res.scenes:
            for i in packet:
                a, b = res.get(s, "everything", i), res.get(s, "everything", i, packets=other)
                if not (a or b):
                    continue
                ratio = counter(b, "ns_per_px") / counter(a, "ns_per_px") if a and b else None
                rows.append([s, i, fmt(counter(a, "ns_per_px"), 1), fmt(counter(b, "ns_per_px"), 1),
                             fmt(ratio, 2, "x"), fmt(counter(a, "speedup"), 2, "x"), fmt(counter(b, "speedup"), 2, "x"),
                             fmt(counter(a, "util_primary"), 3), fmt(counter(b, "util_primary"), 3),
                             fmt(counter(a, "util_shadow"), 3), fmt(counter(b, "util_shadow"), 3)])
        L.append(table(["scene", "backend", f"{dp} ns/px", f"{other} ns/px", f"{dp} gain", f"{dp} speedup",
                        f"{other} speedup", f"{dp} util primary", f"{other} util primary", f"{dp} util shadow",
                        f"{other} util shadow"], rows, ["l", "l"] + ["r"] * 9))
        L.append("")
    dm = ctx.get("sdfmarch_default_march", "default")
    for other in res.variant_modes(7):
        omega = ctx.get("sdfmarch_relax_omega")
        L.append(f"## March modes: {dm} (default) and {other}" + (f" (omega {float(omega):g})" if omega else ""))
        L.append("")
        L.append("Every stage on: primary steps per pixel (the same on every backend up to the contract's budget; "
                 "scalar's shown) and ns per pixel per backend for each march.")
        L.append("")
        rows = []
        for s in res.scenes:
            a = res.get(s, "everything", "scalar") or next((res.get(s, "everything", i) for i in res.isas), None)
            b = res.get(s, "everything", "scalar", march=other) or next(
                (res.get(s, "everything", i, march=other) for i in res.isas), None)
            sa, sb = counter(a, "steps_px"), counter(b, "steps_px")
            r = [s, fmt(sa, 2), fmt(sb, 2), f"{(1 - sb / sa) * 100:.1f}%" if sa and sb else "–"]
            for i in res.isas:
                r.append(f"{fmt(counter(res.get(s, 'everything', i), 'ns_per_px'), 1)} / "
                         f"{fmt(counter(res.get(s, 'everything', i, march=other), 'ns_per_px'), 1)}")
            rows.append(r)
        L.append(table(["scene", f"{dm} steps/px", f"{other} steps/px", "fewer steps"] +
                       [f"{i} ns/px ({dm} / {other})" for i in res.isas], rows))
        L.append("")

    # Bare field.
    if res.bare:
        L.append("## Bare field and efficiency")
        L.append("")
        L.append("The bare field is the scene's `map` on full packets of precomputed points (taken along the frame's "
                 "primary rays) in a tight loop: the ceiling for that scene and ISA on one core. Efficiency is the "
                 "renderer's field samples per second (every stage on) over that ceiling.")
        L.append("")
        L.append("The bare march is the primary march step (the sample point, hit test, advance, step count and "
                 "limits) on four packets of the frame's rays whose lanes never idle: a finished lane restarts its "
                 "ray at no cost, and nothing is queued, refilled, retired or shaded. Its rate over the bare field's "
                 "is the share of the field's rate that a sphere tracer's own per-step work leaves: a renderer whose "
                 "every sample were a primary march step could not beat it (shadow, normal and AO samples use the "
                 "scene's cheaper `dist`, so a whole frame's mix can come a little above it). The last column is the "
                 "renderer's rate over the bare march's.")
        L.append("")
        rows = []
        for s in res.scenes:
            for i in res.isas:
                b = res.bare.get((s, i))
                mb = res.march.get((s, i))
                f = res.get(s, "everything", i)
                rate = None
                if f and ms(f):
                    rate = counter(f, "samples_px") * W * H / (ms(f) * 1e-3)
                mrate = counter(mb, "samples_per_s")
                rows.append([s, i, fmt(counter(b, "samples_per_s") and counter(b, "samples_per_s") / 1e6, 1),
                             fmt(counter(b, "ns_per_sample"), 2),
                             fmt(counter(b, "speedup"), 2, "x") if i != "scalar" else "1.00x",
                             fmt(mrate and mrate / 1e6, 1), fmt(counter(mb, "of_field"), 2),
                             fmt(rate and rate / 1e6, 1), fmt(counter(f, "efficiency"), 2),
                             fmt(rate and mrate and rate / mrate, 2)])
        L.append(table(["scene", "backend", "bare field Msamples/s", "bare field ns/sample", "bare field speedup",
                        "bare march Msamples/s", "bare march / field", "render Msamples/s", "efficiency (render / field)",
                        "render / march"], rows, ["l", "l"] + ["r"] * 8))
        L.append("")

    L.extend(extra_sections(res.figures))

    L.append("## Reproducing")
    L.append("")
    L.append("```sh")
    L.append("scripts/bench.sh                                   # build, run, write docs/bench.md and docs/bench.png")
    L.append("BENCH_ARGS='--benchmark_min_time=2 --benchmark_repetitions=5' scripts/bench.sh   # longer, steadier")
    L.append("build/bench/sdfmarch_bench --benchmark_filter='render/hero/everything'          # one slice")
    L.append("build/bench/sdfmarch_bench --benchmark_filter='^ab/'   # settings A/B'd frame by frame: b_over_a")
    L.append("```")
    L.append("")
    L.append("![ns per pixel and speedup per backend and stage](bench.png)")
    L.append("")
    return "\n".join(L)


STEADY_RE = re.compile(r"^render/hero/everything/([^/]+)/(\d+)x(\d+)/threads:(\d+)(?:/(.+))?$")
AB_RE = re.compile(r"^ab/([^/]+)/([^/]+)/([^/]+)/(\d+x\d+)/threads:(\d+)/(.+)$")
FILE_RE = re.compile(r"^scene_file/([^/]+)/([^/]+)/(\d+x\d+)/threads:(\d+)(?:/(.+))?$")


def extra_sections(best):
    """The rows outside the matrix: the steady state at the big size, the
    settings A/B'd frame by frame, and scene files (best: name -> fastest repetition)."""
    L = []
    cold = next((f for n, f in best.items() if n.startswith("cold_frame/")), None)
    steady = {}
    for n, f in best.items():
        m = STEADY_RE.match(n)
        if m and m.group(5) not in ("packets:plain", "march:relaxed"):
            isa, w, h, t, variant = m.groups()
            steady[(isa, int(w), int(h), int(t), variant or "")] = f
    big = max(((k[1], k[2]) for k in steady), key=lambda z: z[0] * z[1], default=None)
    if big and any(k[3] > 1 and (k[1], k[2]) == big for k in steady):
        isa = next(k[0] for k in steady if (k[1], k[2]) == big and k[3] > 1)
        counts = sorted({k[3] for k in steady if (k[1], k[2]) == big and k[0] == isa})
        variants = [""] + sorted({k[4] for k in steady if (k[1], k[2]) == big and k[0] == isa and k[4]})
        L.append(f"## Steady state at {big[0]}x{big[1]}")
        L.append("")
        L.append(f"Hero, every stage, {isa}: frames rendered back to back in one process, ms a frame (frames per "
                 "second; for more than one thread, the speedup over one thread on the fastest core, timed just "
                 "before). Each setting row changes one setting from the defaults.")
        L.append("")
        rows = []
        for v in variants:
            row = [v or "defaults"]
            for t in counts:
                f = steady.get((isa, big[0], big[1], t, v))
                if f is None:
                    row.append("–")
                    continue
                cell = f"{fmt(ms(f))} ({fmt(1000.0 / ms(f))} fps"
                sp = counter(f, "thread_speedup")
                cell += f"; {sp:.2f}x)" if t > 1 and sp else ")"
                row.append(cell)
            row.append(fmt(counter(steady.get((isa, big[0], big[1], counts[0], v)), "samples_px"), 2))
            rows.append(row)
        L.append(table(["setting"] + [f"{t} thread{'s' if t > 1 else ''}" for t in counts] + ["field samples / px"], rows))
        L.append("")
        if cold:
            L.append(f"The first frame of the process alone (thread pool start, first touch of the scratch "
                     f"memory and framebuffer): {fmt(counter(cold, 'frame_ms'))} ms.")
            L.append("")
    ab = []
    for n, f in best.items():
        m = AB_RE.match(n)
        if m:
            scene, config, isa, size, t, setting = m.groups()
            same = counter(f, "same_bytes")
            ab.append([f"`{setting}`", scene, isa, size, t, fmt(counter(f, "b_over_a"), 3),
                       "same bytes" if same else ("differ" if same is not None else "–")])
    if ab:
        L.append("## Settings A/B, frame by frame")
        L.append("")
        L.append("The default frame (A) and the frame with one setting changed (B), rendered alternately in one "
                 "loop; B / A is the median of the per-frame ratios (above 1: the setting's default is faster).")
        L.append("")
        L.append(table(["B", "scene", "backend", "size", "threads", "B / A", "images"], ab,
                       ["l", "l", "l", "l", "r", "r", "l"]))
        L.append("")
    files = OrderedDict()
    for n, f in best.items():
        m = FILE_RE.match(n)
        if m:
            name, isa, size, t, variant = m.groups()
            files[(name, isa, size, t, variant or "")] = f
    if files:
        L.append("## Scene files")
        L.append("")
        L.append("`scenes/*.json` with their tapes compiled to machine code (the default, `--tape-jit on`), every "
                 "stage, one thread: ns per pixel, the speedup over the scalar oracle on the same file (where "
                 "measured), the time over the same scene compiled as C++ (`vs_compiled`, the built-in twins of "
                 "hero, grid and rings, timed alternately in one loop), the tape interpreter's time over the "
                 "compiled tape's (`--tape-jit off`), and for pruned tapes (the default) "
                 "the full tape's time over the pruned one's (with packets refilled whole, the default, and with "
                 "stream lanes refilled one by one, `--lane-refill on`), and the first frame (which builds the "
                 "pruned cells).")
        L.append("")
        rows = []
        for (name, isa, size, t, variant), f in files.items():
            if variant:
                continue
            scal = files.get((name, "scalar", size, t, ""))
            full = files.get((name, isa, size, t, "prune-tapes:off"))
            fullLanes = files.get((name, isa, size, t, "prune-tapes:off/lane-refill:on"))
            lanes = files.get((name, isa, size, t, "lane-refill:on"))
            interp = files.get((name, isa, size, t, "tape-jit:off"))
            sp = ms(scal) / ms(f) if scal and isa != "scalar" else None
            vc = counter(f, "vs_compiled")
            rows.append([name, isa, size, fmt(counter(f, "ns_per_px")), fmt(sp, 2, "x") if sp else "–",
                         fmt(vc, 2, "x") if vc else "–",
                         fmt(ms(interp) / ms(f), 2, "x") if interp else "–",
                         fmt(counter(f, "samples_px"), 2),
                         fmt(ms(full) / ms(f), 2, "x") if full else "–",
                         fmt(ms(fullLanes) / ms(f), 2, "x") if fullLanes else "–",
                         fmt(ms(lanes) / ms(f), 2, "x") if lanes else "–",
                         fmt(counter(f, "first_frame_ms")) + " ms" if counter(f, "first_frame_ms") else "–"])
        L.append(table(["file", "backend", "size", "ns / px", "over scalar", "vs compiled C++",
                        "interpreter / compiled tape", "field samples / px",
                        "full tape / pruned", "full tape, lane refill / pruned", "pruned, lane refill / pruned",
                        "first frame"], rows, ["l", "l", "l"] + ["r"] * 9))
        L.append("")
    return L


def readme_block(ctx, res):
    """The README's performance block (between its perf-table markers): the
    hero per backend, the 2-thread steady frame, the scene files against
    their compiled twins. Generated with docs/bench.md, from the same run."""
    date = ctx.get("date", "?")
    m = re.match(r"(\d{4}-\d\d-\d\d)T(\d\d:\d\d)", date)
    when = f"{m.group(1)}\n{m.group(2)} UTC" if m else date
    model = cpu_model() or ctx.get("cpu_model", "unknown")
    cores = ctx.get("sdfmarch_cores", ctx.get("num_cpus", "?"))
    L = ["<!-- perf-table: generated by scripts/bench_table.py --readme (scripts/bench.sh) with docs/bench.md -->",
         f"Hero scene, every stage on, one thread (`scripts/bench.sh`, {when}, {cores} vCPUs of an {model}, "
         "Release build; fastest of the repetitions):", ""]
    rows = []
    for i in res.isas:
        small = res.get("hero", "everything", i, size=(640, 360))
        big = res.get("hero", "everything", i, size=(1280, 720))
        sp = 1.0 if i == "scalar" else counter(small, "speedup")
        frame = counter(big, "ns_per_px") * 1280 * 720 / 1e6 if counter(big, "ns_per_px") else None
        rows.append([("scalar (the oracle)" if i == "scalar" else i),
                     {"scalar": "1", "sse4": "4", "avx2": "8", "avx512": "16"}.get(i, "?"),
                     fmt(counter(small, "ns_per_px")), fmt(sp, 2, "x") if sp else "–", fmt(frame)])
    L.append(table(["backend", "lanes", "640x360, ns / pixel", "speedup over scalar", "1280x720, ms / frame"], rows,
                   ["l", "r", "r", "r", "r"]))
    L.append("")
    text = []
    steady = [(int(mm.group(2)) * int(mm.group(3)), mm, f) for n, f in res.figures.items()
              for mm in [STEADY_RE.match(n)] if mm and not mm.group(5) and int(mm.group(4)) == 2]
    if steady:
        _, mm, f = max(steady, key=lambda e: e[0])
        text.append(f"At {mm.group(2)}x{mm.group(3)} on both threads ({mm.group(1)}, frames back to back): "
                    f"{fmt(ms(f))} ms, {fmt(1000.0 / ms(f))} frames per second.")
    ratios = []
    for n, f in res.figures.items():
        mm = FILE_RE.match(n)
        if mm and not mm.group(5) and mm.group(2) != "scalar" and counter(f, "vs_compiled"):
            ratios.append(counter(f, "vs_compiled"))
    if ratios:
        text.append("Scene files run their tapes as x86 code compiled at their first render: hero.json, grid.json "
                    f"and rings.json take {min(ratios):.2f}-{max(ratios):.2f}x the time of the same scenes compiled "
                    "as C++ (docs/bench.md, \"Scene files\").")
    text.append("Big scenes (fields of 300 to 20,000 primitives, scatters of 1,000 to 100,000): docs/bench.md, "
                "\"Big scenes\".")
    L.extend(textwrap.wrap(" ".join(text), 76))
    L.append("<!-- /perf-table -->")
    return "\n".join(L)


def write_readme(path, block):
    with open(path) as f:
        text = f.read()
    a = text.find("<!-- perf-table")
    b = text.find("<!-- /perf-table -->")
    if a < 0 or b < a:
        raise ValueError(f"{path} has no <!-- perf-table --> ... <!-- /perf-table --> block")
    text = text[:a] + block + text[b + len("<!-- /perf-table -->"):]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def plot(res, png):
    gnuplot = shutil.which("gnuplot")
    if not gnuplot:
        print("bench_table: gnuplot not found, no plot written", file=sys.stderr)
        return False
    packet = [i for i in res.isas if i != "scalar"]
    colors = {"scalar": "#7f7f7f", "sse4": "#1f77b4", "avx2": "#ff7f0e", "avx512": "#2ca02c"}
    W, H = res.size
    with tempfile.TemporaryDirectory() as tmp:
        for s in res.scenes:
            with open(os.path.join(tmp, f"{s}_ns.dat"), "w") as f:
                f.write("stages " + " ".join(res.isas) + "\n")
                for c in res.configs:
                    vals = [counter(res.get(s, c, i), "ns_per_px") for i in res.isas]
                    f.write(c + " " + " ".join("NaN" if v is None else f"{v:.4f}" for v in vals) + "\n")
            with open(os.path.join(tmp, f"{s}_sp.dat"), "w") as f:
                f.write("stages " + " ".join(packet) + "\n")
                for c in res.configs:
                    vals = [counter(res.get(s, c, i), "speedup") for i in packet]
                    f.write(c + " " + " ".join("NaN" if v is None else f"{v:.4f}" for v in vals) + "\n")
        g = [f"set terminal pngcairo size 1500,900 font 'Sans,10' noenhanced",
             f"set output '{os.path.abspath(png)}'",
             f"set multiplot layout 2,{len(res.scenes)} title 'sdfmarch: {W}x{H}, one thread (cumulative stages)' "
             "font 'Sans,13'",
             "set style data histograms",
             "set style histogram clustered gap 1",
             "set style fill solid 0.9 border rgb '#333333'",
             "set boxwidth 0.9",
             "set grid ytics",
             "set key top left",
             "set xtics nomirror",
             "set ytics nomirror"]
        def values(s, isas, key):
            vs = [counter(res.get(s, c, i), key) for c in res.configs for i in isas]
            return [v for v in vs if v]

        for s in res.scenes:
            plots = ", ".join(f"'{tmp}/{s}_ns.dat' using {k + 2}:xtic(1) title columnheader({k + 2}) "
                              f"lc rgb '{colors.get(i, '#000000')}'" for k, i in enumerate(res.isas))
            vs = values(s, res.isas, "ns_per_px") or [1.0]
            # Whole decades, with headroom above the tallest bar for the key.
            lo = 10 ** math.floor(math.log10(min(vs)))
            hi = 10 ** math.ceil(math.log10(max(vs) * 3))
            g += [f"set title '{s}: ns per pixel (log scale)'", "set logscale y", "set ylabel 'ns per pixel'",
                  f"set yrange [{lo:g}:{hi:g}]", f"plot {plots}"]
        for s in res.scenes:
            if packet:
                plots = ", ".join(f"'{tmp}/{s}_sp.dat' using {k + 2}:xtic(1) title columnheader({k + 2}) "
                                  f"lc rgb '{colors.get(i, '#000000')}'" for k, i in enumerate(packet))
                top = max(values(s, packet, "speedup") or [1.0]) * 1.3
                g += [f"set title '{s}: speedup over scalar'", "unset logscale y", "set ylabel 'x scalar'",
                      f"set yrange [0:{top:.2f}]", f"plot {plots}"]
        g.append("unset multiplot")
        script = os.path.join(tmp, "bench.gp")
        with open(script, "w") as f:
            f.write("\n".join(g) + "\n")
        r = subprocess.run([gnuplot, script], capture_output=True, text=True)
        if r.returncode != 0:
            print("bench_table: gnuplot failed:\n" + r.stderr, file=sys.stderr)
            return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="output of sdfmarch_bench --benchmark_format=json (or --benchmark_out)")
    ap.add_argument("--md", help="markdown file to write")
    ap.add_argument("--png", help="PNG plot to write (needs gnuplot)")
    ap.add_argument("--readme", help="README whose performance block (its perf-table markers) to rewrite")
    a = ap.parse_args()
    try:
        ctx, figures, errors, runs = load(a.json)
    except (OSError, ValueError) as e:
        print(f"bench_table: cannot read {a.json}: {e}", file=sys.stderr)
        return 1
    res = Results(figures)
    if not res.render:
        print(f"bench_table: {a.json} holds no render benchmarks", file=sys.stderr)
        return 1
    md = markdown(ctx, res, errors, runs, os.path.basename(a.json))
    if a.md:
        with open(a.md, "w") as f:
            f.write(md)
    else:
        print(md)
    ok = True
    if a.readme:
        try:
            write_readme(a.readme, readme_block(ctx, res))
        except (OSError, ValueError) as e:
            print(f"bench_table: {e}", file=sys.stderr)
            ok = False
    if a.png:
        ok = plot(res, a.png) and ok
    if errors:
        print(f"bench_table: {len(errors)} benchmark(s) failed (listed in the markdown)", file=sys.stderr)
    return 0 if ok and not errors else 1


if __name__ == "__main__":
    sys.exit(main())
