"""Settings by name, statistics, compare, info and scenes against the library's own figures and the CLI."""
import re

import numpy as np
import pytest

import sdfmarch
from conftest import run_cli


def test_settings_by_name_attribute_and_item():
    s = sdfmarch.Settings(shadow_k=16, light_dir=(1, 2, 0.5), view="normals", max_steps=128)
    assert s.shadow_k == 16.0 and s["shadow-k"] == 16.0 and s.get("shadow_k") == 16.0
    assert s.light_dir == (1.0, 2.0, 0.5) and s.view == "normals" and s.max_steps == 128
    assert s.tmin == 0.1  # float32 settings read back as their shortest decimal
    s.tmin = 0.25
    s["fog-col"] = "0.1,0.2,0.3"
    s.set("stages", ["diffuse", "ao"])
    assert s.tmin == 0.25 and s.fog_col == (0.1, 0.2, 0.3) and s.stages == "diffuse,ao"
    d = s.to_dict()
    assert list(d) == sdfmarch.Settings.names()
    assert sdfmarch.Settings(**{k.replace("-", "_"): v for k, v in d.items()}) == s
    assert "shadow_k=16.0" in repr(s)
    c = s.copy()
    c.width = 7
    assert s.width == 1280


def test_numpy_values():
    s = sdfmarch.Settings(light_dir=np.array([1, 2, 0.5]), width=np.int64(64), shadow_k=np.float32(4.5),
                          fog_col=np.float32([0.25, 0.5, 1]), aa=np.array(2))
    assert (s.light_dir, s.width, s.shadow_k, s.fog_col, s.aa) == ((1, 2, 0.5), 64, 4.5, (0.25, 0.5, 1), 2)
    with pytest.raises(ValueError, match="^light_dir: expected three comma-separated numbers"):
        sdfmarch.Settings(light_dir=np.zeros(4))


def test_every_cli_setting_is_a_name():
    rc, out, _ = run_cli("render", "--help")
    assert rc == 0
    for n in sdfmarch.Settings.names():
        assert "--" + n + " " in out or "--" + n + "\n" in out, n


def test_stages_then_shadows_whatever_the_keyword_order(tmp):
    a = sdfmarch.render("hero", width=40, height=24, shadows="hard", stages="diffuse,shadows")
    b = sdfmarch.render("hero", width=40, height=24, stages="diffuse,shadows", shadows="hard")
    assert a.settings.shadows == "hard" and np.array_equal(a.rgba, b.rgba)
    rc, _, err = run_cli("render", "--width", 40, "--height", 24, "--shadows", "hard", "--stages", "diffuse,shadows",
                         "--out", tmp / "x.png")
    assert rc == 0, err
    assert np.array_equal(sdfmarch.read_png(tmp / "x.png"), a.rgba[..., :3])
    soft = sdfmarch.render("hero", width=40, height=24, stages="diffuse,shadows")
    assert not np.array_equal(soft.rgba, a.rgba)  # hard and soft shadows differ


def test_stats_are_the_aovs_sums():
    r = sdfmarch.render("rings", width=48, height=32, aovs=True, isa="avx2", threads=1)
    st, v = r.stats, r.aovs
    assert st.isa == "avx2" and st.lanes == 8 and st.threads == 1 and st.seconds > 0
    assert st.pixels == 48 * 32 and st.ray_samples == 48 * 32
    assert st.primary_steps == v["steps"].sum()
    for k in sdfmarch.STAGES:
        assert st.samples[k] == v["samples_" + k].sum()
        assert st.samples_per_pixel[k] == pytest.approx(st.samples[k] / st.pixels)
        assert st.lane_utilisation[k] == pytest.approx(st.samples[k] / st.lane_slots[k])
        assert 0 < st.lane_utilisation[k] <= 1
    assert st.steps_per_pixel == pytest.approx(st.primary_steps / st.pixels)
    scalar = sdfmarch.render("rings", width=48, height=32, isa="scalar").stats
    assert scalar.lanes == 1 and all(u == 1.0 for u in scalar.lane_utilisation.values())


