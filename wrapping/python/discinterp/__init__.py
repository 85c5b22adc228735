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

Image objects: wherever a label map or a section is taken, a SimpleITK image, an ``itk.Image``
or a nibabel image may be given instead of an array; its spacing, origin and direction are used
(a nibabel image's RAS affine and [i, j, k] data are converted to ITK's LPS and [k, j, i]), and
the dense map comes back as the same kind of image with the same geometry. An object that carries
a geometry but is none of these is refused rather than taken as a bare array.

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

import sys
from collections import namedtuple

import numpy as _np

from ._discinterp import Cancelled, ITK_MAX_THREADS
from ._discinterp import interpolate as _interpolate
from ._discinterp import interpolate_sections as _interpolate_sections
from ._discinterp import read_image as _read_image
from ._discinterp import read_sections as _read_sections
from ._discinterp import read_segmentation as _read_segmentation
from ._discinterp import read_structure_set as _read_structure_set
from ._discinterp import surface as _surface
from ._discinterp import surface_sections as _surface_sections
from ._discinterp import write_image as _write_image
from ._discinterp import write_segmentation as _write_segmentation

__all__ = ["interpolate", "surface", "Surface", "interpolate_sections", "surface_sections", "Section", "Geometry",
           "read_image", "read_sections", "write_image", "read_structure_set", "read_segmentation", "Cancelled",
           "METHODS", "LABEL_SLICES"]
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


_LPS_FROM_RAS = _np.diag([-1.0, -1.0, 1.0])
_GEOMETRY_ATTRIBUTES = ("GetSpacing", "GetOrigin", "GetDirection", "affine", "spacing", "origin", "direction")


def _library(obj):
    """The imaging library an object's class comes from, by its module's top-level name."""
    return (getattr(type(obj), "__module__", "") or "").split(".")[0]


class _Adapter:
    """A label map given as an array or as an image object: the [k, j, i] array, its geometry
    (ITK order, LPS) and how to return a result array as the caller's kind."""

    def __init__(self, array, spacing, origin, direction, wrap=None, kind="array"):
        self.array, self.spacing, self.origin, self.direction = array, spacing, origin, direction
        self._wrap, self.kind = wrap, kind

    def wrap(self, result):
        return self._wrap(result) if self._wrap else result


def _flat_direction(direction):
    """ITK's 3x3 direction matrix from a 3x3 or a flat 9-element (row-major, SimpleITK's
    GetDirection) sequence; None stays None."""
    if direction is None:
        return None
    d = _np.asarray(direction, dtype=float)
    return d.reshape(3, 3) if d.shape == (9,) else d


def _simpleitk(image, module):
    if image.GetDimension() != 3 or image.GetNumberOfComponentsPerPixel() != 1:
        raise TypeError("the SimpleITK image must be 3-D with one component per pixel; it is %d-D with %d"
                        % (image.GetDimension(), image.GetNumberOfComponentsPerPixel()))

    def wrap(result):
        out = module.GetImageFromArray(result)
        out.CopyInformation(image)
        return out

    return _Adapter(module.GetArrayViewFromImage(image), tuple(image.GetSpacing()), tuple(image.GetOrigin()),
                    _flat_direction(image.GetDirection()), wrap, "SimpleITK image")


def _itk(image, module):
    array = module.array_view_from_image(image)
    if array.ndim != 3:
        raise TypeError("the itk.Image must be 3-D with scalar pixels; its array view is %d-D" % array.ndim)
    spacing = tuple(float(v) for v in image.GetSpacing())
    direction = _np.asarray(module.array_from_matrix(image.GetDirection()), dtype=float)
    # The array starts at the largest possible region's index, which need not be 0.
    start = _np.asarray([int(v) for v in image.GetLargestPossibleRegion().GetIndex()], dtype=float)
    origin = tuple(_np.asarray([float(v) for v in image.GetOrigin()]) + direction @ (_np.asarray(spacing) * start))

    def wrap(result):
        out = module.image_from_array(result)
        out.SetSpacing(spacing)
        out.SetOrigin(origin)
        out.SetDirection(image.GetDirection())
        return out

    return _Adapter(array, spacing, origin, direction, wrap, "itk.Image")


