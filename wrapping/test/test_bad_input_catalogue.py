"""The bad-input catalogue's Python cases (the command line's and the filter's are in
test/BadInputCatalogueGTest.cxx; those already in test_discinterp.py are not repeated): each
odd input gives a typed exception with a message naming the problem, or a well-defined result."""

import numpy as np
import pytest

import discinterp


def sphere(shape=(30, 36, 40), spacing=(0.9, 0.9, 1.5), every=4, dtype=np.uint8, label=1):
    """A sphere of radius 12 mm, every `every`-th slice along ITK axis 2 (numpy axis 0) kept."""
    k, j, i = np.indices(shape)
    centre = [(n - 1) / 2 for n in shape]
    r2 = ((i - centre[2]) * spacing[0]) ** 2 + ((j - centre[1]) * spacing[1]) ** 2 + ((k - centre[0]) * spacing[2]) ** 2
    full = np.where(r2 <= 144.0, label, 0).astype(dtype)
    sparse = full.copy()
    sparse[np.arange(shape[0]) % every != 1] = 0
    return full, sparse


SPACING = (0.9, 0.9, 1.5)


@pytest.mark.parametrize("spacing, message", [
    ((0, 1, 1), r"spacing 0 on axis 0 \(x\); spacing must be positive and finite"),
    ((1, float("inf"), 1), r"spacing inf on axis 1 \(y\); spacing must be positive and finite"),
    ((1, 1, -float("inf")), r"spacing -inf on axis 2 \(z\)"),
])
def test_zero_and_infinite_spacing(spacing, message):
    _, sparse = sphere()
    with pytest.raises(ValueError, match=message):
        discinterp.interpolate(sparse, spacing=spacing)


def test_float_infinite_value():
    _, sparse = sphere()
    data = sparse.astype(np.float64)
    data[3, 4, 5] = np.inf
    with pytest.raises(ValueError, match=r"with value inf at \[5, 4, 3\]"):
        discinterp.interpolate(data, spacing=SPACING)


def test_every_slice_annotated_is_returned_unchanged():
    full, _ = sphere()
    for method in ("shape", "disc-aligned"):
        with pytest.warns(UserWarning, match="is annotated, so nothing was interpolated and the output is the input"):
            out = discinterp.interpolate(full, spacing=SPACING, axis=2, method=method)
        assert out.dtype == full.dtype and np.array_equal(out, full), method


@pytest.mark.parametrize("dtype, label", [(np.uint8, 255), (np.uint16, 65535), (np.int8, -128), (np.int64, -2**63)])
def test_labels_at_the_dtypes_limits(dtype, label):
    _, sparse = sphere(dtype=dtype, label=label)
    out = discinterp.interpolate(sparse, spacing=SPACING)
    assert set(np.unique(out)) == {0, label}
    assert np.count_nonzero(out) > 2 * np.count_nonzero(sparse)


def test_negative_label_selected_keeps_the_others():
    _, sparse = sphere(dtype=np.int16, label=-7)
    sparse[:, :, :20][sparse[:, :, :20] == -7] = 9
    out = discinterp.interpolate(sparse, spacing=SPACING, labels=[-7])
    assert np.count_nonzero(out == -7) > 2 * np.count_nonzero(sparse == -7)
    assert np.count_nonzero(out == 9) == np.count_nonzero(sparse == 9)  # not interpolated: kept as it is


def test_extreme_anisotropy():
    """0.1 x 0.1 x 20 mm: discs of radius 2 and 4 mm on slices 0 and 4; radius about 3 mm halfway."""
    k, j, i = np.indices((5, 100, 100))
    r = np.hypot((i - 49.5) * 0.1, (j - 49.5) * 0.1)
    labels = np.zeros((5, 100, 100), np.uint8)
    labels[0][r[0] < 2.0] = 1
    labels[4][r[4] < 4.0] = 1
    out = discinterp.interpolate(labels, spacing=(0.1, 0.1, 20.0))
    counts = [np.count_nonzero(out[s]) for s in range(5)]
    assert counts[0] < counts[1] < counts[2] < counts[3] < counts[4]
    assert counts[2] == pytest.approx(np.pi * 900, rel=0.1)


def test_truncated_and_enormous_files(tmp_path):
    _, sparse = sphere()
    path = tmp_path / "full.nrrd"
    discinterp.write_image(path, sparse, SPACING)
    data = path.read_bytes()
    truncated = tmp_path / "truncated.nii"
    discinterp.write_image(truncated, sparse, SPACING)
    truncated.write_bytes(truncated.read_bytes()[:2000])
    with pytest.raises(OSError, match="truncated"):
        discinterp.read_image(truncated)
    # Compressed files cut short (a partial copy): refused, not read with zeros.
    for name in ("cut.nii.gz", "cut.nrrd", "cut.mha"):
        cut = tmp_path / name
        noisy = np.random.default_rng(3).integers(0, 4, size=sparse.shape).astype(np.uint8)
        discinterp.write_image(cut, noisy, SPACING)
        cut.write_bytes(cut.read_bytes()[: len(cut.read_bytes()) // 2])
        with pytest.raises(OSError, match=name + " is truncated or corrupt"):
            discinterp.read_image(cut)
    huge = tmp_path / "huge.nrrd"
    huge.write_bytes(b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n\n\0\0")
    with pytest.raises(OSError, match="announces 100000 x 100000 x 100000 voxels"):
        discinterp.read_image(huge)
    assert path.read_bytes() == data  # reading never modifies a file


def test_cancel_and_failed_writes_leave_no_file(tmp_path):
    _, sparse = sphere()
    out = tmp_path / "dense.nrrd"
    with pytest.raises(discinterp.Cancelled):
        discinterp.write_image(out, discinterp.interpolate(sparse, spacing=SPACING, progress=lambda p: p < 0.3), SPACING)
    (tmp_path / "folder.nrrd").mkdir()
    with pytest.raises(OSError, match="is a folder"):
        discinterp.write_image(tmp_path / "folder.nrrd", sparse, SPACING)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.nrrd"]  # no output, no temporary