def test_summary_is_the_cli_line(tmp):
    rc, out, err = run_cli("render", "--scene", "grid", "--width", 40, "--height", 20, "--aa", 2, "--threads", 1,
                           "--out", tmp / "x.png")
    assert rc == 0, err
    py = sdfmarch.render("grid", width=40, height=20, aa=2, threads=1).stats.summary
    timing = re.compile(r": [0-9.]+ s, [0-9.]+ Mpx/s")
    assert timing.sub(": T", py) == timing.sub(": T", out.strip())


def test_compare_is_the_cli_compare():
    args = ["--scene", "rings", "--width", 48, "--height", 32, "--aa", 2, "--isa-a", "avx2"]
    rc, out, _ = run_cli("compare", *args)
    assert rc == 0
    c = sdfmarch.compare("rings", width=48, height=32, aa=2, isa_a="avx2")
    assert c["text"] == out.splitlines()[1]
    assert c["isa_a"] == "avx2" and c["isa_b"] == "scalar" and c["within_budget"]
    assert c["samples"] == 48 * 32 * 4 and c["pixels"] == 48 * 32
    assert c["hit_id_mismatch"] <= c["allowed_hit_id_mismatch"]
    same = sdfmarch.compare("hero", width=16, height=16, isa_a="sse4", isa_b="sse4")
    assert same["max_diff"] == 0 and same["hit_id_mismatch"] == 0 and same["step_mismatch"] == 0


def test_info_and_scenes_are_the_cli_s():
    rc, out, _ = run_cli("info")
    i = sdfmarch.info()
    assert out.startswith(i["report"] + "\n")
    assert "lanes: %d (%s)" % (i["lanes"], i["best"]) in out
    assert "scalar" in i["available"] and i["best"] in i["available"]
    rc, out, _ = run_cli("scenes")
    names = [line.split()[0] for line in out.splitlines() if line and not line[0].isspace()]
    assert [n for n, _ in sdfmarch.scenes()] == names
    for n in names:
        sc = sdfmarch.Scene.builtin(n)
        assert sc.name == n and sc.is_builtin and sc.orbit() == sc.camera


def test_default_camera_and_settings():
    r = sdfmarch.render(width=16, height=8)
    assert r.camera == sdfmarch.Scene.builtin("hero").camera and r.settings.width == 16
    assert r.rgba.shape == (8, 16, 4) and r.rgb.shape == (8, 16, 3) and r.aovs is None
    base = sdfmarch.Settings(width=16, height=8, view="depth")
    r2 = sdfmarch.render("hero", None, base, width=20)  # keywords apply over the settings given
    assert r2.settings.view == "depth" and r2.rgba.shape == (8, 20, 4) and base.width == 16


def test_skip_parts_by_name_same_image_fewer_part_evaluations():
    on = sdfmarch.render("hero", width=64, height=36, aovs=True, isa="avx2", threads=1)
    off = sdfmarch.render("hero", width=64, height=36, aovs=True, isa="avx2", threads=1, skip_parts="off")
    assert np.array_equal(on.rgba, off.rgba) and np.array_equal(on.rgb, off.rgb)
    for k, v in on.aovs.items():
        assert np.array_equal(v, off.aovs[k]), k
    assert off.stats.parts_evaluated == 0 and off.stats.parts_skipped == 0
    assert on.stats.parts_skipped > 0.4 * (on.stats.parts_evaluated + on.stats.parts_skipped)
    with pytest.raises(ValueError):
        sdfmarch.render("hero", width=8, height=8, skip_parts="sometimes")


def test_lane_refill_by_name_same_image_more_lanes_busy():
    whole = sdfmarch.render("rings", width=64, height=36, aovs=True, isa="avx2", threads=1)
    lanes = sdfmarch.render("rings", width=64, height=36, aovs=True, isa="avx2", threads=1, lane_refill="on")
    assert whole.settings.lane_refill == "off" and lanes.settings.lane_refill == "on"
    assert np.array_equal(whole.rgba, lanes.rgba) and np.array_equal(whole.rgb, lanes.rgb)
    for k, v in whole.aovs.items():
        assert np.array_equal(v, lanes.aovs[k]), k
    # The same samples; refilling lane by lane leaves fewer lanes idle in the primary march.
    assert whole.stats.primary_steps == lanes.stats.primary_steps
    assert lanes.stats.lane_utilisation["primary"] > whole.stats.lane_utilisation["primary"]
    with pytest.raises(ValueError):
        sdfmarch.render("hero", width=8, height=8, lane_refill="sometimes")
