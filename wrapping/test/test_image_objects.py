"""Image objects in, the same kind out: nibabel images (Debian's python3-nibabel, the real
library), and SimpleITK and itk images through stand-ins whose methods follow those libraries'
documented signatures (neither is a Debian package):

- SimpleITK (Wrapping/Python/SimpleITK/extra.py and sitkImage.i of SimpleITK, commit 364ca09, and
  https://simpleitk.readthedocs.io/en/master/fundamentalConcepts.html): GetArrayViewFromImage(image)
  and GetImageFromArray(arr, isVector=None) are module functions; an Image has GetSpacing() and
  GetOrigin() (tuples, x y z), GetDirection() (a flat 9-tuple, row by row), GetDimension(),
  GetNumberOfComponentsPerPixel(), CopyInformation(src), and the buffer protocol (__buffer__,
  PEP 688), so numpy takes it as a bare array.
- itk (Wrapping/Generators/Python/itk/support/extras.py of ITK, commit fee22c1, and
  https://itkpythonpackage.readthedocs.io/en/master/Quick_start_guide.html): array_view_from_image,
  image_from_array, array_from_matrix are module functions; an Image has GetSpacing() (an
  itk.Vector), GetOrigin() (an itk.Point), GetDirection() (an itk.Matrix),
  GetLargestPossibleRegion().GetIndex(), SetSpacing, SetOrigin, SetDirection, and __array__.
"""

import sys
import types

import numpy as np
import pytest

import discinterp
from dgi_test_helpers import sparse_sphere

SPACING = (0.7, 0.9, 2.0)
ORIGIN = (-12.0, 30.5, 4.0)
ROTATION = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def expected(sparse, **kw):
    return discinterp.interpolate(sparse, spacing=SPACING, origin=ORIGIN, direction=ROTATION, **kw)


# ---- SimpleITK stand-in -------------------------------------------------------------------

class _SitkImage:
    def __init__(self, array):
        self._array = np.array(array, copy=True)
        self._spacing, self._origin, self._direction = (1.0, 1.0, 1.0), (0.0, 0.0, 0.0), tuple(np.eye(3).ravel())

    def GetSpacing(self):
        return self._spacing

    def GetOrigin(self):
        return self._origin

    def GetDirection(self):
        return self._direction

    def SetSpacing(self, s):
        self._spacing = tuple(float(v) for v in s)

    def SetOrigin(self, o):
        self._origin = tuple(float(v) for v in o)

    def SetDirection(self, d):
        self._direction = tuple(float(v) for v in d)

    def GetDimension(self):
        return self._array.ndim

    def GetNumberOfComponentsPerPixel(self):
        return 1

    def CopyInformation(self, src):
        self._spacing, self._origin, self._direction = src._spacing, src._origin, src._direction

    def __buffer__(self, flags=None, /):
        return memoryview(self._array)

    def __array__(self, dtype=None):  # numpy < 2 does not use __buffer__; the effect is the same
        return self._array


_SitkImage.__module__ = "SimpleITK.SimpleITK"
_SitkImage.__name__ = _SitkImage.__qualname__ = "Image"


@pytest.fixture
def sitk(monkeypatch):
    module = types.ModuleType("SimpleITK")
    module.Image = _SitkImage
    module.GetArrayViewFromImage = lambda image: image._array.view()
    module.GetImageFromArray = lambda arr, isVector=None: _SitkImage(arr)
    monkeypatch.setitem(sys.modules, "SimpleITK", module)
    return module


def sitk_image(sitk, array):
    image = sitk.GetImageFromArray(array)
    image.SetSpacing(SPACING)
    image.SetOrigin(ORIGIN)
    image.SetDirection(tuple(ROTATION.ravel()))
    return image


def test_simpleitk_image_keeps_its_geometry_and_kind(sitk):
    sparse = sparse_sphere()
    image = sitk_image(sitk, sparse)
    dense = discinterp.interpolate(image)
    assert isinstance(dense, _SitkImage)
    np.testing.assert_array_equal(sitk.GetArrayViewFromImage(dense), expected(sparse))
    assert dense.GetSpacing() == SPACING and dense.GetOrigin() == ORIGIN
    assert dense.GetDirection() == tuple(ROTATION.ravel())
    # Taken as a bare array, the geometry would have been lost: the result differs.
    bare = discinterp.interpolate(np.asarray(image))
    assert (bare != expected(sparse)).any()


def test_simpleitk_surfaces_are_in_its_physical_space(sitk):
    sparse = sparse_sphere()
    surfaces, dense = discinterp.surface(sitk_image(sitk, sparse), return_labels=True)
    reference = discinterp.surface(sparse, spacing=SPACING, origin=ORIGIN, direction=ROTATION)
    assert isinstance(dense, _SitkImage)
    for label, s in surfaces.items():
        np.testing.assert_allclose(s.vertices, reference[label].vertices)
        assert s.volume == pytest.approx(reference[label].volume)


