"""Tests of the Python package discinterp against the command line DiscGuidedInterpolation."""

import threading
import time

import numpy as np
import pytest

import discinterp

from dgi_test_helpers import ORIGIN, ROTATION, SPACING, cli_message  # noqa: F401


@pytest.fixture(scope="module")
def reference(ybranch):
    """interpolate() of the y-branch with default options (itself checked against the CLI below)."""
    return discinterp.interpolate(ybranch[0], *ybranch[1:4])


# --- Conventions and identity with the command line -----------------------------------------

def test_axis_order_is_itk_python_convention(ybranch, phantom):
    array, spacing, origin, direction, _ = ybranch
    assert array.shape == (48, 48, 48) and array.dtype == np.uint8 and array.flags["C_CONTIGUOUS"]
    # The phantom kept every 4th slice along ITK axis 2 (printed: 1,5,9,...,45): numpy axis 0.
    assert np.flatnonzero(array.any(axis=(1, 2))).tolist() == list(range(1, 48, 4))
    assert spacing == (1.0, 1.0, 1.0) and origin == (0.0, 0.0, 0.0)
    np.testing.assert_array_equal(direction, np.eye(3))


@pytest.mark.parametrize("method", discinterp.METHODS)
def test_identical_to_command_line(ybranch, cli, tmp_path, method):
    array, spacing, origin, direction, sparse = ybranch
    cli("--method", method, sparse, tmp_path / "dense.nrrd")
    expected, *geometry = discinterp.read_image(tmp_path / "dense.nrrd")
    result = discinterp.interpolate(array, spacing, origin, direction, method=method)
    assert result.dtype == expected.dtype and result.shape == expected.shape
    assert np.array_equal(result, expected)
    assert result.sum() > 3 * array.sum()  # not the sparse map itself


@pytest.mark.parametrize("cli_args, kwargs", [
    (["--axis", "2"], dict(axis=2)),
    (["--axis", "2", "--slices", "1,9,17,25,33,41"], dict(axis=2, slices=[1, 9, 17, 25, 33, 41])),
    (["--threads", "1"], dict(threads=1)),
])
def test_options_identical_to_command_line(ybranch, cli, tmp_path, cli_args, kwargs):
    array, spacing, origin, direction, sparse = ybranch
    cli(*cli_args, sparse, tmp_path / "dense.nrrd")
    expected, *_ = discinterp.read_image(tmp_path / "dense.nrrd")
    assert np.array_equal(discinterp.interpolate(array, spacing, origin, direction, **kwargs), expected)


def test_labels_identical_to_command_line(phantom, cli, tmp_path):
    _, sparse = phantom("two-bodies-two-labels", 40, 4)
    array, *geometry = discinterp.read_image(sparse)
    assert set(np.unique(array).tolist()) == {0, 1, 2}
    for labels in ([1], [2], [1, 2]):
        out = tmp_path / f"dense-{len(labels)}-{labels[0]}.nrrd"
        cli("--labels", ",".join(map(str, labels)), sparse, out)
        expected, *_ = discinterp.read_image(out)
        assert np.array_equal(discinterp.interpolate(array, *geometry, labels=labels), expected)


def _liver_and_kidney():
    """A liver (1) drawn on slices 10, 20, 30 and a kidney (2) beside it on 15 and 25."""
    labels = np.zeros((41, 64, 64), np.uint16)
    labels[[10, 20, 30], 10:30, 10:30] = 1
    labels[[15, 25], 40:55, 40:55] = 2
    return labels


