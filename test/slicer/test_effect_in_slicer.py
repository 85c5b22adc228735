"""The segment-editor effect loaded, registered and run the way 3D Slicer does it
(effect_host.py: setPythonSource and loadSourceAsModule transcribed, the CLI module run through a
transcription of slicer.cli.runSync and the CLI logic's command line), on real vtkImageData
objects (Debian's python3-vtk9), with the real CLI executable.

    python3 test_effect_in_slicer.py CLI     (discinterp importable: PYTHONPATH=build/python)
"""

import importlib.util
import os
import sys
import tempfile
import unittest

import numpy as np
import vtk
from vtk.util import numpy_support

import discinterp
import effect_host

CLI = None
EFFECT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "SlicerModule",
                          "SegmentEditorDiscGuidedFillBetweenSlices")
EFFECT_FILE = os.path.join(EFFECT_DIR, "SegmentEditorDiscGuidedFillBetweenSlicesLib", "SegmentEditorEffect.py")

EXTENT = (3, 34, -2, 27, 5, 36)  # i, j, k ranges; the merged image's extent does not start at 0
SPACING = (0.8, 0.9, 1.5)
ORIGIN = (10.0, -20.0, 5.0)
KEPT = list(range(EXTENT[4] + 3, EXTENT[5] - 2, 4))  # annotated k slices (image index)


def truth_array():
    """Two labels [k, j, i]: an ellipsoid (1) and, beside it, a smaller sphere (2)."""
    k, j, i = np.mgrid[EXTENT[4]:EXTENT[5] + 1, EXTENT[2]:EXTENT[3] + 1, EXTENT[0]:EXTENT[1] + 1]
    x, y, z = i * SPACING[0], j * SPACING[1], k * SPACING[2]
    a = np.zeros(k.shape, np.int16)
    a[((x - 9.0) / 5.5) ** 2 + ((y - 11.0) / 7.0) ** 2 + ((z - 30.0) / 17.0) ** 2 <= 1.0] = 1
    a[(x - 20.5) ** 2 + (y - 11.0) ** 2 + (z - 30.0) ** 2 <= 6.5 ** 2] = 2
    return a


def sparse_array(kept=KEPT):
    a = truth_array()
    keep = np.zeros(a.shape[0], bool)
    keep[[s - EXTENT[4] for s in kept]] = True
    a[~keep] = 0
    return a


def merged_image(array, direction=None):
    """What the auto-complete base class hands to computePreviewLabelmap: a vtkOrientedImageData
    (Slicer's RAS image-to-world), its extent not starting at 0."""
    import slicer
    image = slicer.vtkOrientedImageData()
    image.SetExtent(EXTENT)
    scalars = numpy_support.numpy_to_vtk(np.ascontiguousarray(array).ravel(), deep=True, array_type=vtk.VTK_SHORT)
    image.GetPointData().SetScalars(scalars)
    m = np.eye(4)
    m[:3, :3] = (np.eye(3) if direction is None else np.asarray(direction)) @ np.diag(SPACING)
    m[:3, 3] = ORIGIN
    image.SetImageToWorldMatrix(effect_host._matrix(m))
    return image


def to_array(image):
    d = image.GetDimensions()
    return numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(d[2], d[1], d[0])


def matrix_of(image):
    m = vtk.vtkMatrix4x4()
    image.GetImageToWorldMatrix(m)
    return np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])


