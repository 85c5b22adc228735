"""A host for the segment-editor effect outside 3D Slicer: the code that loads, registers and
runs it, transcribed from Slicer's source (Slicer commit 583e9b37d50ead7daf7b783dce465ccaecec8809,
https://github.com/Slicer/Slicer), with stand-ins for Qt and MRML where only their behaviour
matters.

Transcribed:
- load_effect: qSlicerSegmentEditorScriptedEffect::setPythonSource
  (Modules/Loadable/Segmentations/EditorEffects/qSlicerSegmentEditorScriptedEffect.cxx): module
  name = the effect file's folder, class name = its base name + "Effect" unless it ends so, a
  class already in sys.modules under that name wins, else qSlicerScriptedUtils::loadSourceAsModule
  (Base/QTCore/qSlicerScriptedUtils.cxx) runs exactly its Python string; the class is
  instantiated with the C++ effect and registered.
- vtkSlicerSegmentationsModuleLogic.CreateLabelmapVolumeFromOrientedImageData and
  CreateOrientedImageDataFromVolumeNode (Modules/Loadable/Segmentations/Logic/
  vtkSlicerSegmentationsModuleLogic.cxx, with CopyOrientedImageDataToVolumeNode: identity image
  data, IJK to RAS from the image's, extent shifted to 0).
- slicer.cli.runSync (Base/Python/slicer/cli.py: createNode, setNodeParameters, run) and the CLI
  logic's run of an executable module (Base/Logic/vtkSlicerCLIModuleLogic.cxx): input nodes
  written to temporary files, the command line of slicer_cli_logic.py, the process run, its
  status (CompletedWithErrors on a non-zero exit, stderr as the error text), output nodes read
  back. Volumes are written and read as NRRD in LPS, as Slicer's volume storage does (RAS to LPS
  flips the first two axes).

Stand-ins: the qt module (QIcon, QComboBox, QTimer), MRML nodes as plain Python objects, the
effect's base class AbstractScriptedSegmentEditorAutoCompleteEffect reduced to what our effect
calls (its constructor's attributes are transcribed from
Modules/Loadable/Segmentations/EditorEffects/Python/SegmentEditorEffects/
AbstractScriptedSegmentEditorAutoCompleteEffect.py; onPreview keeps its re-entry guard).
"""

import os
import subprocess
import sys
import tempfile
import types

import numpy as np
import vtk
from vtk.util import numpy_support

import discinterp
import slicer_cli_logic

_LPS = np.diag([-1.0, -1.0, 1.0])


class OrientedImageData(vtk.vtkImageData):
    """slicer.vtkOrientedImageData: a vtkImageData whose geometry is an image-to-world matrix
    (origin, spacing and axis directions), as in Libs/vtkSegmentationCore/vtkOrientedImageData."""

    def SetImageToWorldMatrix(self, matrix):
        m = np.array([[matrix.GetElement(r, c) for c in range(4)] for r in range(4)])
        spacing = np.linalg.norm(m[:3, :3], axis=0)
        direction = m[:3, :3] / spacing
        self.SetSpacing(*spacing)
        self.SetOrigin(*m[:3, 3])
        d = vtk.vtkMatrix3x3()
        for r in range(3):
            for c in range(3):
                d.SetElement(r, c, direction[r, c])
        self.SetDirectionMatrix(d)

    def GetImageToWorldMatrix(self, matrix):
        d = self.GetDirectionMatrix()
        direction = np.array([[d.GetElement(r, c) for c in range(3)] for r in range(3)])
        m = np.eye(4)
        m[:3, :3] = direction @ np.diag(self.GetSpacing())
        m[:3, 3] = self.GetOrigin()
        for r in range(4):
            for c in range(4):
                matrix.SetElement(r, c, m[r, c])


def _matrix(m):
    out = vtk.vtkMatrix4x4()
    for r in range(4):
        for c in range(4):
            out.SetElement(r, c, m[r][c])
    return out


