"""Dense label maps from sparsely annotated ones, on numpy arrays.

Region-correspondence (maximal disc guided) shape-based interpolation, as the command line
``DiscGuidedInterpolation`` does it, and the closed surfaces of the interpolated labels.

Axis order (ITK's own Python convention): a label map is a 3-D numpy array indexed
``array[k, j, i]`` (C order, ``i`` fastest), the voxel of ITK index ``(i, j, k)``. Spacing and
origin are given in ITK order ``(x, y, z)``; ``direction`` is ITK's 3x3 matrix (column ``c`` is
the physical direction of index axis ``c``). ``axis`` and ``slices`` are ITK index axes and
indices, as on the command line: ``axis=2`` stacks the annotated slices along numpy axis 0,
``slices=[4, 8]`` means ``array[4]`` and ``array[8]``.

Oriented cross-sections (any poses, a sweep; the command line's ``--sections``):
:func:`interpolate_sections` and :func:`surface_sections` take a list of sections
``(array, spacing, origin, direction)`` (see :class:`Section`; :func:`read_sections` reads them
from a section list, a tracked sequence or a contour file) and the output grid, a reference
geometry or a spacing.

Errors: ``TypeError`` (not a 3-D array, a dtype that cannot hold labels, an argument of the wrong
type), ``ValueError`` (bad values, labels or geometry; the command line's messages),
``OSError`` (a file that cannot be read or written; ``FileNotFoundError`` when missing),
:class:`Cancelled` (the progress callback returned False).

Memory: ``memory_limit_mb`` (interpolate, surface, interpolate_sections, surface_sections), as
the command line's ``--memory-limit MB``: a run whose estimated memory (input, output, distance
and correspondence fields, surface lattices and meshes, and the package's own copy of a float
map) is above the limit is refused before it allocates, with ``ValueError`` and the command
line's message ("this run needs about ..., above the memory limit of ... (memory_limit_mb)"):
the command line treats the refusal as bad input (exit status 1), which is ``ValueError`` here.
None (the default) or 0: 80% of the physical memory.
"""

from collections import namedtuple

from ._discinterp import Cancelled, ITK_MAX_THREADS
from ._discinterp import interpolate as _interpolate
from ._discinterp import interpolate_sections as _interpolate_sections
from ._discinterp import read_image as _read_image
from ._discinterp import read_sections as _read_sections
from ._discinterp import surface as _surface
from ._discinterp import surface_sections as _surface_sections
from ._discinterp import write_image as _write_image

__all__ = ["interpolate", "surface", "Surface", "interpolate_sections", "surface_sections", "Section", "Geometry",
           "read_image", "read_sections", "write_image", "Cancelled", "METHODS", "LABEL_SLICES"]
__version__ = "@PROJECT_VERSION@"

#: The interpolation methods (``method=``), as on the command line.
METHODS = ("shape", "centroid", "disc-1999", "disc", "disc-aligned")

#: The rules for which slices are annotated for each label (``label_slices=``), as on the
#: command line's --label-slices.
LABEL_SLICES = ("auto", "shared", "per-label")

Surface = namedtuple("Surface", ["vertices", "faces", "volume", "voxel_volume", "closed"])
Surface.__doc__ = """The closed surface of one interpolated label.

vertices: (N, 3) float64, physical LPS coordinates in mm, (x, y, z).
faces: (M, 3) int64, vertex indices of each triangle, outward normals (counter-clockwise seen
    from outside).
volume: the enclosed volume in mm^3 (divergence theorem).
voxel_volume: the label's voxel count in the dense map times the voxel volume, mm^3.
closed: True when every edge is shared by exactly two consistently oriented triangles.
"""

Section = namedtuple("Section", ["array", "spacing", "origin", "direction"])
Section.__doc__ = """An oriented cross-section (a tuple; a dict with these keys is accepted too).

array: 2-D [j, i] (a plane) or 3-D [k, j, i] with exactly one axis of size 1, an integer dtype
    (or integer-valued floats). A 2-D array is the plane k = 0 of the 3-D array (1, j, i): its
    pixel (i, j) lies at origin + i*spacing[0]*direction[:, 0] + j*spacing[1]*direction[:, 1],
    its normal is direction[:, 2] and its thickness spacing[2].
spacing, origin: 3 numbers in ITK order (x, y, z), mm. direction: ITK's 3x3 matrix, any
    orthonormal pose (None: identity).
"""

