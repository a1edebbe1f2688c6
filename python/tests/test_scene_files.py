"""Scenes from files, JSON strings and dicts: the same images as each other and as the CLI's --scene-file."""
import json
import os
import threading

import numpy as np
import pytest

import sdfmarch
from conftest import cli_error, run_cli

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
SCENES = os.path.join(ROOT, "scenes")

SMALL = dict(width=48, height=27)


def _same(a, b):
    assert np.array_equal(a.rgba, b.rgba) and np.array_equal(a.rgb, b.rgb)
    if a.aovs is not None:
        for k, v in a.aovs.items():
            assert np.array_equal(v, b.aovs[k]), k


def test_the_module_has_scene_files():
    assert sdfmarch.info()["scene_files"]


@pytest.mark.parametrize("name", ["hero", "grid", "rings"])
def test_file_json_and_dict_give_the_same_image_as_the_builtin(name):
    path = os.path.join(SCENES, name + ".json")
    text = open(path).read()
    f = sdfmarch.Scene.from_file(path)
    j = sdfmarch.Scene.from_json(text)
    d = sdfmarch.Scene.from_dict(json.loads(text))
    assert f.name == j.name == d.name == name and not f.is_builtin
    assert f.camera == d.camera == sdfmarch.Scene.builtin(name).camera
    renders = [sdfmarch.render(s, aovs=True, **SMALL) for s in (f, j, d)]
    _same(renders[0], renders[1])
    _same(renders[0], renders[2])
    _same(renders[0], sdfmarch.render(name, aovs=True, **SMALL))  # the files are the built-ins, node for node


def test_png_equals_the_cli_scene_file(tmp):
    path = os.path.join(SCENES, "rings.json")
    rc, _, err = run_cli("render", "--scene-file", path, "--width", 40, "--height", 30, "--yaw", 75, "--aa", 2,
                         "--view", "normals", "--out", tmp / "x.png")
    assert rc == 0, err
    s = sdfmarch.Scene.from_file(path)
    r = sdfmarch.render(s, s.orbit(yaw=75), width=40, height=30, aa=2, view="normals")
    assert np.array_equal(sdfmarch.read_png(tmp / "x.png"), r.rgba[..., :3])


def test_a_scene_s_settings_and_light_then_the_caller_s(tmp):
    doc = json.load(open(os.path.join(SCENES, "hero.json")))
    doc["settings"] = {"shadows": "hard", "stages": "diffuse,shadows,gamma", "max-steps": 64}
    doc["light"] = {"direction": [1, 2, -0.5], "strength": 1.5}
    s = sdfmarch.Scene.from_dict(doc)
    st = s.settings()
    assert (st.max_steps, st.shadows, st.stages, st.light_dir, st.sun_strength) == (64, "hard", "diffuse,shadows,gamma",
                                                                                   (1.0, 2.0, -0.5), 1.5)
    assert s.settings(max_steps=32).max_steps == 32
    file = tmp / "lit.json"
    file.write_text(json.dumps(doc))
    rc, _, err = run_cli("render", "--scene-file", file, "--width", 40, "--height", 24, "--max-steps", 100,
                         "--out", tmp / "x.png")
    assert rc == 0, err
    r = sdfmarch.render(s, **dict(width=40, height=24, max_steps=100))
    assert r.settings.max_steps == 100 and r.settings.shadows == "hard"
    assert np.array_equal(sdfmarch.read_png(tmp / "x.png"), r.rgba[..., :3])
    plain = sdfmarch.render("hero", width=40, height=24, max_steps=100)
    assert not np.array_equal(plain.rgba, r.rgba)


def test_compare_on_a_scene_file_is_the_cli_s():
    path = os.path.join(SCENES, "grid.json")
    rc, out, _ = run_cli("compare", "--scene-file", path, "--width", 40, "--height", 24, "--isa-a", "avx2")
    assert rc == 0
    c = sdfmarch.compare(sdfmarch.Scene.from_file(path), width=40, height=24, isa_a="avx2")
    assert c["text"] == out.splitlines()[1] and c["within_budget"]


BAD = [
    '{"sdfmarch": 1, "scene": {"type": "sphere", "radius": -1}}',
    '{"sdfmarch": 1, "scene": {"type": "spere", "radius": 1}}',
    '{"sdfmarch": 1,\n "scene": {"type": "sphere", "radius": 1},\n "settings": {"shadow-k": -2}}',
    '{"sdfmarch": 1, "scene": {"type": "sphere" "radius": 1}}',
    '{"sdfmarch": 1, "scene": {"type": "sphere", "radius": 1}, "settings": {"tmin": 5, "tmax": 2}}',
    '{"sdfmarch": 1, "scene": {"type": "sphere", "radius": 1}, "camera": {"radius": 5, "pitch": 95}}',
    # a NUL byte does not end the document: what follows it is not ignored
    '{"sdfmarch": 1, "scene": {"type": "sphere", "radius": 1}}\0garbage',
]


