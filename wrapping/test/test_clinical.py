"""Structure sets and Slicer segmentations from Python (issue 23, item 7): the same readers and
writers as the command line, and the same labels."""

import pathlib

import numpy as np
import pytest

import discinterp

RTSTRUCT = pathlib.Path(__file__).resolve().parents[2] / "test" / "data" / "pydicom-rtstruct.dcm"


def test_structure_set_as_the_command_line_reads_it(tmp_path, cli):
    s = discinterp.read_structure_set(RTSTRUCT, contour_spacing=2.0)
    assert [x["name"] for x in s["structures"]] == ["patient"]
    assert s["structures"][0]["number"] == "1" and s["structures"][0]["type"] == "EXTERNAL"
    assert s["structures"][0]["colour"] == pytest.approx((220 / 255, 160 / 255, 120 / 255))
    assert len(s["notes"]) == 2 and "POINT contour left out" in s["notes"][0]
    assert len(s["layers"]) == 1 and len(s["layers"][0]) == 3
    dense, geometry = discinterp.interpolate_sections(s["layers"][0], spacing=2.0)
    cli("--sections", RTSTRUCT, "--spacing", 2, tmp_path / "cli.nrrd")
    array, spacing, origin, direction = discinterp.read_image(tmp_path / "cli.nrrd")
    assert np.array_equal(dense, array)
    assert geometry.origin == pytest.approx(origin)
    # read_sections takes a structure set too: the same sections.
    sections = discinterp.read_sections(RTSTRUCT, 2.0)
    assert all(np.array_equal(a.array, b.array) for a, b in zip(sections, s["layers"][0]))
    with pytest.raises(OSError, match="is a DICOM file without SOPClassUID|cannot read"):
        (tmp_path / "not.dcm").write_bytes(b"\0" * 200)
        discinterp.read_structure_set(tmp_path / "not.dcm", 2.0)
    with pytest.raises(TypeError, match="contour_spacing must be a number of mm"):
        discinterp.read_structure_set(RTSTRUCT, None)


def test_segmentation_round_trip(tmp_path, cli, phantom):
    _, sparse = phantom("two-bodies-two-labels", 40, 4)
    array, spacing, origin, direction = discinterp.read_image(sparse)
    segments = [{"label": 1, "name": "Liver", "colour": (0.9, 0.5, 0.4), "fields": {"Tags": "a:b|"}},
                {"label": 2, "name": "Kidney", "id": "kid"}]
    path = tmp_path / "in.seg.nrrd"
    discinterp.write_image(path, array, spacing, origin, direction, segments=segments)
    seg = discinterp.read_segmentation(path)
    assert [s["name"] for s in seg["segments"]] == ["Liver", "Kidney"]
    assert seg["segments"][0]["colour"] == pytest.approx((0.9, 0.5, 0.4))
    assert seg["segments"][0]["fields"]["Tags"] == "a:b|"
    assert seg["segments"][1]["id"] == "kid"
    assert np.array_equal(seg["layers"][0], array)
    # The command line interpolates it and keeps the segments; the labels are those of Python's run.
    cli(path, tmp_path / "out.seg.nrrd", "--labels", "Kidney,Liver")
    out = discinterp.read_segmentation(tmp_path / "out.seg.nrrd")
    assert [s["name"] for s in out["segments"]] == ["Liver", "Kidney"]
    assert np.array_equal(out["layers"][0], discinterp.interpolate(array, spacing, origin, direction))
    # Two layers (overlapping segments) come back as two arrays; read_image refuses them.
    second = (array == 1).astype(array.dtype) * 7
    discinterp.write_image(tmp_path / "two.seg.nrrd", [array, second], spacing, origin, direction,
                           segments=segments + [{"label": 7, "name": "Tumour", "layer": 1}])
    two = discinterp.read_segmentation(tmp_path / "two.seg.nrrd")
    assert len(two["layers"]) == 2 and two["segments"][2]["layer"] == 1
    assert np.array_equal(two["layers"][1], second)
    with pytest.raises(OSError, match="read them with read_segmentation"):
        discinterp.read_image(tmp_path / "two.seg.nrrd")
    with pytest.raises(ValueError, match="is in layer 2 of 1"):
        discinterp.write_image(tmp_path / "bad.seg.nrrd", array, spacing, segments=[{"label": 1, "name": "x", "layer": 2}])
    with pytest.raises(ValueError, match="written to a Slicer segmentation"):
        discinterp.write_image(tmp_path / "bad.nrrd", array, spacing, segments=segments)