class VolumeNode:
    """vtkMRMLLabelMapVolumeNode: image data with identity geometry and an IJK to RAS matrix."""

    def __init__(self, name):
        self.name = name
        self.image = None
        self.ijkToRas = np.eye(4)

    def SetAndObserveImageData(self, image):
        self.image = image

    def GetImageData(self):
        return self.image

    def SetIJKToRASMatrix(self, matrix):
        self.ijkToRas = np.array([[matrix.GetElement(r, c) for c in range(4)] for r in range(4)])

    def GetIJKToRASMatrix(self, matrix):
        for r in range(4):
            for c in range(4):
                matrix.SetElement(r, c, self.ijkToRas[r, c])

    def ShiftImageDataExtentToZeroStart(self):
        # vtkMRMLVolumeNode::ShiftImageDataExtentToZeroStart: the extent from 0, the origin moved
        # by the shift so that every voxel keeps its place.
        extent = self.image.GetExtent()
        start = np.array(extent[0::2], dtype=float)
        shift = vtk.vtkImageChangeInformation()
        shift.SetInputData(self.image)
        shift.SetOutputExtentStart(0, 0, 0)
        shift.Update()
        shifted = vtk.vtkImageData()
        shifted.ShallowCopy(shift.GetOutput())
        self.image = shifted
        self.ijkToRas[:3, 3] = self.ijkToRas[:3, :3] @ start + self.ijkToRas[:3, 3]

    def GetDisplayNode(self):
        return None

    def GetStorageNode(self):
        return None


class SegmentationsModuleLogic:
    @staticmethod
    def CreateLabelmapVolumeFromOrientedImageData(orientedImageData, labelmapVolumeNode):
        # CopyOrientedImageDataToVolumeNode(shallowCopy=true, shiftImageDataExtentToZeroStart=true)
        identity = vtk.vtkImageData()
        identity.ShallowCopy(orientedImageData)
        identity.SetOrigin(0, 0, 0)
        identity.SetSpacing(1, 1, 1)
        identity.SetDirectionMatrix(vtk.vtkMatrix3x3())
        labelmapVolumeNode.SetAndObserveImageData(identity)
        m = vtk.vtkMatrix4x4()
        orientedImageData.GetImageToWorldMatrix(m)
        labelmapVolumeNode.SetIJKToRASMatrix(m)
        labelmapVolumeNode.ShiftImageDataExtentToZeroStart()
        return True

    @staticmethod
    def CreateOrientedImageDataFromVolumeNode(volumeNode, outputParentTransformNode=None):
        oriented = OrientedImageData()
        oriented.DeepCopy(volumeNode.GetImageData())
        m = vtk.vtkMatrix4x4()
        volumeNode.GetIJKToRASMatrix(m)
        oriented.SetImageToWorldMatrix(m)
        return oriented


class Scene:
    def __init__(self):
        self.nodes = []

    def AddNewNodeByClass(self, className, name=""):
        if className != "vtkMRMLLabelMapVolumeNode":
            raise NotImplementedError(className)
        node = VolumeNode(name)
        self.nodes.append(node)
        return node

    def AddNode(self, node):
        self.nodes.append(node)
        return node

    def RemoveNode(self, node):
        self.nodes.remove(node)


class CommandLineModuleNode:
    """vtkMRMLCommandLineModuleNode: parameters by name, status and error text."""
    Idle, Scheduled, Running, Completed, CompletedWithErrors = 0, 1, 2, 0x08, 0x08 | 0x20
    ErrorsMask = 0x20

    def __init__(self):
        self.parameters = {}
        self.status = self.Idle
        self.errorText = ""
        self.commandLine = None

    def GetStatus(self):
        return self.status

    def GetErrorText(self):
        return self.errorText


class CLIModule:
    """slicer.modules.<name>: an executable CLI module and its description (from --xml)."""

    def __init__(self, executable):
        self.executable = executable
        self.description = subprocess.run([executable, "--xml"], check=True, capture_output=True, text=True).stdout
        self.runs = []


def _write_volume(node, path):
    """A volume node to NRRD in LPS (Slicer's volume storage)."""
    image = node.GetImageData()
    dims = image.GetDimensions()
    array = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(dims[2], dims[1], dims[0])
    ras = node.ijkToRas
    spacing = np.linalg.norm(ras[:3, :3], axis=0)
    direction = _LPS @ (ras[:3, :3] / spacing)
    origin = _LPS @ ras[:3, 3]
    discinterp.write_image(path, np.ascontiguousarray(array), spacing=tuple(spacing), origin=tuple(origin),
                           direction=direction)