@pytest.mark.parametrize("text", BAD, ids=range(len(BAD)))
def test_bad_scenes_raise_the_cli_s_text(tmp, text):
    path = tmp / "bad.json"
    path.write_text(text)
    expected = cli_error("render", "--scene-file", path, "--width", 8, "--height", 8, "--out", tmp / "x.png")
    with pytest.raises(ValueError) as e:
        sdfmarch.Scene.from_file(str(path))
    assert str(e.value) in expected
    with pytest.raises(ValueError) as e:
        sdfmarch.Scene.from_json(text, name=str(path))
    assert str(e.value) in expected


def test_a_nul_byte_is_an_error_at_its_position():
    with pytest.raises(ValueError, match=r"^<string>:1:58: invalid JSON: .*unexpected NUL byte; expected end of input$"):
        sdfmarch.Scene.from_json('{"sdfmarch": 1, "scene": {"type": "sphere", "radius": 1}}\0garbage', name="<string>")


def test_a_fifo_is_refused_without_blocking(tmp):
    fifo = tmp / "scene.fifo"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="a FIFO \\(named pipe\\), not a regular file"):
        sdfmarch.Scene.from_file(str(fifo))


def test_bad_dicts_and_missing_files():
    with pytest.raises(ValueError, match="radius"):
        sdfmarch.Scene.from_dict({"sdfmarch": 1, "scene": {"type": "sphere", "radius": -1}})
    with pytest.raises(ValueError, match="no-such-file.json"):
        sdfmarch.Scene.from_file("/nonexistent/no-such-file.json")
    with pytest.raises(TypeError):
        sdfmarch.Scene.from_dict({"sdfmarch": 1, "scene": object()})  # json.dumps cannot write it


def test_loaded_scenes_render_concurrently_like_sequentially():
    scenes = [sdfmarch.Scene.from_file(os.path.join(SCENES, n + ".json")) for n in ("hero", "grid", "rings")]
    seq = [sdfmarch.render(s, aovs=True, **SMALL) for s in scenes]
    out = [None] * 9
    barrier = threading.Barrier(len(out))

    def work(i):
        barrier.wait()
        out[i] = sdfmarch.render(scenes[i % 3], aovs=True, **SMALL)

    ts = [threading.Thread(target=work, args=(i,)) for i in range(len(out))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for i, r in enumerate(out):
        _same(r, seq[i % 3])


def test_pruned_tapes_by_name_give_the_same_image():
    s = sdfmarch.Scene.from_file(os.path.join(SCENES, "field.json"))
    off = sdfmarch.render(s, aovs=True, prune_tapes="off", **SMALL)
    on = sdfmarch.render(s, aovs=True, prune_tapes="on", **SMALL)
    # The same image and channels; the shadow exit's bounds on pruned tapes
    # can be tighter (docs/bounds.md, "The bound tree"): never more shadow samples.
    shadow_off, shadow_on = off.aovs.pop("samples_shadow"), on.aovs.pop("samples_shadow")
    _same(off, on)
    assert np.all(shadow_on <= shadow_off)
    assert off.rgba.std() > 10  # a picture, not a blank frame
    with pytest.raises(ValueError):
        sdfmarch.render(s, prune_tapes="sometimes", **SMALL)


def test_compiled_tapes_by_name_give_the_same_image():
    s = sdfmarch.Scene.from_file(os.path.join(SCENES, "rings.json"))
    off = sdfmarch.render(s, aovs=True, tape_jit="off", **SMALL)
    on = sdfmarch.render(s, aovs=True, tape_jit="on", **SMALL)
    _same(off, on)
    assert on.rgba.std() > 10
    with pytest.raises(ValueError):
        sdfmarch.render(s, tape_jit="sometimes", **SMALL)


def test_from_file_takes_a_path_like():
    import pathlib

    path = pathlib.Path(SCENES) / "rings.json"
    a = sdfmarch.Scene.from_file(path)
    b = sdfmarch.Scene.from_file(str(path))
    c = sdfmarch.Scene.from_file(os.fsencode(str(path)))
    assert a.name == b.name == c.name == "rings"
    _same(sdfmarch.render(a, **SMALL), sdfmarch.render(b, **SMALL))
    with pytest.raises(ValueError, match="no-such-file.json: cannot open the scene file"):
        sdfmarch.Scene.from_file(pathlib.Path("/nonexistent/no-such-file.json"))