class EffectInSlicer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.slicer = effect_host.install_stand_ins(CLI)
        # Slicer loads the hidden scripted module, which registers the effect at start-up.
        path = os.path.join(EFFECT_DIR, "SegmentEditorDiscGuidedFillBetweenSlices.py")
        spec = importlib.util.spec_from_file_location("SegmentEditorDiscGuidedFillBetweenSlices", path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = module
        spec.loader.exec_module(module)
        cls.hidden = module.SegmentEditorDiscGuidedFillBetweenSlices(type("Parent", (), {})())
        cls.registered = []
        import qSlicerSegmentationsEditorEffectsPythonQt as editor
        make = editor.qSlicerSegmentEditorScriptedEffect

        def recording(parent):
            scripted = make(parent)
            cls.registered.append(scripted)
            return scripted
        editor.qSlicerSegmentEditorScriptedEffect = recording
        for callback in cls.slicer.startupCallbacks:
            callback()
        editor.qSlicerSegmentEditorScriptedEffect = make

    def effect(self):
        self.assertEqual(len(self.registered), 1)
        effect = self.registered[0].self()
        effect.setMRMLDefaults()
        return effect

    def test_registered_at_startup_under_its_name(self):
        scripted = self.registered[0]
        self.assertEqual(scripted.registered, [scripted.self()])
        self.assertEqual(scripted.name, "Fill between slices (disc-guided)")
        self.assertEqual(type(scripted.self()).__name__, "SegmentEditorEffect")
        # Loaded as Slicer loads it: under its folder's name, which hides the package.
        self.assertIn("SegmentEditorDiscGuidedFillBetweenSlicesLib", sys.modules)
        self.assertEqual(sys.modules["SegmentEditorDiscGuidedFillBetweenSlicesLib"].__file__,
                         os.path.realpath(EFFECT_FILE) if os.path.islink(EFFECT_FILE) else EFFECT_FILE)

    def test_preview_is_the_cli_result_on_the_merged_grid(self):
        effect = self.effect()
        sparse = sparse_array()
        for direction in (None, [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]):
            merged = merged_image(sparse, direction)
            output = self.slicer.vtkOrientedImageData()
            effect.computePreviewLabelmap(merged, output)
            self.assertEqual(output.GetExtent(), merged.GetExtent())
            np.testing.assert_allclose(matrix_of(output), matrix_of(merged), atol=1e-9)
            dense = to_array(output)
            expected = discinterp.interpolate(sparse, spacing=SPACING, method="disc-aligned")
            np.testing.assert_array_equal(dense, expected)
            self.assertEqual(output.GetScalarType(), vtk.VTK_SHORT)
            # Both labels interpolated, near the truth.
            truth = truth_array()
            for label in (1, 2):
                a, b = dense == label, truth == label
                self.assertGreater(2.0 * (a & b).sum() / (a.sum() + b.sum()), 0.8, "label %d" % label)
        # The temporary nodes are gone.
        self.assertEqual(self.slicer.mrmlScene.nodes, [])
        run = self.slicer.modules.discguidedinterpolation.runs[-1]
        self.assertIn("--input", run)
        self.assertIn("--axis", run)

    def test_method_and_axis_reach_the_cli(self):
        effect = self.effect()
        effect.scriptedEffect.setParameter("DiscGuidedMethod", "shape")
        effect.scriptedEffect.setParameter("DiscGuidedAxis", "2")
        try:
            output = self.slicer.vtkOrientedImageData()
            effect.computePreviewLabelmap(merged_image(sparse_array()), output)
            run = " ".join(self.slicer.modules.discguidedinterpolation.runs[-1])
            self.assertIn("--method shape", run)
            self.assertIn("--axis 2", run)
            np.testing.assert_array_equal(to_array(output),
                                          discinterp.interpolate(sparse_array(), spacing=SPACING, method="shape"))
        finally:
            effect.scriptedEffect.setParameter("DiscGuidedMethod", "disc-aligned")
            effect.scriptedEffect.setParameter("DiscGuidedAxis", "auto")

    def test_cli_error_is_raised_with_its_message(self):
        effect = self.effect()
        output = self.slicer.vtkOrientedImageData()
        with self.assertRaises(RuntimeError) as e:
            effect.computePreviewLabelmap(merged_image(sparse_array(kept=KEPT[len(KEPT) // 2:len(KEPT) // 2 + 1])), output)
        self.assertIn("one annotated slice", str(e.exception).lower())
        self.assertEqual(self.slicer.mrmlScene.nodes, [])

    def test_option_change_goes_through_on_preview(self):
        effect = self.effect()
        effect.methodComboBox = effect_host.sys.modules["qt"].QComboBox()
        effect.axisComboBox = effect_host.sys.modules["qt"].QComboBox()
        effect.methodComboBox.currentText, effect.axisComboBox.currentText = "shape", "auto"
        effect.previewNode = object()
        calls = effect.previewCalls
        effect.previewComputationInProgress = True  # a preview is running: the guard holds
        effect.onOptionChanged(0)
        self.assertEqual(effect.previewCalls, calls)
        effect.previewComputationInProgress = False
        effect.onOptionChanged(0)
        self.assertEqual(effect.previewCalls, calls + 1)
        self.assertEqual(effect.scriptedEffect.parameter("DiscGuidedMethod"), "shape")
        effect.scriptedEffect.setParameter("DiscGuidedMethod", "disc-aligned")
        effect.previewNode = None

    def test_only_slicer_names(self):
        effect = self.effect()
        self.assertFalse(hasattr(effect, "clippedSourceImageDataRequired"))
        self.assertFalse(effect.clippedMasterImageDataRequired)

    def test_negative_control_an_effect_importing_its_own_package_does_not_load(self):
        # What the effect did before: import a sibling module through its package's name, which
        # Slicer's loader has replaced by the effect file itself.
        with tempfile.TemporaryDirectory() as tmp:
            lib = os.path.join(tmp, "SegmentEditorSiblingImportLib")
            os.makedirs(lib)
            open(os.path.join(lib, "__init__.py"), "w").close()
            with open(os.path.join(lib, "Logic.py"), "w") as f:
                f.write("VALUE = 1\n")
            with open(os.path.join(lib, "SegmentEditorEffect.py"), "w") as f:
                f.write("from SegmentEditorSiblingImportLib import Logic\n"
                        "class SegmentEditorEffect:\n    def __init__(self, scripted):\n        pass\n")
            sys.path.insert(0, tmp)
            try:
                with self.assertRaises(effect_host.LoadError) as e:
                    effect_host.load_effect(os.path.join(lib, "SegmentEditorEffect.py"))
                self.assertIn("ImportError", str(e.exception))
            finally:
                sys.path.remove(tmp)
                sys.modules.pop("SegmentEditorSiblingImportLib", None)


if __name__ == "__main__":
    CLI = sys.argv[1]
    unittest.main(argv=sys.argv[:1])
