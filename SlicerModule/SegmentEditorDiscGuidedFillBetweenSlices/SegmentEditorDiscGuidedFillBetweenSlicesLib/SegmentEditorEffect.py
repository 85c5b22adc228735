"""Segment-editor effect "Fill between slices (disc-guided)".

Written like Slicer's own Fill between slices: an auto-complete effect
(AbstractScriptedSegmentEditorAutoCompleteEffect), so Slicer's base class provides the preview,
Apply, Cancel, the automatic re-run when the segments are edited, and the rule that only the
visible segments are interpolated and written back (hidden ones are left untouched). This file
adds the choice of method and slice axis, and computes the preview by running the extension's
CLI module DiscGuidedInterpolation on the merged label map (temporary volume nodes), so that it
needs nothing but Slicer and the CLI the extension installs.

Slicer loads this file under the name of its folder (qSlicerSegmentEditorScriptedEffect::
setPythonSource, qSlicerScriptedUtils::loadSourceAsModule), which hides the package of that
name: the file imports nothing from its own folder.
"""

import os

import qt
import vtk

import slicer
from SegmentEditorEffects import AbstractScriptedSegmentEditorAutoCompleteEffect

METHOD_PARAMETER = "DiscGuidedMethod"
AXIS_PARAMETER = "DiscGuidedAxis"
#: Methods offered, first the default (the CLI's --method values).
METHODS = ("disc-aligned", "disc", "disc-1999", "centroid", "shape")
#: Slice axes: auto or an image index axis (the CLI's --axis values).
AXES = ("auto", "0", "1", "2")
#: The CLI module that computes (slicer.modules.<name in lower case>).
CLI_MODULE = "discguidedinterpolation"


def run_cli(mergedImage, method, axis):
    """Interpolates the merged label map (vtkOrientedImageData) with the CLI module; returns the
    dense label map as a vtkImageData with mergedImage's dimensions and scalar type (extent from
    0). Raises RuntimeError with the module's message when it fails."""
    module = getattr(slicer.modules, CLI_MODULE, None)
    if module is None:
        raise RuntimeError("The CLI module Disc-guided Interpolation is not loaded: install the extension "
                           "DiscGuidedInterpolation (it brings the effect and the module together).")
    scene = slicer.mrmlScene
    inputNode = scene.AddNewNodeByClass("vtkMRMLLabelMapVolumeNode", "DiscGuidedFillInput")
    outputNode = scene.AddNewNodeByClass("vtkMRMLLabelMapVolumeNode", "DiscGuidedFillOutput")
    cliNode = None
    try:
        slicer.vtkSlicerSegmentationsModuleLogic.CreateLabelmapVolumeFromOrientedImageData(mergedImage, inputNode)
        parameters = {"inputVolume": inputNode, "outputVolume": outputNode, "method": method, "axis": axis}
        cliNode = slicer.cli.runSync(module, None, parameters, update_display=False)
        if cliNode.GetStatus() & cliNode.ErrorsMask:
            text = (cliNode.GetErrorText() or "").strip()
            raise RuntimeError(text.splitlines()[-1] if text else "Disc-guided interpolation failed")
        result = vtk.vtkImageData()
        result.DeepCopy(outputNode.GetImageData())
        return result
    finally:
        for node in (cliNode, inputNode, outputNode):
            if node is None:
                continue
            for helper in (getattr(node, "GetDisplayNode", None), getattr(node, "GetStorageNode", None)):
                attached = helper() if helper else None
                if attached is not None:
                    scene.RemoveNode(attached)
            scene.RemoveNode(node)