def _nibabel(image):
    data = _np.asanyarray(image.dataobj)
    if data.ndim != 3:
        raise TypeError("the nibabel image must be 3-D; its data is %d-D" % data.ndim)
    lps = _LPS_FROM_RAS @ _np.asarray(image.affine, dtype=float)[:3, :4]
    spacing = _np.linalg.norm(lps[:, :3], axis=0)
    if not _np.all(spacing > 0):
        raise ValueError("the nibabel image's affine has a zero column (spacing %s)" % (tuple(spacing),))
    affine, header, cls = image.affine, image.header, type(image)

    def wrap(result):
        return cls(_np.ascontiguousarray(result.transpose(2, 1, 0)), affine, header)

    # nibabel's [i, j, k] is numpy's [k, j, i] reversed: a view, which the module copies.
    return _Adapter(data.transpose(2, 1, 0), tuple(spacing), tuple(lps[:, 3]), lps[:, :3] / spacing, wrap,
                    "nibabel image")


def _adapt(obj, name, spacing=None, origin=None, direction=None):
    """An array or an image object as an _Adapter. Geometry arguments go with arrays only."""
    library = _library(obj)
    adapter = None
    if library == "SimpleITK" and hasattr(obj, "GetSpacing") and "SimpleITK" in sys.modules:
        adapter = _simpleitk(obj, sys.modules["SimpleITK"])
    elif library == "itk" and hasattr(obj, "GetSpacing") and "itk" in sys.modules:
        adapter = _itk(obj, sys.modules["itk"])
    elif library == "nibabel" and hasattr(obj, "affine") and hasattr(obj, "dataobj"):
        adapter = _nibabel(obj)
    if adapter:
        given = [n for n, v in (("spacing", spacing), ("origin", origin), ("direction", direction)) if v is not None]
        if given:
            raise TypeError("%s is a %s, which carries its own geometry; do not also give %s"
                            % (name, adapter.kind, ", ".join(given)))
        return adapter
    if obj is None or isinstance(obj, (str, bytes)) or hasattr(obj, "__fspath__"):
        hint = " (a file name? read it first: discinterp.read_image(path))" if obj is not None else ""
        raise TypeError("%s must be a 3-D array indexed [k, j, i] or a SimpleITK, itk or nibabel image; got %s%s"
                        % (name, type(obj).__name__, hint))
    carried = [a for a in _GEOMETRY_ATTRIBUTES if hasattr(obj, a)]
    if carried and not isinstance(obj, _np.ndarray):
        raise TypeError("%s is a %s.%s, which carries a geometry (%s) but is not a SimpleITK, itk or nibabel image: "
                        "pass its array [k, j, i] with spacing=, origin= and direction= instead, so that the "
                        "geometry is not lost" % (name, type(obj).__module__, type(obj).__name__, carried[0]))
    return _Adapter(obj, (1.0, 1.0, 1.0) if spacing is None else spacing, (0.0, 0.0, 0.0) if origin is None else origin,
                    _flat_direction(direction))


def _same_float(array, dense):
    """The module computes float16 and longdouble maps as float64; the result has the input's
    dtype, as documented."""
    dtype = getattr(array, "dtype", None)
    if dtype is not None and dtype.kind == "f" and dtype != dense.dtype:
        return dense.astype(dtype)
    return dense


def _section(section, k):
    """A section given as an image object becomes (array, spacing, origin, direction)."""
    library = _library(section)
    if library in ("SimpleITK", "itk", "nibabel"):
        a = _adapt(section, "section %d" % k)
        return (a.array, a.spacing, a.origin, a.direction)
    if isinstance(section, (tuple, list)) and len(section) == 4:
        return (section[0], section[1], section[2], _flat_direction(section[3]))
    return section