@pytest.mark.parametrize("rule", ["auto", "shared", "per-label"])
def test_label_slices_identical_to_command_line(cli, tmp_path, rule):
    labels = _liver_and_kidney()
    sparse = tmp_path / "sparse.nrrd"
    discinterp.write_image(sparse, labels, (1.0, 1.0, 1.0), (0.0, 0.0, 0.0), np.eye(3))
    cli("--label-slices", rule, sparse, tmp_path / "dense.nrrd")
    expected, *_ = discinterp.read_image(tmp_path / "dense.nrrd")
    result = discinterp.interpolate(labels, label_slices=rule)
    assert np.array_equal(result, expected)
    liver = (result == 1).sum(axis=(1, 2))
    if rule == "shared":  # the liver is absent from the kidney's slices 15 and 25
        assert liver[15] == 0 and liver[25] == 0
    else:  # auto detects per-label slices: the liver is whole from slice 10 to 30
        assert liver[10:31].tolist() == [400] * 21 and liver[:10].sum() == 0 and liver[31:].sum() == 0
    assert discinterp.LABEL_SLICES == ("auto", "shared", "per-label")


def test_label_slices_bad_value():
    with pytest.raises(ValueError, match="label_slices must be one of auto, shared, per-label; got 'each'"):
        discinterp.interpolate(_liver_and_kidney(), label_slices="each")


def test_warns_where_nothing_is_interpolated():
    # Slices 3..7 along numpy axis 0, all annotated; axis=0 means ITK axis 0 (numpy axis 2), along
    # which the labelled columns 4..9 are all annotated too: the result is the input.
    labels = np.zeros((12, 32, 32), np.uint8)
    labels[3:8, 4:28, 4:10] = 1
    with pytest.warns(UserWarning, match="every slice from 4 to 9 along axis 0 is annotated, so nothing was"):
        result = discinterp.interpolate(labels, axis=0)
    assert np.array_equal(result, labels)


def test_geometry_identical_to_command_line(ybranch, cli, tmp_path):
    """Anisotropic spacing, an origin and a rotated direction: Python and the CLI agree."""
    array = ybranch[0]
    path = tmp_path / "oblique.nrrd"
    discinterp.write_image(path, array, SPACING, ORIGIN, ROTATION)
    cli(path, tmp_path / "dense.nrrd")
    expected, spacing, origin, direction = discinterp.read_image(tmp_path / "dense.nrrd")
    np.testing.assert_allclose(spacing, SPACING)
    np.testing.assert_allclose(origin, ORIGIN)
    np.testing.assert_allclose(direction, ROTATION, atol=1e-12)
    # The geometry the command line saw: NRRD stores spacing times direction, which can move
    # the direction by an ulp, and voxels on a tie follow the last bit.
    same_input, *geometry = discinterp.read_image(path)
    assert np.array_equal(same_input, array)
    result = discinterp.interpolate(array, *geometry)
    assert np.array_equal(result, expected)
    # The geometry matters: isotropic spacing gives another result here.
    assert not np.array_equal(result, discinterp.interpolate(array))


# --- dtypes and memory layout ------------------------------------------------------------------

@pytest.mark.parametrize("dtype", [np.uint8, np.int8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.uint64])
def test_integer_dtypes(ybranch, reference, dtype):
    result = discinterp.interpolate(ybranch[0].astype(dtype))
    assert result.dtype == np.dtype(dtype)
    assert np.array_equal(result, reference.astype(dtype))


def test_large_label_values(ybranch, reference):
    """Labels beyond the range of smaller types keep their values."""
    for dtype, label in ((np.int16, -1234), (np.uint32, 4_000_000_000), (np.int64, -(2 ** 40)),
                         (np.uint64, 2 ** 63 + 5)):
        labels = np.where(ybranch[0] != 0, np.array(label, dtype=dtype), np.array(0, dtype=dtype))
        result = discinterp.interpolate(labels)
        assert result.dtype == np.dtype(dtype)
        assert np.array_equal(result, np.where(reference != 0, labels.max() if label > 0 else labels.min(), 0))


def test_bool_and_float_dtypes(ybranch, reference):
    boolean = discinterp.interpolate(ybranch[0] != 0)
    assert boolean.dtype == np.bool_ and np.array_equal(boolean, reference != 0)
    for dtype in (np.float32, np.float64):
        result = discinterp.interpolate(ybranch[0].astype(dtype))
        assert result.dtype == np.dtype(dtype)
        assert np.array_equal(result, reference.astype(dtype))