class SegmentEditorEffect(AbstractScriptedSegmentEditorAutoCompleteEffect):
    """Fills the slices between annotated ones by disc-guided shape-based interpolation."""

    def __init__(self, scriptedEffect):
        AbstractScriptedSegmentEditorAutoCompleteEffect.__init__(self, scriptedEffect)
        scriptedEffect.name = "Fill between slices (disc-guided)"
        self.minimumNumberOfSegments = 1
        # Neither the source volume's intensities nor a mask are used.
        self.clippedMasterImageDataRequired = False
        self.clippedMaskImageDataRequired = False

    def clone(self):
        import qSlicerSegmentationsEditorEffectsPythonQt as effects
        clonedEffect = effects.qSlicerSegmentEditorScriptedEffect(None)
        clonedEffect.setPythonSource(__file__.replace("\\", "/"))
        return clonedEffect

    def icon(self):
        path = os.path.join(os.path.dirname(__file__), "..", "Resources", "Icons",
                            "SegmentEditorDiscGuidedFillBetweenSlices.png")
        return qt.QIcon(path) if os.path.exists(path) else qt.QIcon()

    def helpText(self):
        return ("<html>Interpolates the visible segments between the slices where they are drawn, by "
                "region-correspondence (maximal disc guided) shape-based interpolation.<p>"
                "Draw a segment on a few slices, with any effect, then Initialize; the preview updates "
                "as you edit. Hidden segments are not changed. Method: disc-aligned (default) keeps thin "
                "oblique structures connected; shape is plain shape-based interpolation. Slice axis: auto "
                "detects the axis the drawn slices are stacked along.</html>")

    def setupOptionsFrame(self):
        AbstractScriptedSegmentEditorAutoCompleteEffect.setupOptionsFrame(self)
        self.methodComboBox = qt.QComboBox()
        for method in METHODS:
            self.methodComboBox.addItem(method)
        self.methodComboBox.toolTip = "Interpolation method (disc-aligned: the default)"
        self.scriptedEffect.addLabeledOptionsWidget("Method:", self.methodComboBox)
        self.axisComboBox = qt.QComboBox()
        for axis in AXES:
            self.axisComboBox.addItem(axis)
        self.axisComboBox.toolTip = "Image index axis the drawn slices are stacked along (auto: detect)"
        self.scriptedEffect.addLabeledOptionsWidget("Slice axis:", self.axisComboBox)
        self.methodComboBox.connect("currentIndexChanged(int)", self.onOptionChanged)
        self.axisComboBox.connect("currentIndexChanged(int)", self.onOptionChanged)

    def setMRMLDefaults(self):
        AbstractScriptedSegmentEditorAutoCompleteEffect.setMRMLDefaults(self)
        self.scriptedEffect.setParameterDefault(METHOD_PARAMETER, METHODS[0])
        self.scriptedEffect.setParameterDefault(AXIS_PARAMETER, AXES[0])

    def updateGUIFromMRML(self):
        AbstractScriptedSegmentEditorAutoCompleteEffect.updateGUIFromMRML(self)
        for box, name in ((self.methodComboBox, METHOD_PARAMETER), (self.axisComboBox, AXIS_PARAMETER)):
            wasBlocked = box.blockSignals(True)
            box.setCurrentText(self.scriptedEffect.parameter(name))
            box.blockSignals(wasBlocked)

    def updateMRMLFromGUI(self):
        AbstractScriptedSegmentEditorAutoCompleteEffect.updateMRMLFromGUI(self)
        self.scriptedEffect.setParameter(METHOD_PARAMETER, self.methodComboBox.currentText)
        self.scriptedEffect.setParameter(AXIS_PARAMETER, self.axisComboBox.currentText)

    def onOptionChanged(self, index):
        self.updateMRMLFromGUI()
        if self.getPreviewNode():
            # Through the base class's onPreview: its re-entry guard and its error display.
            self.onPreview()

    def computePreviewLabelmap(self, mergedImage, outputLabelmap):
        """mergedImage: the visible segments merged into one labelmap (Slicer's base class);
        outputLabelmap receives the interpolated labelmap on the same grid."""
        method = self.scriptedEffect.parameter(METHOD_PARAMETER) or METHODS[0]
        axis = self.scriptedEffect.parameter(AXIS_PARAMETER) or AXES[0]
        dense = run_cli(mergedImage, method, axis)
        # The CLI's volume starts at index 0; the preview has the merged image's extent and
        # geometry, as Slicer's own Fill between slices sets them.
        shift = vtk.vtkImageChangeInformation()
        shift.SetInputData(dense)
        shift.SetOutputExtentStart(mergedImage.GetExtent()[0::2])
        shift.Update()
        outputLabelmap.DeepCopy(shift.GetOutput())
        imageToWorld = vtk.vtkMatrix4x4()
        mergedImage.GetImageToWorldMatrix(imageToWorld)
        outputLabelmap.SetImageToWorldMatrix(imageToWorld)
