"""The segment-editor effect's latency: computePreviewLabelmap on a merged label map of N^3
voxels (a sphere and an ellipsoid, every K-th axial slice drawn), run through the transcribed
Slicer host (effect_host.py): the temporary NRRD written, the CLI process, the result read
back. Prints a table; a benchmark, not a test.

    PYTHONPATH=build/python:test/slicer /usr/bin/python3 test/slicer/effect_latency.py \
        build/bin/DiscGuidedInterpolation [N=256] [K=8] [RUNS=3]
"""

import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import vtk
from vtk.util import numpy_support

import discinterp
import effect_host

cli = sys.argv[1]
n = int(sys.argv[2]) if len(sys.argv) > 2 else 256
k = int(sys.argv[3]) if len(sys.argv) > 3 else 8
runs = int(sys.argv[4]) if len(sys.argv) > 4 else 3
slicer = effect_host.install_stand_ins(cli)
effect = effect_host.load_effect(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "SlicerModule",
                                              "SegmentEditorDiscGuidedFillBetweenSlices",
                                              "SegmentEditorDiscGuidedFillBetweenSlicesLib", "SegmentEditorEffect.py"))
effect.setMRMLDefaults()
z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32) / n
labels = np.zeros((n, n, n), np.uint8)
labels[(x - 0.35) ** 2 + (y - 0.5) ** 2 + (z - 0.5) ** 2 < 0.2 ** 2] = 1
labels[((x - 0.72) / 0.12) ** 2 + ((y - 0.5) / 0.3) ** 2 + ((z - 0.5) / 0.35) ** 2 < 1] = 2
sparse = np.zeros_like(labels)
sparse[::k] = labels[::k]
merged = slicer.vtkOrientedImageData()
merged.SetExtent(0, n - 1, 0, n - 1, 0, n - 1)
merged.GetPointData().SetScalars(numpy_support.numpy_to_vtk(sparse.ravel(), deep=True,
                                                            array_type=vtk.VTK_UNSIGNED_CHAR))
merged.SetImageToWorldMatrix(vtk.vtkMatrix4x4())
effect_times, cli_times = [], []
with tempfile.TemporaryDirectory() as tmp:
    discinterp.write_image(os.path.join(tmp, "in.nrrd"), sparse)
    for _ in range(runs):
        out = slicer.vtkOrientedImageData()
        t = time.perf_counter()
        effect.computePreviewLabelmap(merged, out)
        effect_times.append(time.perf_counter() - t)
        t = time.perf_counter()
        subprocess.run([cli, os.path.join(tmp, "in.nrrd"), os.path.join(tmp, "out.nrrd")], check=True)
        cli_times.append(time.perf_counter() - t)
print("| map | effect's preview (s) | the CLI alone on the NRRD (s) |")
print("|---|---|---|")
print("| %d^3, 2 labels, every %dth slice | %.2f | %.2f |" % (n, k, np.median(effect_times), np.median(cli_times)))