def test_fortran_order_non_contiguous_and_byte_order(ybranch, reference):
    array = ybranch[0]
    fortran = np.asfortranarray(array.astype(np.int16))
    assert not fortran.flags["C_CONTIGUOUS"]
    wide = np.zeros((48, 48, 96), dtype=np.uint16)
    wide[:, :, ::2] = array
    strided = wide[:, :, ::2]
    assert not strided.flags["C_CONTIGUOUS"]
    swapped = array.astype(">i4")
    for variant in (fortran, strided, swapped, array[::1, ::1, ::1]):
        result = discinterp.interpolate(variant)
        assert result.shape == array.shape and result.flags["C_CONTIGUOUS"]
        assert result.dtype == variant.dtype.newbyteorder("=")
        assert np.array_equal(result, reference)
    # The input is read in place, never written.
    assert np.array_equal(strided, array) and (wide[:, :, 1::2] == 0).all()


def test_result_owns_its_memory(ybranch, reference):
    """The result (a view on ITK's buffer) stays valid and writable after everything else is gone."""
    result = discinterp.interpolate(ybranch[0].copy())
    import gc
    gc.collect()
    assert result.flags["WRITEABLE"] and np.array_equal(result, reference)
    result[0, 0, 0] = 9
    assert result[0, 0, 0] == 9


# --- Errors ------------------------------------------------------------------------------------

def test_type_errors(ybranch):
    array = ybranch[0]
    with pytest.raises(TypeError, match=r"label map must be a 3-D array indexed \[k, j, i\]; got a 2-D array"):
        discinterp.interpolate(array[0])
    with pytest.raises(TypeError, match="label map must be a 3-D array"):
        discinterp.interpolate(np.zeros((2, 2, 2, 2), np.uint8))
    with pytest.raises(TypeError, match="label map has dtype complex128; a label map needs integer"):
        discinterp.interpolate(array.astype(np.complex128))
    with pytest.raises(TypeError, match="label map has dtype <U1"):
        discinterp.interpolate(np.full((2, 2, 2), "a"))
    with pytest.raises(TypeError, match="progress must be None or a callable"):
        discinterp.interpolate(array, progress=3)
    with pytest.raises(TypeError, match="labels entries must be an integer; got 1.5"):
        discinterp.interpolate(array, labels=[1.5])
    with pytest.raises(TypeError, match="axis must be an integer"):
        discinterp.interpolate(array, axis=2.0)
    with pytest.raises(TypeError, match="path must be a str or os.PathLike"):
        discinterp.read_image(3)


