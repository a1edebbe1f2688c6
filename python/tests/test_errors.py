"""Every bad input is a Python exception with the CLI's text (its "error: ..." line minus the prefix)."""
import concurrent.futures
import re

import pytest

import sdfmarch
from conftest import cli_error

# (CLI options, the same through the module)
SETTINGS = [
    (["--shadow-k", "-1"], lambda: sdfmarch.Settings(shadow_k=-1)),
    (["--shadow-k", "-1"], lambda: sdfmarch.render("hero", width=8, height=8, shadow_k=-1)),
    (["--shadow-k", "abc"], lambda: sdfmarch.Settings(shadow_k="abc")),
    (["--ao-samples", "2.5"], lambda: sdfmarch.Settings(ao_samples=2.5)),
    (["--aa", "17"], lambda: sdfmarch.Settings(aa=17)),
    (["--spec-power", "5000"], lambda: sdfmarch.Settings().set("spec-power", 5000)),
    (["--light-dir", "1,2"], lambda: sdfmarch.Settings(light_dir="1,2")),
    (["--light-dir", "0,0,0"], lambda: sdfmarch.render("hero", width=8, height=8, light_dir=(0, 0, 0))),
    (["--tmax", "0.05"], lambda: sdfmarch.render("hero", width=8, height=8, tmax=0.05)),
    (["--soft-step-min", "0.5", "--soft-step-max", "0.25"],
     lambda: sdfmarch.Settings(soft_step_min=0.5, soft_step_max=0.25).validate()),
    (["--view", "foo"], lambda: sdfmarch.Settings(view="foo")),
    (["--stages", "diffuse,foo"], lambda: sdfmarch.Settings(stages=["diffuse", "foo"])),
    (["--shadows", "foo"], lambda: sdfmarch.Settings(shadows="foo")),
    (["--normals", "x"], lambda: sdfmarch.Settings(normals="x")),
    (["--march", "x"], lambda: sdfmarch.Settings(march="x")),
]
CAMERAS = [
    (["--pitch", "90"], lambda: sdfmarch.Scene.builtin("hero").orbit(pitch=90)),
    (["--radius", "0"], lambda: sdfmarch.Camera.orbit((0, 0.8, 0), 0, 35, 18)),
    (["--fov", "180"], lambda: sdfmarch.render("hero", sdfmarch.Camera.orbit((0, 0.8, 0), 7, 35, 18, fov=180))),
    (["--look-from", "0,0.8,0", "--target", "0,0.8,0"], lambda: sdfmarch.Camera.look_at((0, 0.8, 0), (0, 0.8, 0))),
    (["--look-from", "0,5,0", "--target", "0,0,0"], lambda: sdfmarch.Camera.look_at((0, 5, 0), (0, 0, 0))),
]
OTHERS = [
    (["--scene", "nope"], lambda: sdfmarch.render("nope")),
    (["--scene", "nope"], lambda: sdfmarch.Scene.builtin("nope")),
    (["--isa", "foo"], lambda: sdfmarch.render("hero", width=8, height=8, isa="foo")),
    (["--packets", "foo"], lambda: sdfmarch.render("hero", width=8, height=8, packets="foo")),
]


CASES = SETTINGS + CAMERAS + OTHERS


@pytest.fixture(scope="module")
def cli_messages(tmp_path_factory):
    """The CLI's message for every case, the CLI runs side by side (each mostly waits for its start-up)."""
    out = tmp_path_factory.mktemp("cli")
    with concurrent.futures.ThreadPoolExecutor(8) as pool:
        runs = [pool.submit(cli_error, "render", "--width", 8, "--height", 8, *args, "--out", out / ("%d.png" % i))
                for i, (args, _) in enumerate(CASES)]
        return [r.result() for r in runs]


DASHED = [n for n in sdfmarch.Settings.names() if "-" in n]


def python_spelling(cli_text):
    """The CLI's message as Python words: setting names as keywords (shadow_k,
    not shadow-k), and the module's functions where the CLI names a command."""
    out = cli_text.replace("(see `sdfmarch scenes`)", "(see sdfmarch.scenes())")
    for n in DASHED:
        out = re.sub(r"(?<![\w-])" + re.escape(n) + r"(?![\w-])", n.replace("-", "_"), out)
    return out


@pytest.mark.parametrize("case", range(len(CASES)), ids=[" ".join(a) for a, _ in CASES])
def test_value_error_with_the_cli_text(cli_messages, case):
    with pytest.raises(ValueError) as e:
        CASES[case][1]()
    assert str(e.value) in {python_spelling(m) for m in cli_messages[case]}
    for n in DASHED:  # no CLI spelling is left
        assert not re.search(r"(?<![\w-])" + re.escape(n) + r"(?![\w-])", str(e.value)), (n, str(e.value))


