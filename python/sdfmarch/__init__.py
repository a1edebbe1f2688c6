"""sdfmarch: render signed-distance-field scenes on the CPU into NumPy arrays.

    import sdfmarch
    r = sdfmarch.render("hero", width=640, height=360)
    r.rgba            # uint8 (360, 640, 4), the CLI's PNG
    r.rgb             # float32 (360, 640, 3), linear colour (the CLI's EXR)
    r.stats.summary   # the CLI's summary line

Image files: sdfmarch.write_png (pure Python) or sdfmarch.image (every format
OpenImageIO writes; imported on demand, so `import sdfmarch` stays light).
"""
from ._core import (STAGES, Camera, Render, Scene, Settings, Stats, compare, info, render, scenes)
from .png import read_png, write_png

__all__ = ["STAGES", "Camera", "Render", "Scene", "Settings", "Stats", "compare", "info", "render", "scenes",
           "read_png", "write_png"]
