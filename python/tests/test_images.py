"""The module's arrays are the CLI's images: PNG byte for byte, EXR value for value."""
import os
import struct
import subprocess
import sys
import zlib

import numpy as np
import pytest

import sdfmarch
from conftest import run_cli

# (CLI options, the same render through the module)
CASES = [
    (["--scene", "hero", "--width", 64, "--height", 36],
     lambda: sdfmarch.render("hero", width=64, height=36)),
    (["--scene", "grid", "--width", 48, "--height", 32, "--view", "normals", "--isa", "sse4"],
     lambda: sdfmarch.render(sdfmarch.Scene.builtin("grid"), width=48, height=32, view="normals", isa="sse4")),
    (["--scene", "rings", "--width", 40, "--height", 24, "--aa", 2, "--stages", "diffuse,shadows,gamma",
      "--shadows", "hard", "--isa", "scalar"],
     lambda: sdfmarch.render("rings", shadows="hard", stages="diffuse,shadows,gamma", width=40, height=24, aa=2,
                             isa="scalar")),
    (["--width", 50, "--height", 30, "--yaw", 60, "--pitch", 10, "--shadow-k", 16, "--light-dir", "1,2,0.5",
      "--march", "relaxed", "--packets", "plain", "--threads", 1],
     lambda: sdfmarch.render("hero", sdfmarch.Scene.builtin("hero").orbit(yaw=60, pitch=10),
                             sdfmarch.Settings(width=50, height=30, shadow_k=16, light_dir=(1, 2, 0.5), march="relaxed"),
                             packets="plain", threads=1)),
    (["--width", 32, "--height", 32, "--look-from", "3,2,4", "--target", "0,0.5,0", "--fov", 60, "--view", "steps"],
     lambda: sdfmarch.render("hero", sdfmarch.Camera.look_at((3, 2, 4), (0, 0.5, 0), fov=60), width=32, height=32,
                             view="steps")),
    (["--scene", "grid", "--width", 36, "--height", 20, "--view", "depth", "--tmax", 12.5, "--tile", 8],
     lambda: sdfmarch.render("grid", width=36, height=20, view="depth", tmax=12.5, tile=8)),
]


@pytest.mark.parametrize("args,py", CASES, ids=[" ".join(map(str, a)) for a, _ in CASES])
def test_png_equals_cli_byte_for_byte(tmp, args, py):
    out = tmp / "cli.png"
    rc, _, err = run_cli("render", *args, "--out", out)
    assert rc == 0, err
    png = sdfmarch.read_png(out)
    r = py()
    assert r.rgba.dtype == np.uint8 and r.rgba.shape == png.shape[:2] + (4,)
    assert png.shape[2] == 3
    assert np.array_equal(r.rgba[..., :3], png)
    assert (r.rgba[..., 3] == 255).all()
    assert r.rgb.dtype == np.float32 and r.rgb.shape == png.shape


@pytest.mark.parametrize("args,py", CASES[:4], ids=[" ".join(map(str, a)) for a, _ in CASES[:4]])
def test_exr_and_aovs_equal_cli(tmp, args, py):
    import sdfmarch.image as image

    out, aov = tmp / "cli.exr", tmp / "aov.exr"
    rc, _, err = run_cli("render", *args, "--out", out, "--aov", aov)
    assert rc == 0, err
    rgb, names = image.read_image(out)
    assert names == ["R", "G", "B"]
    a, anames = image.read_image(aov)
    ch = {n: a[..., i] for i, n in enumerate(anames)}
    r = _with_aovs(py, args)
    assert np.array_equal(r.rgb, rgb)  # float32 both ways: value for value
    v = r.aovs
    assert np.array_equal(np.stack([ch["R"], ch["G"], ch["B"]], -1), r.rgb)
    assert np.array_equal(ch["Z"], v["t"])
    assert np.array_equal(np.stack([ch["N.x"], ch["N.y"], ch["N.z"]], -1), v["normal"])
    assert np.array_equal(np.stack([ch["albedo.R"], ch["albedo.G"], ch["albedo.B"]], -1), v["albedo"])
    for k in ("ao", "shadow"):
        assert np.array_equal(ch[k], v[k])
    assert np.array_equal(ch["id"], v["id"].astype(np.float32))
    assert np.array_equal(ch["steps"], v["steps"].astype(np.float32))
    for s in sdfmarch.STAGES:
        assert np.array_equal(ch["samples." + s], v["samples_" + s].astype(np.float32))
    assert v["id"].dtype == np.int32 and v["steps"].dtype == np.uint32 and v["t"].shape == r.rgb.shape[:2]
    assert np.isinf(v["t"][v["id"] == -1]).all() and np.isfinite(v["t"][v["id"] >= 0]).all()