def _read_volume(path, node):
    array, spacing, origin, direction = discinterp.read_image(path)
    image = vtk.vtkImageData()
    image.SetDimensions(array.shape[2], array.shape[1], array.shape[0])
    scalars = numpy_support.numpy_to_vtk(np.ascontiguousarray(array).ravel(), deep=True)
    image.GetPointData().SetScalars(scalars)
    node.SetAndObserveImageData(image)
    ras = np.eye(4)
    ras[:3, :3] = _LPS @ np.asarray(direction) @ np.diag(spacing)
    ras[:3, 3] = _LPS @ np.asarray(origin)
    node.SetIJKToRASMatrix(_matrix(ras))


def run_sync(module, node=None, parameters=None, delete_temporary_files=True, update_display=True,
             hide_window=True):
    """slicer.cli.runSync for an executable module."""
    if node is None:
        # createNode: cliLogic.CreateNodeInScene() adds the new node to the scene.
        node = sys.modules["slicer"].mrmlScene.AddNode(CommandLineModuleNode())
    node.parameters.update(parameters or {})
    with tempfile.TemporaryDirectory(prefix="dgi-slicer-cli-") as tmp:
        values, files, outputs = {}, {}, {}
        channels = {p.name: p.channel for g in slicer_cli_logic.parameter_groups(module.description) for p in g}
        for name, value in node.parameters.items():
            if isinstance(value, VolumeNode):
                path = os.path.join(tmp, "%s.nrrd" % name)
                files[name] = path
                if channels.get(name) == "output":
                    outputs[name] = (path, value)
                else:
                    _write_volume(value, path)
            else:
                values[name] = value
        try:
            args = slicer_cli_logic.command_line(module.description, module.executable, values, files)
        except slicer_cli_logic.SlicerRunError as e:
            node.status, node.errorText = node.CompletedWithErrors, str(e)
            return node
        node.commandLine = args
        module.runs.append(args)
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            node.status, node.errorText = node.CompletedWithErrors, r.stderr
            return node
        for path, volume in outputs.values():
            _read_volume(path, volume)
        node.status = node.Completed
    return node


class ScriptedEffect:
    """The C++ qSlicerSegmentEditorScriptedEffect as the Python effect sees it."""

    def __init__(self):
        self.name = ""
        self.parameters = {}
        self.registered = []
        self.pythonObject = None

    def parameter(self, name):
        return self.parameters.get(name, "")

    def setParameter(self, name, value):
        self.parameters[name] = str(value)

    def setParameterDefault(self, name, value):
        self.parameters.setdefault(name, str(value))

    def self(self):
        return self.pythonObject

    def setPythonSource(self, path):
        return set_python_source(self, path)


class AbstractScriptedSegmentEditorAutoCompleteEffect:
    def __init__(self, scriptedEffect):
        # Transcribed attributes of Slicer's constructor.
        scriptedEffect.perSegment = False
        self.scriptedEffect = scriptedEffect
        self.minimumNumberOfSegments = 1
        self.minimumNumberOfSegmentsWithEditableArea = 1
        self.clippedMasterImageDataRequired = False
        self.clippedMaskImageDataRequired = False
        self.previewComputationInProgress = False
        self.previewNode = None
        self.previewCalls = 0
        self.errors = []

    def register(self):
        self.scriptedEffect.registered.append(self)

    def setupOptionsFrame(self):
        pass

    def setMRMLDefaults(self):
        pass

    def updateGUIFromMRML(self):
        pass

    def updateMRMLFromGUI(self):
        pass

    def getPreviewNode(self):
        return self.previewNode

    def onPreview(self):
        # Slicer's onPreview: the re-entry guard and the error display around preview().
        if self.previewComputationInProgress:
            return
        self.previewComputationInProgress = True
        try:
            try:
                self.preview()
            except Exception as e:  # slicer.util.tryWithErrorDisplay shows it
                self.errors.append(str(e))
        finally:
            self.previewComputationInProgress = False

    def preview(self):
        self.previewCalls += 1


