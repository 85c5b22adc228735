"""How 3D Slicer turns a CLI module's description and the values set in its GUI into a command
line, transcribed from Slicer's own code so that our tests meet the real rules, not a memory of
them:

- Base/Logic/vtkSlicerCLIModuleLogic.cxx, vtkSlicerCLIModuleLogic::ApplyTask, from "build the
  command line" to the end of the index parameters (Slicer commit
  583e9b37d50ead7daf7b783dce465ccaecec8809, https://github.com/Slicer/Slicer, lines 1198-1665);
- ModuleDescriptionParser/ModuleParameter.h of SlicerExecutionModel (commit
  6e167626e4178128634002ec8baf0af76df4c9ce): a parameter's value starts as its default.

Transcribed: the command, --returnparameterfile for modules with return parameters, the
flagged parameters in document order with the rule of each type, then the index parameters in
index order with Slicer's errors for missing ones ("No input data assigned to ..."). Left out:
shared-object modules (--processinformationaddress), points, regions, mini-scenes and
transforms, which this module does not declare; writing and reading the nodes' files is the
caller's (a node is a file path here).
"""

import xml.etree.ElementTree as ElementTree

# The parameter tags of the execution model (ModuleDescriptionParser).
_NOT_SIMPLE = {"boolean", "file", "directory", "string", "integer-vector", "float-vector", "double-vector",
               "string-vector", "image", "point", "pointfile", "region", "transform", "geometry", "table",
               "measurement"}
_STRINGS = {"file", "directory", "string", "integer-vector", "float-vector", "double-vector", "string-vector"}
_NODES = {"image", "geometry", "transform", "table", "measurement", "pointfile"}
_NO_INDEX_DEFAULT = {"image", "geometry", "transform", "table", "measurement", "file", "directory", "string",
                     "point", "pointfile", "region", "integer-vector", "float-vector", "double-vector",
                     "string-vector"}


class SlicerRunError(Exception):
    """The error text Slicer shows instead of running the module."""


class Parameter:
    def __init__(self, element):
        self.tag = element.tag
        text = lambda name: (element.findtext(name) or "").strip()
        self.name = text("name")
        self.label = text("label")
        self.longflag = text("longflag")
        self.flag = text("flag")
        self.index = text("index")
        self.channel = text("channel")
        self.value = text("default")  # ModuleParameter::SetDefault sets the value
        self.hidden = element.get("hidden") == "true"


def parameter_groups(description_xml):
    """The description's parameter groups, each a list of Parameter in document order."""
    root = ElementTree.fromstring(description_xml)
    groups = []
    for group in root.findall("parameters"):
        groups.append([Parameter(p) for p in group if p.tag not in ("label", "description")])
    return groups


def has_return_parameters(groups):
    """ModuleDescription::HasReturnParameters: an output parameter with neither flag nor index."""
    return any(p.channel == "output" and not p.flag and not p.longflag and not p.index
               for g in groups for p in g)


def command_line(description_xml, target, values=None, nodes=None, return_parameter_file=None):
    """The command line Slicer runs. values: {parameter name: value as the GUI sets it} for the
    non-node parameters (the others keep their defaults); nodes: {parameter name: file} for the
    image and model parameters with a node selected (the file Slicer writes for an input node and
    reads back for an output one). Raises SlicerRunError with Slicer's message where Slicer
    refuses to run."""
    values = values or {}
    nodes = nodes or {}
    groups = parameter_groups(description_xml)
    nodes_to_write, nodes_to_reload = {}, {}
    for g in groups:
        for p in g:
            if p.name in values:
                p.value = str(values[p.name])
            if p.tag in _NODES:
                # A node parameter's value is the node's ID ("" when none is selected).
                p.value = ("node:" + p.name) if p.name in nodes else ""
                if p.name in nodes:
                    (nodes_to_write if p.channel == "input" else nodes_to_reload)[p.value] = nodes[p.name]
    unknown = set(values) | set(nodes)
    unknown -= {p.name for g in groups for p in g}
    if unknown:
        raise KeyError("not parameters of the description: %s" % ", ".join(sorted(unknown)))

    args = [target]
    if has_return_parameters(groups):
        args += ["--returnparameterfile", return_parameter_file]

    # Run over all the parameters with flags.
    for g in groups:
        for p in g:
            if p.longflag:
                prefix, flag = "--", p.longflag
            elif p.flag:
                prefix, flag = "-", p.flag
            else:
                continue
            if p.tag not in _NOT_SIMPLE:
                # simple parameter, write flag and value
                args += [prefix + flag, p.value]
                continue
            if p.tag == "boolean":
                if p.value == "true":
                    args.append(prefix + flag)
                continue
            if p.tag in _STRINGS:
                # Only write out the flag if value is not empty
                if p.value != "":
                    args += [prefix + flag, p.value]
                continue
            if p.tag in _NODES:
                fname = ""
                if p.channel == "input" and p.value in nodes_to_write:
                    fname = nodes_to_write[p.value]
                if p.channel == "output" and p.value in nodes_to_reload:
                    fname = nodes_to_reload[p.value]
                # Only put out the flag if the node in nodesToWrite/Reload
                if fname:
                    args += [prefix + flag, fname]
                continue
            raise NotImplementedError("parameter type %s is not transcribed" % p.tag)

    # now tack on any parameters that are based on indices
    index_map = {}
    for g in groups:
        for p in g:
            if p.index != "":
                index_map[int(p.index)] = p
    for index in sorted(index_map):
        p = index_map[index]
        if p.tag not in _NO_INDEX_DEFAULT:
            args.append(p.value)
        elif p.tag in _STRINGS:
            if p.value != "":
                args.append(p.value)
            else:
                raise SlicerRunError('No value assigned to "%s"' % p.label)
        elif p.tag in ("point", "region"):
            raise SlicerRunError("Fiducials and ROIs are not currently supported as index arguments to modules.")
        else:
            fname = ""
            if p.channel == "input":
                fname = nodes_to_write.get(p.value, "")
            elif p.channel == "output":
                fname = nodes_to_reload.get(p.value, "")
            if fname:
                args.append(fname)
            else:
                raise SlicerRunError('No %s data assigned to "%s"' % (p.channel, p.label))
    return args
