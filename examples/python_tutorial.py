"""tviv from Python, in six steps. Run from the repository after building:

    PYTHONPATH=build/python python3 examples/python_tutorial.py [OUTPUT_FOLDER]

Every step is the library the `tviv` command runs; the comments name the matching command.
"""
import os
import sys

import numpy as np

import tviv

out = sys.argv[1] if len(sys.argv) > 1 else "."

# 1. Read a series. A path (.pvd, .csv, .vti, a list of files), "GRID+Q" for PLOT3D, or a
#    synthetic field name, as `tviv ... --data` takes; steps "i:j" are 1-based and inclusive.
#    tviv.synthetic() also sets the grid size and step count (--synth-dims, --synth-steps).
series = tviv.synthetic("blobs", dims=(16, 16, 16), steps=3)
print(series, "times", series.times)
f0 = series.values(0).reshape(series.dims[::-1])  # node values of step 0, as (z, y, x), no copy
print("step 0: f in [%.2f, %.2f]" % (f0.min(), f0.max()))

# 2. Extract the 4D interval volume 20 <= f <= 40 (`tviv extract`). The GIL is released while it
#    runs; progress(done, total) is called after each step pair.
volume = tviv.extract(series, 20, 40, progress=lambda done, total: print(f"  pair {done}/{total}"))
print(volume)
points, simplices = volume.points, volume.simplices  # (N, 4) float64, (M, 5) uint32: views
print("points", points.shape, "simplices", simplices.shape,
      "shares the C++ storage:", points.base is volume)

# 3. Validate it (`tviv validate --json`): facets, exact orientations, slices, TetGen.
report = tviv.validate(volume, series, 20, 40)
print("validation passed:", report["validation"]["passed"])
for check in report["validation"]["checks"]:
    print(f"  {check['name']}: {'ok' if check['passed'] else 'FAILED'}")

# 4. Project along t to tetrahedra carrying t and dt (`tviv project`).
tets = tviv.project(volume, series)
print(tets, "largest dt %.3f" % float(tets.dt.max()))

# 5. Render (`tviv render --effects volume`): an (H, W, 4) float32 image, RGB and opacity in
#    [0, 1]. Given the series, extraction and projection are streamed pair by pair.
image = tviv.render(series, 20, 40, width=200, height=200)
print("image", image.shape, "covered pixels:", int((image[..., 3] > 0.01).sum()))

# 6. Save it: the library's PNG writer, or matplotlib where installed.
png = os.path.join(out, "blobs_20_40.png")
tviv.write_png(png, image)
print("wrote", png)
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.imshow(np.clip(image[..., :3], 0, 1))
    plt.axis("off")
    plt.savefig(os.path.join(out, "blobs_20_40_matplotlib.png"), bbox_inches="tight")
    print("wrote", os.path.join(out, "blobs_20_40_matplotlib.png"))
except ImportError:
    pass