def install_stand_ins(cli_executable):
    """Puts the stand-in modules (qt, slicer, SegmentEditorEffects,
    qSlicerSegmentationsEditorEffectsPythonQt) into sys.modules; returns the slicer module."""
    qt = types.ModuleType("qt")

    class QIcon:
        def __init__(self, path=""):
            self.path = path

    class QComboBox:
        def __init__(self):
            self.items, self.currentText, self.toolTip = [], "", ""

        def addItem(self, text):
            self.items.append(text)

        def connect(self, signal, slot):
            pass

        def blockSignals(self, block):
            return False

        def setCurrentText(self, text):
            self.currentText = text

    qt.QIcon, qt.QComboBox = QIcon, QComboBox
    slicer = types.ModuleType("slicer")
    slicer.mrmlScene = Scene()
    slicer.vtkOrientedImageData = OrientedImageData
    slicer.vtkSlicerSegmentationsModuleLogic = SegmentationsModuleLogic
    slicer.modules = types.SimpleNamespace(discguidedinterpolation=CLIModule(cli_executable))
    slicer.cli = types.SimpleNamespace(runSync=run_sync)
    effects = types.ModuleType("SegmentEditorEffects")
    effects.AbstractScriptedSegmentEditorAutoCompleteEffect = AbstractScriptedSegmentEditorAutoCompleteEffect
    editor = types.ModuleType("qSlicerSegmentationsEditorEffectsPythonQt")
    editor.qSlicerSegmentEditorScriptedEffect = lambda parent: ScriptedEffect()
    # For the hidden scripted module that registers the effect at start-up.
    loadable = types.ModuleType("slicer.ScriptedLoadableModule")

    class ScriptedLoadableModule:
        def __init__(self, parent):
            self.parent = parent

    loadable.ScriptedLoadableModule = ScriptedLoadableModule
    slicer.ScriptedLoadableModule = loadable
    slicer.startupCallbacks = []
    slicer.app = types.SimpleNamespace(
        connect=lambda signal, slot: slicer.startupCallbacks.append(slot) if signal == "startupCompleted()" else None)
    for name, module in (("qt", qt), ("slicer", slicer), ("slicer.ScriptedLoadableModule", loadable),
                         ("SegmentEditorEffects", effects), ("qSlicerSegmentationsEditorEffectsPythonQt", editor)):
        sys.modules[name] = module
    return slicer


class LoadError(Exception):
    """setPythonSource returned false (Slicer logs the Python error and skips the effect)."""


def set_python_source(scripted, path):
    """qSlicerSegmentEditorScriptedEffect::setPythonSource(path) on the C++ effect `scripted`;
    raises LoadError where Slicer's returns false (with what Slicer would log)."""
    if not path.endswith(".py") and not path.endswith(".pyc"):
        raise LoadError("not a Python source: " + path)
    # Use parent directory name as module name
    module_name = os.path.basename(os.path.dirname(path))
    # Use filename as class name
    class_name = os.path.splitext(os.path.basename(path))[0]
    if not class_name.endswith("Effect"):
        class_name += "Effect"
    module = sys.modules.get(module_name)
    cls = getattr(module, class_name, None) if module else None
    if cls is None:
        global_dict = {"__builtins__": __builtins__}
        local_dict = {}
        # qSlicerScriptedUtils::loadSourceAsModule, its Python string verbatim.
        source = ("import importlib.util;"
                  "import sys;"
                  "spec = importlib.util.spec_from_file_location(%r, %r);"
                  "module = importlib.util.module_from_spec(spec);"
                  "sys.modules[%r] = module;"
                  "spec.loader.exec_module(module)") % (module_name, path, module_name)
        try:
            exec(source, global_dict, local_dict)
        except Exception as e:
            raise LoadError("loadSourceAsModule - Failed to load file %s as module %s: %s: %s"
                            % (path, module_name, type(e).__name__, e))
        cls = getattr(sys.modules[module_name], class_name, None)
    if cls is None:
        raise LoadError("Failed to load segment editor scripted effect: class %s was not found in %s"
                        % (class_name, path))
    scripted.pythonObject = cls(scripted)
    return True


def load_effect(path):
    """A new C++ effect with setPythonSource(path), then register(), as the hidden module's
    registerEditorEffect does: returns the registered Python effect object."""
    scripted = ScriptedEffect()
    scripted.setPythonSource(path)
    scripted.self().register()
    return scripted.self()