def _reference(reference):
    """A reference given as an image object becomes (shape, spacing, origin, direction), and the
    way to return the result as that kind of image."""
    library = _library(reference)
    if library in ("SimpleITK", "itk", "nibabel"):
        a = _adapt(reference, "reference")
        return (tuple(_np.shape(a.array)), a.spacing, a.origin, a.direction), a
    return reference, None


def interpolate(label_map, /, spacing=None, origin=None, direction=None,
                method="disc-aligned", axis="auto", labels=None, slices=None, threads=None,
                progress=None, memory_limit_mb=None, label_slices="auto"):
    """Interpolates a sparsely annotated 3-D label map; returns the dense map.

    label_map: 3-D array indexed [k, j, i] of any integer dtype (int8..uint64), bool, or a
        float dtype whose values are all integers. C order is wrapped without a copy; Fortran
        order, non-contiguous views and non-native byte order are copied first. Or a SimpleITK,
        itk or nibabel image (see the module's note): its geometry is used, and the result is
        the same kind of image.
    spacing, origin: 3 numbers in ITK order (x, y, z), mm (None: 1 mm and 0, for an array; an
        image object has its own). direction: ITK's 3x3 direction matrix, or its 9 entries row
        by row as SimpleITK's GetDirection gives them (None: identity); it must be orthonormal.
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
    a = _adapt(label_map, "label_map", spacing, origin, direction)
    dense = _interpolate(a.array, a.spacing, a.origin, a.direction, method, axis, labels, slices, threads,
                         progress, memory_limit_mb, label_slices)
    return a.wrap(_same_float(a.array, dense))


def surface(label_map, /, spacing=None, origin=None, direction=None,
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
    order (vertices in physical LPS mm, also for a nibabel image); with return_labels=True, the
    pair (that dict, the dense label map, as the input's kind).
    """
    a = _adapt(label_map, "label_map", spacing, origin, direction)
    entries, dense = _surface(a.array, a.spacing, a.origin, a.direction, method, axis, labels, slices,
                              threads, progress, surface_spacing, bool(regularise), memory_limit_mb,
                              label_slices)
    surfaces = {e["label"]: Surface(e["vertices"], e["faces"], e["volume"], e["voxel_volume"],
                                    e["closed"]) for e in entries}
    return (surfaces, a.wrap(_same_float(a.array, dense))) if return_labels else surfaces


def read_image(path):
    """Reads a 3-D label map (NRRD, NIfTI, MetaImage) with the command line's reader and checks.

    Returns (array, spacing, origin, direction): the array indexed [k, j, i] in the file's pixel
    type (uint8..uint64, int8..int64, float32, float64), spacing and origin as (x, y, z) tuples,
    direction as ITK's 3x3 matrix (float64 array). Raises FileNotFoundError for a missing file
    and OSError for one the command line would refuse (unreadable, truncated, 2-D, several
    components, bad geometry), with its message.
    """
    return _read_image(path)


def write_image(path, array, spacing=None, origin=None, direction=None, segments=None):
    """Writes a 3-D array indexed [k, j, i] as an image (.nrrd, .nhdr, .nii, .nii.gz, .mha,
    .mhd) in its dtype (bool is written as uint8), through a temporary file moved into place, so
    that a failure leaves no partial file. A SimpleITK, itk or nibabel image is written with its
    own geometry. Raises OSError for a path that cannot be written (unsupported extension,
    missing or read-only folder), with the command line's message.

    With segments (a list of dicts with "label", "name" and optionally "colour" (r, g, b from 0 to
    1), "id", "layer", "fields", as read_segmentation gives them), path must be a .seg.nrrd: the
    array (or a list of arrays, one a layer, for overlapping segments) is written as a 3D Slicer
    segmentation with those segments and their extents.
    """
    if segments is not None:
        layers = list(array) if isinstance(array, (list, tuple)) else [array]
        adapted = [_adapt(layer, "layer", spacing, origin, direction) for layer in layers]
        a = adapted[0]
        _write_segmentation(path, [x.array for x in adapted], list(segments), a.spacing, a.origin, a.direction)
        return
    a = _adapt(array, "array", spacing, origin, direction)
    _write_image(path, a.array, a.spacing, a.origin, a.direction)