def test_geometry_given_twice_is_refused(sitk):
    with pytest.raises(TypeError, match="carries its own geometry; do not also give spacing"):
        discinterp.interpolate(sitk_image(sitk, sparse_sphere()), spacing=(1, 1, 1))


def test_flat_direction_is_accepted():
    sparse = sparse_sphere()
    flat = discinterp.interpolate(sparse, spacing=SPACING, origin=ORIGIN, direction=tuple(ROTATION.ravel()))
    np.testing.assert_array_equal(flat, expected(sparse))


# ---- itk stand-in -------------------------------------------------------------------------

class _ItkRegion:
    def __init__(self, index):
        self._index = index

    def GetIndex(self):
        return self._index


class _ItkImage:
    def __init__(self, array):
        self._array = np.array(array, copy=True)
        self._spacing, self._origin, self._direction = (1.0, 1.0, 1.0), (0.0, 0.0, 0.0), np.eye(3)
        self._index = (0, 0, 0)

    def GetSpacing(self):
        return list(self._spacing)  # an itk.Vector: a sequence of floats

    def GetOrigin(self):
        return list(self._origin)  # an itk.Point

    def GetDirection(self):
        return ("itk.Matrix", self._direction.copy())

    def SetSpacing(self, s):
        self._spacing = tuple(float(v) for v in s)

    def SetOrigin(self, o):
        self._origin = tuple(float(v) for v in o)

    def SetDirection(self, d):
        self._direction = np.array(d[1] if isinstance(d, tuple) else d, dtype=float)

    def GetLargestPossibleRegion(self):
        return _ItkRegion(self._index)

    def __array__(self, dtype=None):
        return self._array


_ItkImage.__module__ = "itk.itkImagePython"
_ItkImage.__name__ = _ItkImage.__qualname__ = "itkImageUS3"


@pytest.fixture
def itk(monkeypatch):
    module = types.ModuleType("itk")
    module.array_view_from_image = lambda image: image._array.view()
    module.image_from_array = lambda arr, is_vector=False: _ItkImage(arr)
    module.array_from_matrix = lambda m: np.array(m[1])
    monkeypatch.setitem(sys.modules, "itk", module)
    return module


def test_itk_image_keeps_its_geometry_and_kind(itk):
    sparse = sparse_sphere()
    image = itk.image_from_array(sparse)
    image.SetSpacing(SPACING)
    image.SetOrigin(ORIGIN)
    image.SetDirection(ROTATION)
    dense = discinterp.interpolate(image)
    assert isinstance(dense, _ItkImage)
    np.testing.assert_array_equal(itk.array_view_from_image(dense), expected(sparse))
    assert dense._spacing == SPACING
    np.testing.assert_allclose(dense._origin, ORIGIN)
    np.testing.assert_allclose(dense._direction, ROTATION)


def test_itk_image_with_a_start_index(itk):
    # Voxel [0, 0, 0] of the array is ITK index `start`: its position moves the origin.
    sparse = sparse_sphere()
    image = itk.image_from_array(sparse)
    image.SetSpacing(SPACING)
    image.SetOrigin(ORIGIN)
    image.SetDirection(ROTATION)
    image._index = (2, -1, 3)
    surfaces = discinterp.surface(image)
    shifted = np.asarray(ORIGIN) + ROTATION @ (np.asarray(SPACING) * np.array([2, -1, 3]))
    reference = discinterp.surface(sparse, spacing=SPACING, origin=tuple(shifted), direction=ROTATION)
    for label, s in surfaces.items():
        np.testing.assert_allclose(s.vertices, reference[label].vertices)


# ---- nibabel, the real library -------------------------------------------------------------

try:
    import nibabel
except ImportError:  # run.sh installs python3-nibabel: without it these tests fail, they do not skip
    nibabel = None


@pytest.fixture(autouse=False)
def nib():
    if nibabel is None:
        pytest.fail("nibabel is missing (Debian: apt install python3-nibabel; run.sh installs it)")
    return nibabel


def nifti(sparse):
    """The map as nibabel holds it: data [i, j, k], affine from (i, j, k) to RAS."""
    lps = np.eye(4)
    lps[:3, :3] = ROTATION @ np.diag(SPACING)
    lps[:3, 3] = ORIGIN
    affine = np.diag([-1.0, -1.0, 1.0, 1.0]) @ lps
    return nibabel.Nifti1Image(np.ascontiguousarray(sparse.transpose(2, 1, 0)), affine)


