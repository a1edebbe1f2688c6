import numpy as np, sdfmarch
scene = sdfmarch.Scene.builtin("hero")
cam = scene.orbit(yaw=60, pitch=12)                      # the default orbit, two numbers changed
r = sdfmarch.render(scene, cam, width=480, height=270, aa=2, shadow_k=16, aovs=True)
print(r.stats.summary)                                   # the CLI's line: ISA, lanes, time, samples per stage
n = sdfmarch.render(scene, cam, r.settings, view="normals")
steps = r.aovs["steps"] / (4 * 64.0)                     # uint32 (270, 480): steps summed over the 2x2 samples
heat = (255 * np.clip(np.stack([steps, steps**2, 0 * steps], -1), 0, 1)).astype(np.uint8)
print(sdfmarch.compare(scene, cam, r.settings, isa_b="scalar")["text"])
sdfmarch.write_png("python_example.png", np.hstack([r.rgba[..., :3], n.rgba[..., :3], heat]))  # or plt.imshow