def test_unknown_setting_names_the_choices_as_keywords():
    with pytest.raises(ValueError) as e:
        sdfmarch.Settings(shadow_kk=3)
    msg = str(e.value)
    assert msg.startswith("unknown setting 'shadow_kk': expected one of width, height, aa, ")
    for n in sdfmarch.Settings.names():
        assert n.replace("-", "_") in msg.split(": expected one of ")[1].split(", ")
    with pytest.raises(ValueError) as e:
        sdfmarch.render("hero", width=8, height=8, shadowk=3)
    assert str(e.value).startswith("unknown setting 'shadowk': expected one of ")
    assert ", shadow_k, " in str(e.value) and "shadow-k" not in str(e.value)
    with pytest.raises(ValueError, match=r"^invalid setting shadow_k = -1: allowed"):
        sdfmarch.Settings().shadow_k = -1
    with pytest.raises(ValueError, match=r"^invalid setting max_steps = 0: allowed"):
        sdfmarch.Settings().set("max-steps", 0)
    with pytest.raises(TypeError, match=r"^setting light_dir: expected a flat sequence"):
        sdfmarch.Settings(light_dir=[[1, 2, 3]])


def test_a_bad_scene_name_points_at_the_module():
    for f in (lambda: sdfmarch.render("nope"), lambda: sdfmarch.Scene.builtin("nope"), lambda: sdfmarch.compare("nope")):
        with pytest.raises(ValueError) as e:
            f()
        assert str(e.value) == "unknown scene 'nope': expected one of hero, grid, rings (see sdfmarch.scenes())"
    assert [n for n, _ in sdfmarch.scenes()] == ["hero", "grid", "rings"]


def test_wrong_types_are_type_errors():
    cases = [
        (lambda: sdfmarch.render("hero", "not a camera", width=8, height=8),
         "camera: expected a sdfmarch.Camera or None, got str"),
        (lambda: sdfmarch.render("hero", camera=42, width=8, height=8), "camera: expected a sdfmarch.Camera or None, got int"),
        (lambda: sdfmarch.render("hero", settings={"width": 8}), "settings: expected a sdfmarch.Settings or None, got dict"),
        (lambda: sdfmarch.render("hero", None, sdfmarch.Camera.orbit((0, 0, 0), 5, 0, 0)),
         "settings: expected a sdfmarch.Settings or None, got Camera"),
        (lambda: sdfmarch.compare("hero", camera="x", width=8, height=8), "camera: expected a sdfmarch.Camera or None, got str"),
        (lambda: sdfmarch.Scene.builtin("hero").orbit(yaw="left"), "yaw: expected a number, got str"),
        (lambda: sdfmarch.Scene.from_file(42), "path: expected a str or an os.PathLike, got int"),
    ]
    for f, text in cases:
        with pytest.raises(TypeError) as e:
            f()
        assert str(e.value) == text
    with pytest.raises(ValueError, match="unknown setting 'foo'"):
        sdfmarch.Settings()["foo"]
    with pytest.raises(ValueError, match="unknown setting 'foo'"):
        sdfmarch.render("hero", width=8, height=8, foo=1)


def test_bad_types_and_options():
    with pytest.raises(TypeError, match="bool"):
        sdfmarch.Settings(width=True)
    with pytest.raises(ValueError, match="invalid setting width = 64.5: allowed integer"):
        sdfmarch.Settings(width=64.5)
    with pytest.raises(ValueError, match="invalid option tileSize = 6: allowed a multiple of 4"):
        sdfmarch.render("hero", width=8, height=8, tile=6)
    with pytest.raises(ValueError, match=r"invalid option threads = 2000: allowed \[0, 1024\]"):
        sdfmarch.render("hero", width=8, height=8, threads=2000)
    with pytest.raises(ValueError, match="target: expected three numbers"):
        sdfmarch.Camera.orbit((0, 1), 5, 0, 0)
    with pytest.raises(ValueError, match="target: expected three comma-separated numbers x,y,z, got '1,2'"):
        sdfmarch.Scene.builtin("hero").orbit(target="1,2")
    with pytest.raises(TypeError):
        sdfmarch.render(42)
    with pytest.raises(TypeError, match="scene: expected a sdfmarch.Scene or a built-in scene name, got int"):
        sdfmarch.compare(42)


def test_a_failed_set_leaves_the_settings_unchanged():
    s = sdfmarch.Settings(shadow_k=4)
    with pytest.raises(ValueError):
        s.update(shadow_k=16, width=0)
    assert s.shadow_k == 4 and s.width == 1280