def _with_aovs(py, args):
    """Re-runs a case's render with aovs=True (the lambdas do not take it), on
    the same backend and packet feed (the feeds differ in shadow sample counts:
    only the stream has the shadow early exit)."""
    r = py()
    feed = {"packets": args[args.index("--packets") + 1]} if "--packets" in args else {}
    again = sdfmarch.render(r.scene, r.camera, r.settings, aovs=True, isa=r.stats.isa, **feed)
    assert np.array_equal(again.rgba, r.rgba) and np.array_equal(again.rgb, r.rgb)
    return again


def test_module_writes_the_cli_images(tmp):
    import sdfmarch.image as image

    r = sdfmarch.render("rings", width=40, height=20, aovs=True)
    sdfmarch.write_png(tmp / "a.png", r)
    image.write_image(str(tmp / "b.png"), r)
    image.write_image(tmp / "c.exr", r)
    image.write_aov_exr(tmp / "d.exr", r)
    rc, _, err = run_cli("render", "--scene", "rings", "--width", 40, "--height", 20, "--out", tmp / "cli.png",
                         "--aov", tmp / "cli.exr")
    assert rc == 0, err
    cli = (tmp / "cli.png").read_bytes()
    assert (tmp / "b.png").read_bytes() == cli  # the same library wrote both
    assert np.array_equal(sdfmarch.read_png(tmp / "a.png"), r.rgba)
    assert np.array_equal(image.read_image(tmp / "c.exr")[0], r.rgb)
    assert np.array_equal(image.read_image(tmp / "d.exr")[0], image.read_image(tmp / "cli.exr")[0])
    with pytest.raises(ValueError, match="aovs=True"):
        image.write_aov_exr(tmp / "e.exr", sdfmarch.render("rings", width=8, height=8))
    with pytest.raises(RuntimeError):
        image.write_image(tmp / "f.nosuchformat", r)


def test_import_does_not_load_openimageio():
    code = ("import sdfmarch\n"
            "sdfmarch.render('hero', width=8, height=8)\n"
            "maps = lambda: open('/proc/self/maps').read()\n"
            "assert 'OpenImageIO' not in maps(), 'import sdfmarch loaded OpenImageIO'\n"
            "import sdfmarch.image\n"
            "assert 'OpenImageIO' in maps()\n")
    subprocess.run([sys.executable, "-c", code], check=True, env=os.environ.copy())


def _png_bytes(tmp, a):
    sdfmarch.write_png(tmp / "ok.png", a)
    return (tmp / "ok.png").read_bytes()


def test_write_png_refuses_an_empty_image(tmp):
    for shape in [(0, 4, 4), (4, 0, 3), (0, 0, 4)]:
        with pytest.raises(ValueError, match=r"write_png: the image is empty"):
            sdfmarch.write_png(tmp / "e.png", np.zeros(shape, dtype=np.uint8))
        assert not (tmp / "e.png").exists()


def test_read_png_says_a_corrupt_file_is_corrupt(tmp):
    a = (np.arange(6 * 5 * 4) % 251).astype(np.uint8).reshape(6, 5, 4)
    good = _png_bytes(tmp, a)
    assert np.array_equal(sdfmarch.read_png(tmp / "ok.png"), a)
    ihdr_end = 8 + 12 + 13
    idat_at = ihdr_end
    (idat_len,) = struct.unpack(">I", good[idat_at:idat_at + 4])
    flipped = bytearray(good)
    flipped[idat_at + 8 + 2] ^= 0xFF  # a byte of the compressed data: its CRC no longer holds
    no_ihdr = good[:8] + good[ihdr_end:]
    cases = {
        "truncated in the image data": good[:idat_at + 8 + idat_len // 2],
        "truncated in a chunk header": good[:ihdr_end + 5],
        "a flipped byte": bytes(flipped),
        "no IHDR": no_ihdr,
        "only the signature": good[:8],
    }
    for what, data in cases.items():
        (tmp / "bad.png").write_bytes(data)
        with pytest.raises(ValueError, match=r"bad\.png: corrupt PNG file: ") as e:
            sdfmarch.read_png(tmp / "bad.png")
        assert "corrupt PNG file" in str(e.value), what
    # Data that decompresses to the wrong size, with valid CRCs.
    raw = zlib.compress(b"\x00" * 7)
    idat = struct.pack(">I", len(raw)) + b"IDAT" + raw + struct.pack(">I", zlib.crc32(b"IDAT" + raw) & 0xFFFFFFFF)
    (tmp / "bad.png").write_bytes(good[:ihdr_end] + idat + good[-12:])
    with pytest.raises(ValueError, match=r"corrupt PNG file: the image data holds 7 bytes"):
        sdfmarch.read_png(tmp / "bad.png")
    # Not zlib data at all.
    junk = b"not zlib"
    idat = struct.pack(">I", len(junk)) + b"IDAT" + junk + struct.pack(">I", zlib.crc32(b"IDAT" + junk) & 0xFFFFFFFF)
    (tmp / "bad.png").write_bytes(good[:ihdr_end] + idat + good[-12:])
    with pytest.raises(ValueError, match=r"corrupt PNG file: the image data does not decompress"):
        sdfmarch.read_png(tmp / "bad.png")