def read_structure_set(path, contour_spacing, skip_invalid_contours=False):
    """Reads a DICOM RT structure set with the command line's reader (``--sections plan.dcm``).

    Returns a dict: "structures", one dict per ROI with CLOSED_PLANAR contours in ROI order
    ({"label": 1, 2, ..., "name", "number": the ROINumber, "colour": (r, g, b) from 0 to 1 or
    None, "layer", "type": RTROIInterpretedType}); "layers", per layer (structures that overlap
    are in different layers) the list of :class:`Section` of its structures' contours rasterised
    at contour_spacing mm, ready for :func:`interpolate_sections`; "notes", what was left out
    (POINT and open contours, invalid contours with skip_invalid_contours); "frame_of_reference".
    Raises OSError with the command line's message for a file it refuses (another SOP class, a
    contour defect naming the ROI and the contour, ...).
    """
    result = _read_structure_set(path, contour_spacing, bool(skip_invalid_contours))
    result["layers"] = [[Section(*s) for s in layer] for layer in result["layers"]]
    return result


def read_segmentation(path):
    """Reads a 3D Slicer segmentation (.seg.nrrd) with the command line's reader.

    Returns a dict: "layers", one array [k, j, i] per layer (segments that overlap lie in
    different layers); "segments", one dict per segment ({"label": its LabelValue, "layer",
    "name", "id", "colour", "fields": its other keys such as Tags}); "spacing", "origin",
    "direction". Raises OSError for a file whose segment keys contradict its data.
    """
    return _read_segmentation(path)


_SECTIONS_DOC = """
    sections: a sequence of oriented sections in sweep order, each a tuple (array, spacing,
        origin, direction) (see :class:`Section`; what read_sections returns) or a dict with
        those keys. All of one dtype: any integer dtype, bool, or a float dtype whose values are
        all integers; the result has that dtype. C-order arrays are wrapped without a copy.
    reference: the output grid as a geometry (shape, spacing, origin, direction) or a dict with
        those keys, shape in numpy order [k, j, i] (an array in its place gives its shape, so
        read_image's result may be passed as it is); its geometry only. Or a SimpleITK, itk or
        nibabel image, whose grid it is; the dense map then comes back as that kind of image.
        Sections may be such images too.
    spacing: instead of reference, isotropic voxels of this size (mm) over the sections'
        bounding box, axes along LPS. Give exactly one of reference and spacing.
    method, labels, threads, progress, memory_limit_mb: as for :func:`interpolate`.
"""


def interpolate_sections(sections, /, reference=None, spacing=None, method="disc-aligned", labels=None,
                         threads=None, progress=None, return_order=False, memory_limit_mb=None):
    sections = [_section(s, k) for k, s in enumerate(sections)] if isinstance(sections, (list, tuple)) else sections
    reference, like = _reference(reference)
    array, geometry, order = _interpolate_sections(sections, reference, spacing, method, labels, threads, progress,
                                                   memory_limit_mb)
    geometry = Geometry(*geometry)
    array = like.wrap(array) if like else array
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
    sections = [_section(s, k) for k, s in enumerate(sections)] if isinstance(sections, (list, tuple)) else sections
    reference, like = _reference(reference)
    entries, dense, geometry, _ = _surface_sections(sections, reference, spacing, method, labels, threads, progress,
                                                    surface_spacing, bool(regularise), memory_limit_mb)
    dense = like.wrap(dense) if like else dense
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
    closed planar contours (.vtk, .vtp), or a DICOM RT structure set (.dcm: every structure's
    contours, plane by plane; read_structure_set gives their names and layers), rasterised at
    contour_spacing mm (required for them; the command line takes the output's finest spacing).

    Returns a list of :class:`Section` (array, spacing, origin, direction), each array 3-D
    [k, j, i] with one axis of size 1, in the files' pixel type (contours: uint16), ready for
    :func:`interpolate_sections`. Raises FileNotFoundError / OSError with the command line's
    message for files it refuses.
    """
    return [Section(*s) for s in _read_sections(path, contour_spacing)]