Geometry = namedtuple("Geometry", ["spacing", "origin", "direction"])
Geometry.__doc__ = """The grid of a result: spacing and origin (x, y, z) and ITK's 3x3 direction
matrix, in the order write_image takes them: write_image(path, array, *geometry)."""


def interpolate(label_map, /, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None,
                method="disc-aligned", axis="auto", labels=None, slices=None, threads=None,
                progress=None, memory_limit_mb=None, label_slices="auto"):
    """Interpolates a sparsely annotated 3-D label map; returns the dense map.

    label_map: 3-D array indexed [k, j, i] of any integer dtype (int8..uint64), bool, or a
        float dtype whose values are all integers. C order is wrapped without a copy; Fortran
        order, non-contiguous views and non-native byte order are copied first.
    spacing, origin: 3 numbers in ITK order (x, y, z), mm. direction: ITK's 3x3 direction
        matrix (None: identity); it must be orthonormal.
    method: one of METHODS (default "disc-aligned").
    axis: "auto" or the ITK index axis 0, 1 or 2 along which the annotated slices are stacked
        (axis 2 is numpy axis 0).
    labels: labels to interpolate (default: every non-zero label); voxels of the others are kept.
    slices: the annotated slice indices along `axis` (needs an axis); by default a slice is
        annotated when it holds a voxel of the label. A listed empty slice caps the object.
    threads: number of work units (default: all cores).
    progress: None or a callable taking a float from 0 to 1, called with increasing values; if
        it returns False the computation stops and Cancelled is raised. An exception it raises
        stops the computation and propagates.
    memory_limit_mb: refuse (ValueError, before allocating) a run whose estimated memory is above
        this many megabytes (an integer from 1 to 2^40); None or 0: 80% of the physical memory.
    label_slices: which slices are annotated for each label, as the command line's
        --label-slices: "shared" (a slice that holds any label annotates every label; a label
        absent from it ends there, fading out by mid-gap), "per-label" (each label between its own
        slices; labels drawn on different slices are interpolated apart) or "auto" (default:
        per-label where the labels' own slices interleave, else shared).

    Warns (UserWarning) where every slice from the first to the last annotated one along the
    axis is annotated: nothing is interpolated and the result is the input (often an axis given
    in numpy's order: numpy axis 0 is ITK axis 2).

    Returns a new array of the input's shape and dtype (native byte order), C order. The result
    is identical, voxel for voxel, to the command line's on the same map and options. The GIL is
    released while computing: other Python threads run meanwhile (do not modify label_map from
    them while it runs: it is read in place).
    """
    return _interpolate(label_map, spacing, origin, direction, method, axis, labels, slices, threads,
                        progress, memory_limit_mb, label_slices)


def surface(label_map, /, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None,
            method="disc-aligned", axis="auto", labels=None, slices=None, threads=None,
            progress=None, surface_spacing=None, regularise=True, return_labels=False, memory_limit_mb=None,
            label_slices="auto"):
    """Interpolates like :func:`interpolate` and extracts the closed surface of every
    interpolated label.

    surface_spacing: the cell of the body-centred cubic lattice in mm (default: the finest
        spacing). regularise: False gives plain marching tetrahedra (the command line's
        --plain-surface). memory_limit_mb: as for :func:`interpolate` (the surfaces' lattices and
        meshes count too). label_slices: as for :func:`interpolate`.

    Returns a dict {label: Surface(vertices, faces, volume, voxel_volume, closed)} in label
    order; with return_labels=True, the pair (that dict, the dense label map).
    """
    entries, dense = _surface(label_map, spacing, origin, direction, method, axis, labels, slices,
                              threads, progress, surface_spacing, bool(regularise), memory_limit_mb,
                              label_slices)
    surfaces = {e["label"]: Surface(e["vertices"], e["faces"], e["volume"], e["voxel_volume"],
                                    e["closed"]) for e in entries}
    return (surfaces, dense) if return_labels else surfaces


def read_image(path):
    """Reads a 3-D label map (NRRD, NIfTI, MetaImage) with the command line's reader and checks.

    Returns (array, spacing, origin, direction): the array indexed [k, j, i] in the file's pixel
    type (uint8..uint64, int8..int64, float32, float64), spacing and origin as (x, y, z) tuples,
    direction as ITK's 3x3 matrix (float64 array). Raises FileNotFoundError for a missing file
    and OSError for one the command line would refuse (unreadable, truncated, 2-D, several
    components, bad geometry), with its message.
    """
    return _read_image(path)


