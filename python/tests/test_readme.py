"""The README's Python example is python/examples/notebook.py verbatim, and it runs."""
import os
import subprocess
import sys

import numpy as np

import sdfmarch

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLE = os.path.join(HERE, "..", "examples", "notebook.py")
README = os.path.join(HERE, "..", "..", "README.md")


def test_readme_shows_the_example_verbatim():
    example = open(EXAMPLE).read().rstrip("\n")
    assert "```python\n" + example + "\n```" in open(README).read()


def test_the_example_runs_and_draws_its_three_panels(tmp):
    p = subprocess.run([sys.executable, EXAMPLE], cwd=tmp, capture_output=True, text=True, env=os.environ.copy())
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].startswith("hero 480x270 aa2 ") and lines[1].endswith("| PASS")
    img = sdfmarch.read_png(tmp / "python_example.png")
    assert img.shape == (270, 3 * 480, 3)
    scene = sdfmarch.Scene.builtin("hero")
    beauty = sdfmarch.render(scene, scene.orbit(yaw=60, pitch=12), width=480, height=270, aa=2, shadow_k=16)
    assert np.array_equal(img[:, :480], beauty.rgba[..., :3])
