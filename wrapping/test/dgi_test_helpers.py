"""Helpers shared by the discinterp tests: an oblique, anisotropic geometry and the command
line's one-line message."""

import math

import numpy as np

# An oblique, anisotropic geometry: a rotation about z by 30 degrees.
_c, _s = math.cos(math.pi / 6), math.sin(math.pi / 6)
ROTATION = np.array([[_c, -_s, 0.0], [_s, _c, 0.0], [0.0, 0.0, 1.0]])
SPACING = (0.8, 0.9, 1.5)
ORIGIN = (-10.0, 4.5, 2.0)


def cli_message(result):
    """The command line's one-line message, without the "DiscGuidedInterpolation: error: " prefix."""
    prefix = "DiscGuidedInterpolation: error: "
    line = result.stderr.strip()
    assert result.returncode == 1 and line.startswith(prefix), result.stderr
    return line[len(prefix):]


def sparse_sphere(shape=(24, 28, 30), every=4, dtype=np.uint8):
    """A sphere and, beside it, a smaller second label, [k, j, i], kept on every `every`-th
    slice along numpy axis 0 (ITK axis 2) from the third."""
    k, j, i = np.mgrid[0:shape[0], 0:shape[1], 0:shape[2]].astype(float)
    a = np.zeros(shape, dtype)
    a[(i - 11) ** 2 + (j - 14) ** 2 + ((k - 12) * 1.2) ** 2 <= 8.5 ** 2] = 1
    a[(i - 24) ** 2 + (j - 14) ** 2 + ((k - 12) * 1.2) ** 2 <= 4.5 ** 2] = 2
    keep = np.zeros(shape[0], bool)
    keep[2::every] = True
    a[~keep] = 0
    return a