def test_value_errors_of_options(ybranch):
    array = ybranch[0]
    cases = [
        (dict(method="discs"), "method must be one of shape, centroid, disc-1999, disc, disc-aligned; got 'discs'"),
        (dict(axis=3), r"axis must be 'auto', 0, 1 or 2 \(an ITK index axis\); got 3"),
        (dict(axis="z"), "axis must be 'auto', 0, 1 or 2"),
        (dict(labels=[0]), "labels: label 0 is the background and cannot be interpolated"),
        (dict(labels=[300]), r"labels: label 300 cannot occur in this array's dtype \(uint8\)"),
        (dict(slices=[1, 5]), r"slices needs axis \(0, 1 or 2\)"),
        (dict(threads=0), "threads must be between 1 and"),
        (dict(spacing=(1, -1, 1)), r"spacing -1 on axis 1 \(y\); spacing must be positive and finite"),
        (dict(spacing=(1, 1, float("nan"))), "spacing nan on axis 2"),
        (dict(spacing=(1, 1)), r"spacing must be 3 numbers in ITK order \(x, y, z\)"),
        (dict(origin=(0, float("inf"), 0)), r"origin is not finite on axis 1 \(y\)"),
        (dict(direction=np.eye(2)), r"direction must be a 3x3 matrix .*got \(2, 2\)"),
        (dict(direction=[[1, 0, 0], [0, 1, 0], [1, 0, 0]]), r"direction matrix is singular \(determinant 0\)"),
        (dict(direction=[[2, 0, 0], [0, 1, 0], [0, 0, 1]]), "Image direction matrix is not orthonormal"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            discinterp.interpolate(array, **kwargs)
    with pytest.raises(ValueError, match="surface_spacing must be a positive number of mm; got -1"):
        discinterp.surface(array, surface_spacing=-1)


def test_value_errors_have_the_command_line_messages(ybranch, cli, tmp_path):
    """The filter's errors: each message is the one the command line prints."""
    array, spacing, origin, direction, sparse = ybranch
    empty = tmp_path / "empty.nrrd"
    discinterp.write_image(empty, np.zeros_like(array))
    single = tmp_path / "single.nrrd"
    one = np.zeros_like(array)
    one[9] = array[9]
    discinterp.write_image(single, one)
    outside = tmp_path / "out.nrrd"
    cases = [
        (array, dict(labels=[7]), ["--labels", "7", sparse], "Label 7 does not occur in the label map."),
        (np.zeros_like(array), {}, [empty], "The label map is empty"),
        (one, {}, [single], "Only one annotated slice (slice 9 along axis 2)"),
        (array, dict(axis=2, slices=[1, 60]), ["--axis", "2", "--slices", "1,60", sparse],
         "Annotated slice 60 is outside the image"),
    ]
    for data, kwargs, args, start in cases:
        expected = cli_message(cli(*args, outside, check=False))
        assert expected.startswith(start)
        with pytest.raises(ValueError) as error:
            discinterp.interpolate(data, **kwargs)
        assert str(error.value) == expected
    assert not outside.exists()


def test_float_values_must_be_integers(ybranch):
    array = ybranch[0].astype(np.float32)
    array[7, 3, 2] = 0.5
    with pytest.raises(ValueError, match=r"label map has float32 pixels with value 0.5 at \[2, 3, 7\] "
                                         r"\(array\[7, 3, 2\]\); a label map needs integer values"):
        discinterp.interpolate(array)
    array[7, 3, 2] = np.nan
    with pytest.raises(ValueError, match="with value nan"):
        discinterp.interpolate(array)


def test_os_errors_have_the_command_line_messages(cli, tmp_path):
    missing = tmp_path / "missing.nrrd"
    expected = cli_message(cli(missing, tmp_path / "out.nrrd", check=False))
    assert expected == f"input file does not exist: {missing}"
    with pytest.raises(FileNotFoundError) as error:
        discinterp.read_image(missing)
    assert str(error.value) == expected

    garbage = tmp_path / "garbage.nrrd"
    garbage.write_bytes(b"this is not an image\n" * 10)
    expected = cli_message(cli(garbage, tmp_path / "out.nrrd", check=False))
    with pytest.raises(OSError) as error:
        discinterp.read_image(str(garbage))
    assert str(error.value) == expected and not isinstance(error.value, FileNotFoundError)

    flat = tmp_path / "flat.nrrd"
    flat.write_text("NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: raw\n\n\0\1\0\1")
    expected = cli_message(cli(flat, tmp_path / "out.nrrd", check=False))
    assert "is a 2-D image; a 3-D label map is needed" in expected
    with pytest.raises(OSError) as error:
        discinterp.read_image(flat)
    assert str(error.value) == expected

    array = np.zeros((2, 2, 2), np.uint8)
    with pytest.raises(OSError, match=f"output folder does not exist: {tmp_path / 'no'}"):
        discinterp.write_image(tmp_path / "no" / "x.nrrd", array)
    with pytest.raises(OSError, match="has an unsupported extension; use .nrrd"):
        discinterp.write_image(tmp_path / "x.png", array)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flat.nrrd", "garbage.nrrd"]


# --- Files -------------------------------------------------------------------------------------

@pytest.mark.parametrize("dtype", [np.uint8, np.int8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.uint64,
                                   np.float32, np.float64])
@pytest.mark.parametrize("extension", [".nrrd", ".nii.gz", ".mha"])
def test_file_round_trip(ybranch, tmp_path, dtype, extension):
    array = ybranch[0].astype(dtype) * 3
    path = tmp_path / f"image{extension}"
    discinterp.write_image(path, np.asfortranarray(array), SPACING, ORIGIN, ROTATION)
    back, spacing, origin, direction = discinterp.read_image(path)
    assert back.dtype == np.dtype(dtype) and np.array_equal(back, array)
    np.testing.assert_allclose(spacing, SPACING, rtol=1e-6)
    np.testing.assert_allclose(origin, ORIGIN, rtol=1e-6)
    np.testing.assert_allclose(direction, ROTATION, atol=1e-6)
    assert [p.name for p in tmp_path.iterdir()] == [path.name]  # no temporary left


# --- Surfaces ----------------------------------------------------------------------------------

def test_surface_volume_matches_voxels(phantom, cli, tmp_path):
    _, sparse = phantom("sphere", 40, 4)
    array, *geometry = discinterp.read_image(sparse)
    surfaces, dense = discinterp.surface(array, *geometry, return_labels=True)
    assert list(surfaces) == [1]
    s = surfaces[1]
    vertices, faces, volume, voxel_volume, closed = s
    assert vertices.dtype == np.float64 and vertices.shape[1] == 3 and faces.shape[1] == 3
    assert faces.min() >= 0 and faces.max() < len(vertices) and len(faces) > 500
    assert closed
    count = int((dense == 1).sum())
    assert voxel_volume == count
    assert abs(volume - count) / count < 0.03, (volume, count)
    assert np.array_equal(dense, discinterp.interpolate(array, *geometry))
    # The report of the command line gives the same numbers.
    cli(sparse, tmp_path / "dense.nrrd", "--surface", tmp_path / "surface.vtk", "--report", tmp_path / "report.json")
    import json
    entry = json.loads((tmp_path / "report.json").read_text())["labels"][0]
    assert entry["voxels"] == count and entry["triangles"] == len(faces) and entry["vertices"] == len(vertices)
    assert entry["mesh_volume_mm3"] == pytest.approx(volume, rel=1e-12)


def test_surfaces_of_several_labels_in_physical_space(phantom):
    _, sparse = phantom("two-bodies-two-labels", 40, 4)
    array = discinterp.read_image(sparse)[0]
    surfaces = discinterp.surface(array, SPACING, ORIGIN, ROTATION, surface_spacing=1.0)
    assert list(surfaces) == [1, 2]
    for label, s in surfaces.items():
        assert s.closed and abs(s.volume - s.voxel_volume) / s.voxel_volume < 0.05
        # Vertices are physical points: back to continuous indices they lie inside the grid.
        index = np.linalg.solve(ROTATION * np.array(SPACING), (s.vertices - ORIGIN).T).T
        assert index.min() > -1 and (index.max(axis=0) < np.array(array.shape[::-1]) + 1).all()
    plain = discinterp.surface(array, labels=[2], regularise=False)
    assert list(plain) == [2] and plain[2].closed


# --- Progress, cancel, GIL ---------------------------------------------------------------------

def test_progress_increases_to_one(ybranch, reference):
    values = []
    result = discinterp.interpolate(ybranch[0], progress=values.append)
    assert np.array_equal(result, reference)
    assert len(values) >= 5 and values[0] >= 0.0 and values[-1] == 1.0
    assert all(b > a for a, b in zip(values, values[1:]))
    values.clear()
    discinterp.surface(ybranch[0], progress=values.append)
    assert len(values) >= 5 and values[-1] == 1.0 and all(b > a for a, b in zip(values, values[1:]))


def test_cancel(ybranch, reference):
    assert issubclass(discinterp.Cancelled, RuntimeError)
    for stop_at in (0.0, 0.3, 0.8):
        seen = []

        def progress(p):
            seen.append(p)
            return p < stop_at

        with pytest.raises(discinterp.Cancelled, match="cancelled: the progress callback returned False"):
            discinterp.interpolate(ybranch[0], progress=progress)
        assert seen[-1] >= stop_at and seen[-1] < 1.0  # stopped at the first refusal
    with pytest.raises(discinterp.Cancelled):
        discinterp.surface(ybranch[0], progress=lambda p: p < 0.75)
    # Other return values (None, True) go on, and a later call works.
    assert np.array_equal(discinterp.interpolate(ybranch[0], progress=lambda p: None), reference)


def test_callback_exception_propagates(ybranch):
    def progress(p):
        if p > 0.2:
            raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        discinterp.interpolate(ybranch[0], progress=progress)


def test_gil_is_released(phantom):
    """A second Python thread runs while interpolate computes."""
    _, sparse = phantom("y-branch", 192, 4)  # about 0.15 s on one thread
    array = discinterp.read_image(sparse)[0]
    stamps = []
    running = threading.Event()
    stop = threading.Event()

    def spin():
        running.set()
        while not stop.is_set():
            stamps.append(time.perf_counter())
            sum(range(200))

    thread = threading.Thread(target=spin)
    thread.start()
    running.wait()
    start = time.perf_counter()
    discinterp.interpolate(array, threads=1)
    end = time.perf_counter()
    stop.set()
    thread.join()
    # Held for the whole call, the GIL would let the thread run only at the edges (switch
    # interval 5 ms): none of its stamps would fall in the middle half of the call. Released,
    # the thread runs while the filter computes; on a loaded machine the scheduler may still
    # pause it for a while, so the test asks for many stamps in the middle half, not for
    # stamps over the whole call.
    assert end - start > 0.05, "the phantom is too small to measure"
    quarter = 0.25 * (end - start)
    middle = [t for t in stamps if start + quarter < t < end - quarter]
    assert len(middle) > 100, (len(middle), end - start)


def test_ctrl_c_stops_the_computation(phantom):
    """A signal that arrives while the filter runs is handled at its next progress step, well
    before the end; the handler's exception comes out of interpolate and the callback sees no
    step after it. (That the filter stops when aborted is the C++ tests' ProgressAndAbort.)
    Progress is compared, not time: the steps are uneven, and on a loaded machine one step can
    take a third of the run."""
    import signal

    _, sparse = phantom("y-branch", 224, 4)  # about 0.2 s on one thread
    array = discinterp.read_image(sparse)[0]
    start = time.perf_counter()
    discinterp.interpolate(array, threads=1)
    full = time.perf_counter() - start

    class Interrupted(Exception):
        pass

    steps = []
    handled = []

    def handler(signum, frame):
        handled.append(list(steps))
        raise Interrupted()

    previous = signal.signal(signal.SIGINT, handler)
    try:
        timer = threading.Timer(full / 4, signal.raise_signal, (signal.SIGINT,))
        timer.start()
        with pytest.raises(Interrupted):
            discinterp.interpolate(array, threads=1, progress=steps.append)
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert len(handled) == 1
    # Handled while computing (a run is about 30 progress steps), and no step after it.
    assert not handled[0] or handled[0][-1] < 0.9, handled[0]
    assert steps == handled[0], (steps, handled[0])


def test_c_order_input_and_the_result_are_not_copied(ybranch, reference):
    """numpy reports its allocations to tracemalloc: wrapping a C-order input and ITK's output
    allocates no array; a Fortran-order input is copied once."""
    import tracemalloc

    c_order = ybranch[0].astype(np.int64)
    fortran = np.asfortranarray(c_order)
    peaks = []
    for variant in (c_order, fortran):
        tracemalloc.start()
        result = discinterp.interpolate(variant)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert np.array_equal(result, reference)
    assert peaks[0] < c_order.nbytes / 8, peaks
    assert peaks[1] >= c_order.nbytes, peaks


def test_threads_reading_files_concurrently(ybranch, tmp_path):
    array = ybranch[0]
    paths = []
    for n in range(4):
        paths.append(tmp_path / f"image{n}.nii.gz")
        discinterp.write_image(paths[-1], array * (n + 1))
    results = {}

    def read(n):
        for _ in range(5):
            results[n] = discinterp.read_image(paths[n])[0]

    threads = [threading.Thread(target=read, args=(n,)) for n in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for n in range(4):
        assert np.array_equal(results[n], array * (n + 1))