def test_nibabel_image_keeps_its_affine_and_kind(nib):
    sparse = sparse_sphere()
    image = nifti(sparse)
    dense = discinterp.interpolate(image)
    assert isinstance(dense, nibabel.Nifti1Image)
    np.testing.assert_allclose(dense.affine, image.affine)
    np.testing.assert_array_equal(np.asarray(dense.dataobj).transpose(2, 1, 0), expected(sparse))
    assert np.asarray(dense.dataobj).dtype == sparse.dtype


def test_nibabel_image_written_and_read_back(nib, tmp_path):
    sparse = sparse_sphere()
    path = tmp_path / "nib.nii.gz"
    discinterp.write_image(str(path), nifti(sparse))
    array, spacing, origin, direction = discinterp.read_image(str(path))
    np.testing.assert_array_equal(array, sparse)
    np.testing.assert_allclose(spacing, SPACING, rtol=1e-6)
    np.testing.assert_allclose(origin, ORIGIN, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(direction, ROTATION, atol=1e-6)


def test_sections_and_reference_as_images(sitk):
    sparse = sparse_sphere()
    kept = [k for k in range(sparse.shape[0]) if sparse[k].any()]
    sections = []
    for k in kept:
        s = sitk.GetImageFromArray(sparse[k:k + 1])
        s.SetSpacing(SPACING)
        s.SetOrigin(tuple(np.asarray(ORIGIN) + ROTATION @ np.array([0.0, 0.0, k * SPACING[2]])))
        s.SetDirection(tuple(ROTATION.ravel()))
        sections.append(s)
    reference = sitk_image(sitk, np.zeros_like(sparse))
    dense, geometry = discinterp.interpolate_sections(sections, reference=reference)
    assert isinstance(dense, _SitkImage)
    plain, _ = discinterp.interpolate_sections(
        [(sparse[k:k + 1], SPACING, tuple(np.asarray(ORIGIN) + ROTATION @ np.array([0.0, 0.0, k * SPACING[2]])),
          ROTATION) for k in kept],
        reference=(sparse.shape, SPACING, ORIGIN, ROTATION))
    np.testing.assert_array_equal(sitk.GetArrayViewFromImage(dense), plain)


# ---- what is not an image ----------------------------------------------------------------

@pytest.mark.parametrize("value, part", [
    ("sparse.nrrd", "got str (a file name? read it first: discinterp.read_image(path))"),
    (None, "got NoneType"),
])
def test_not_a_label_map_names_the_type(value, part):
    with pytest.raises(TypeError) as e:
        discinterp.interpolate(value)
    assert part in str(e.value)


def test_unknown_object_with_a_geometry_is_refused():
    class Volume:
        spacing = (1.0, 1.0, 2.0)

        def __array__(self, dtype=None):
            return sparse_sphere()

    with pytest.raises(TypeError, match="carries a geometry \\(spacing\\) but is not a SimpleITK, itk or nibabel"):
        discinterp.interpolate(Volume())


# ---- messages and dtypes -----------------------------------------------------------------

def test_uint64_labels_above_int64_are_selectable():
    a = sparse_sphere(dtype=np.uint64)
    big = np.uint64(2 ** 63 + 5)
    a[a == 2] = big
    dense = discinterp.interpolate(a, labels=[2 ** 63 + 5])
    assert dense.dtype == np.uint64
    assert (dense == big).sum() > (a == big).sum()
    # Label 1 is kept as it was: only the selected label is interpolated.
    np.testing.assert_array_equal(dense == 1, a == 1)
    with pytest.raises(ValueError, match=r"out of range: labels go from -2\*\*63 to 2\*\*64 - 1"):
        discinterp.interpolate(a, labels=[2 ** 64])
    with pytest.raises(ValueError, match="cannot occur in this array's dtype"):
        discinterp.interpolate(a, labels=[-1])


def test_float_label_beyond_int32_names_the_range():
    a = sparse_sphere().astype(np.float64)
    a[a == 2] = 1e10
    with pytest.raises(ValueError, match="an integer outside the range of 32-bit integers"):
        discinterp.interpolate(a)


def test_float16_comes_back_as_float16():
    a = sparse_sphere().astype(np.float16)
    dense = discinterp.interpolate(a)
    assert dense.dtype == np.float16
    np.testing.assert_array_equal(dense, discinterp.interpolate(sparse_sphere()).astype(np.float16))


def test_write_image_dtype_message(tmp_path):
    with pytest.raises(TypeError, match="an image needs integer, bool or float values"):
        discinterp.write_image(str(tmp_path / "c.nrrd"), np.zeros((2, 2, 2), np.complex64))