def write_image(path, array, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None):
    """Writes a 3-D array indexed [k, j, i] as an image (.nrrd, .nhdr, .nii, .nii.gz, .mha,
    .mhd) in its dtype (bool is written as uint8), through a temporary file moved into place, so
    that a failure leaves no partial file. Raises OSError for a path that cannot be written
    (unsupported extension, missing or read-only folder), with the command line's message.
    """
    _write_image(path, array, spacing, origin, direction)


_SECTIONS_DOC = """
    sections: a sequence of oriented sections in sweep order, each a tuple (array, spacing,
        origin, direction) (see :class:`Section`; what read_sections returns) or a dict with
        those keys. All of one dtype: any integer dtype, bool, or a float dtype whose values are
        all integers; the result has that dtype. C-order arrays are wrapped without a copy.
    reference: the output grid as a geometry (shape, spacing, origin, direction) or a dict with
        those keys, shape in numpy order [k, j, i] (an array in its place gives its shape, so
        read_image's result may be passed as it is); its geometry only.
    spacing: instead of reference, isotropic voxels of this size (mm) over the sections'
        bounding box, axes along LPS. Give exactly one of reference and spacing.
    method, labels, threads, progress, memory_limit_mb: as for :func:`interpolate`.
"""


def interpolate_sections(sections, /, reference=None, spacing=None, method="disc-aligned", labels=None,
                         threads=None, progress=None, return_order=False, memory_limit_mb=None):
    array, geometry, order = _interpolate_sections(sections, reference, spacing, method, labels, threads, progress,
                                                   memory_limit_mb)
    geometry = Geometry(*geometry)
    return (array, geometry, order) if return_order else (array, geometry)


interpolate_sections.__doc__ = """Interpolates oriented cross-sections (any poses, a sweep) into a dense
    label map, as the command line's ``--sections ... --reference IMAGE | --spacing MM`` does,
    voxel for voxel.
""" + _SECTIONS_DOC + """
    Returns (array, geometry): the dense map on the output grid, indexed [k, j, i], and its
    :class:`Geometry` (spacing, origin, direction). With return_order=True, also the order in
    which the sections were interpolated (indices into sections; parallel sections are sorted
    by position). Errors as the command line's: fewer than two sections, two in one plane,
    neighbours more than 60 degrees apart, a 3-D array that is not one pixel thick (ValueError);
    sections of different dtypes (TypeError).
    """


def surface_sections(sections, /, reference=None, spacing=None, method="disc-aligned", labels=None, threads=None,
                     progress=None, surface_spacing=None, regularise=True, return_labels=False,
                     memory_limit_mb=None):
    entries, dense, geometry, _ = _surface_sections(sections, reference, spacing, method, labels, threads, progress,
                                                    surface_spacing, bool(regularise), memory_limit_mb)
    surfaces = {e["label"]: Surface(e["vertices"], e["faces"], e["volume"], e["voxel_volume"],
                                    e["closed"]) for e in entries}
    return (surfaces, dense, Geometry(*geometry)) if return_labels else surfaces


surface_sections.__doc__ = """Interpolates oriented sections like :func:`interpolate_sections` and
    extracts the closed surface of every interpolated label, as :func:`surface` does.
""" + _SECTIONS_DOC + """
    surface_spacing, regularise: as for :func:`surface`.

    Returns a dict {label: Surface(vertices, faces, volume, voxel_volume, closed)}; with
    return_labels=True, the triple (that dict, the dense map, its Geometry).
    """


def read_sections(path, contour_spacing=None):
    """Reads oriented sections with the command line's readers (``--sections``): a section list
    (a text file naming single-slice images, one a line, relative to its folder), a tracked
    sequence (.seq.mha, .seq.mhd, .seq.nrrd; frames whose transform status is not OK left out),
    or closed planar contours (.vtk, .vtp), rasterised at contour_spacing mm (required for them;
    the command line takes the output's finest spacing).

    Returns a list of :class:`Section` (array, spacing, origin, direction), each array 3-D
    [k, j, i] with one axis of size 1, in the files' pixel type (contours: uint16), ready for
    :func:`interpolate_sections`. Raises FileNotFoundError / OSError with the command line's
    message for files it refuses.
    """
    return [Section(*s) for s in _read_sections(path, contour_spacing)]
