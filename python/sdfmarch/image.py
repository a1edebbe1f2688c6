"""Image files through the library's sdfmarch::image (OpenImageIO).

Importing this module loads OpenImageIO (slow: some 260 shared libraries);
`import sdfmarch` alone does not.

    import sdfmarch, sdfmarch.image
    r = sdfmarch.render("hero", width=320, height=180, aovs=True)
    sdfmarch.image.write_image("hero.png", r)       # format by extension; .exr holds float RGB
    sdfmarch.image.write_aov_exr("hero.exr", r)     # every channel, like the CLI's --aov
    pixels, names = sdfmarch.image.read_image("hero.exr")
"""
import numpy as _np

from . import _image


def write_image(path, image):
    """Writes a Render (8-bit formats from .rgba, float formats from .rgb) or a
    uint8 array (height, width, 3 or 4), whole or not at all."""
    if hasattr(image, "rgba") and hasattr(image, "rgb"):
        _image.write_render(str(path), image)
    else:
        a = _np.asarray(image)
        if a.dtype != _np.uint8:
            raise ValueError("write_image: expected a Render or a uint8 array, got dtype %s" % a.dtype)
        _image.write_rgba(str(path), a)


def write_aov_exr(path, render):
    """OpenEXR with colour and every AOV channel (the CLI's --aov); the render needs aovs=True."""
    _image.write_aov_exr(str(path), render)


def read_image(path):
    """Any image OpenImageIO reads: (float32 array (height, width, channels), channel names)."""
    return _image.read_image(str(path))
