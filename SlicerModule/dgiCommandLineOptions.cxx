#include "dgiCommandLineOptions.h"

#include "dgiImageIO.h"
#include "dgiProcess.h"
#include "dgiSurfaceIO.h"
#include "dgiInterpolationRequest.h"

#include "itkMultiThreaderBase.h"

#include <tclap/CmdLine.h>

#include <cctype>
#include <cmath>

#ifndef DGI_VERSION
#  define DGI_VERSION "0.0.0"
#endif

namespace dgi
{

namespace
{
/** The tool's command line as TCLAP declares it: the parser and every argument, registered with
 * it in this order (the order --help lists them in). */
struct Arguments
{
  TCLAP::CmdLine cmd{ "Dense label map from a sparsely annotated one by region-correspondence (maximal disc "
                      "guided) shape-based interpolation.",
                      ' ',
                      DGI_VERSION,
                      true };
  TCLAP::ValueArg<std::string> method{ "",
                                       "method",
                                       "Interpolation method: shape (plain shape-based), centroid (centroid-guided), "
                                       "disc-1999 (local centroids of internal discs), disc (disc correspondence, "
                                       "internal and external discs), disc-aligned (disc correspondence after a "
                                       "region-level alignment). Default: disc-aligned.",
                                       false,
                                       "disc-aligned",
                                       "shape|centroid|disc-1999|disc|disc-aligned",
                                       cmd };
  TCLAP::ValueArg<std::string> labelSlices{
    "",
    "label-slices",
    "Which slices of a label map count as annotated for each label: shared (every slice that holds any label "
    "is annotated for every label; a label absent from it ends there, fading out by mid-gap), per-label (each "
    "label between its own slices only; labels drawn on different slices are interpolated apart), or auto (per-label "
    "where the labels' own slices interleave, else shared). Oriented sections annotate every label. Default: auto.",
    false,
    "auto",
    "auto|shared|per-label",
    cmd
  };
  TCLAP::ValueArg<std::string> axis{ "",
                                     "axis",
                                     "Axis along which the annotated slices are stacked (index axis of the image), or "
                                     "auto to detect it. Default: auto.",
                                     false,
                                     "auto",
                                     "auto|0|1|2",
                                     cmd };
  TCLAP::ValueArg<std::string> labels{ "",
                                       "labels",
                                       "Labels to interpolate (default: every non-zero label). Voxels "
                                       "of other labels are kept as they are.",
                                       false,
                                       "",
                                       "L,..",
                                       cmd };
  TCLAP::ValueArg<std::string> slices{ "",
                                       "slices",
                                       "Annotated slice indices along the axis (default: the slices holding a label). "
                                       "A listed empty slice caps the object.",
                                       false,
                                       "",
                                       "I,..",
                                       cmd };
  TCLAP::ValueArg<std::string> debugDir{ "",
                                         "debug-dir",
                                         "Write PNG pictures of section pairs, their maximal discs, disc "
                                         "correspondences and point-correspondence field into this folder.",
                                         false,
                                         "",
                                         "DIR",
                                         cmd };
  TCLAP::ValueArg<std::string> surface{
    "",
    "surface",
    "Write the closed surface (regularised marching tetrahedra on a BCC lattice) to this model file: .vtk, "
    ".vtp, .stl, .obj or .ply, LPS coordinates. With several labels, every label's closed surface in this one "
    "file, each triangle's label in the cell array Label (.vtk, .vtp); see --surface-per-label.",
    false,
    "",
    "FILE",
    cmd
  };
  TCLAP::ValueArg<double> surfaceSpacing{
    "",
    "surface-spacing",
    "Cell size of the surface lattice in mm (default, and 0: the finest input spacing).",
    false,
    0.0,
    "MM",
    cmd
  };
  TCLAP::SwitchArg             surfacePerLabel{ "",
                                    "surface-per-label",
                                    "With several labels, write one model file per label, name-label<L>.ext, "
                                                "instead of one file holding them all (any model format).",
                                    cmd,
                                    false };
  TCLAP::SwitchArg             plainSurface{ "",
                                 "plain-surface",
                                 "Plain marching tetrahedra, without regularisation (for comparison).",
                                 cmd,
                                 false };
  TCLAP::ValueArg<std::string> report{ "",
                                       "report",
                                       "Write a JSON report: per label voxel count and volume (with --surface also "
                                       "the mesh volume, triangles and topology); method, parameters and timings.",
                                       false,
                                       "",
                                       "FILE.json",
                                       cmd };
  TCLAP::SwitchArg             progress{ "",
                             "progress",
                             "Print progress on stdout as <filter-progress> lines (the Slicer execution model's form).",
                             cmd,
                             false };
  TCLAP::ValueArg<int> threads{ "", "threads", "Number of threads (default, and 0: all cores).", false, 0, "N", cmd };
  TCLAP::ValueArg<long long> memoryLimit{
    "",
    "memory-limit",
    "Refuse a run whose estimated memory (input, output, sections, distance and correspondence fields, surface "
    "lattice) exceeds this many megabytes (MiB), before allocating it, with a message naming the estimate "
    "(default, and 0: 80% of the physical memory).",
    false,
    0,
    "MB",
    cmd
  };
  TCLAP::ValueArg<std::string> sections{
    "",
    "sections",
    "Oriented cross-sections instead of a label map: a text file naming single-slice images (size 1 along one "
    "axis, any direction cosines) in sweep order, one a line, relative to the list's folder; or a tracked "
    "sequence (.seq.mha, .seq.nrrd: frames on the third axis, Seq_FrameNNNN_ImageToReferenceTransform per frame); "
    "or closed planar contours as VTK polydata polylines (.vtk, .vtp; label from the cell array Label), "
    "rasterised at the output's finest spacing; or a DICOM RT structure set (.dcm: each ROI with CLOSED_PLANAR "
    "contours a label, in ROI order, its name and colour kept). Then give OUTPUT and --reference or --spacing (a "
    "file before OUTPUT is taken as the reference).",
    false,
    "",
    "LIST",
    cmd
  };
  TCLAP::SwitchArg skipInvalidContours{
    "",
    "skip-invalid-contours",
    "With an RT structure set: leave out a contour that is defective (fewer than three points, ContourData that "
    "disagree with NumberOfContourPoints, not planar, self-intersecting) with a warning, instead of refusing the file.",
    cmd
  };
  TCLAP::ValueArg<std::string> rtstructOut{
    "",
    "rtstruct-out",
    "With an RT structure set: also write the interpolated structures as a structure set (CLOSED_PLANAR contours "
    "traced from the interpolated distance on every plane of the output grid along the contours' normal; same ROI "
    "names, numbers and colours, the source's patient, study and frame of reference, new UIDs).",
    false,
    "",
    "FILE.dcm",
    cmd
  };
  TCLAP::ValueArg<double>      contourSpacing{ "",
                                          "contour-spacing",
                                          "With --rtstruct-out: the planes' spacing in mm along the contours' normal "
                                               "(default, and 0: the output grid's slices).",
                                          false,
                                          0.0,
                                          "MM",
                                          cmd };
  TCLAP::ValueArg<std::string> reference{
    "",
    "reference",
    "With --sections: the output grid is this image's (its geometry only); with an RT structure set also a folder "
    "holding its CT (or MR) series, read with ITK's GDCM reader (the series the structure set references, if the "
    "folder has several).",
    false,
    "",
    "IMAGE",
    cmd
  };
  TCLAP::ValueArg<double>      spacing{ "",
                                   "spacing",
                                   "With --sections: the output grid is the sections' bounding box (LPS axes) at "
                                        "this isotropic spacing in mm (0: not given).",
                                   false,
                                   0.0,
                                   "MM",
                                   cmd };
  TCLAP::ValueArg<std::string> input{
    "",
    "input",
    "The sparse label map, as a flag instead of the first file argument (then the "
    "only file argument is OUTPUT). Slicer passes it so, and only when one is chosen.",
    false,
    "",
    "INPUT",
    cmd
  };
  TCLAP::UnlabeledMultiArg<std::string> files{
    "files",
    "INPUT OUTPUT: the sparse label map (.nrrd, .nii, .nii.gz, .mha, .mhd) and the dense label map to write (same "
    "formats); with --sections or --input, OUTPUT only.",
    false,
    "INPUT OUTPUT",
    cmd
  };

  Arguments() { cmd.setExceptionHandling(false); }
};

/** Throws on an option TCLAP does not know, which it would otherwise take for a file name. */
void
RefuseUnknownOptions(TCLAP::CmdLine & cmd, int argc, char * argv[])
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--")
    {
      break;
    }
    if (arg.size() > 1 && arg[0] == '-' && !(arg.size() > 1 && std::isdigit(static_cast<unsigned char>(arg[1]))))
    {
      const std::string key = arg.substr(0, arg.find('='));
      bool              known = false;
      for (const TCLAP::Arg * option : cmd.getArgList())
      {
        known = known || key == "--" + option->getName() || key == "-" + option->getFlag();
      }
      if (!known)
      {
        throw InputError("unknown option " + key + " (see --help)");
      }
    }
  }
}

/** The --sections mode: OUTPUT (after an optional reference file) and one output grid, and no
 * label-map option. */
void
CheckSectionsMode(const Arguments & args, const std::string & second, CommandLineOptions & options)
{
  // With --sections the last positional argument is the output; a first one (as Slicer
  // passes its required input volume) is the reference grid.
  if (!second.empty())
  {
    if (args.reference.isSet())
    {
      throw InputError("with --sections give the output grid once: --reference " + args.reference.getValue() +
                       " or the file " + options.input + ", not both");
    }
    options.reference = options.input;
    options.output = second;
  }
  else
  {
    options.output = options.input;
  }
  options.input.clear();
  if (options.output.empty())
  {
    throw InputError("missing the output file OUTPUT, where to write the dense label map");
  }
  // --spacing 0 means not given (Slicer passes every number, at its default when unset).
  const bool spacingGiven = args.spacing.isSet() && options.spacing != 0.0;
  if (options.reference.empty() == !spacingGiven)
  {
    throw InputError("--sections needs the output grid: give --reference IMAGE or --spacing MM (one of them)");
  }
  if (spacingGiven && !(options.spacing > 0.0 && std::isfinite(options.spacing)))
  {
    throw InputError("--spacing must be a positive number of mm; got " + std::to_string(options.spacing));
  }
  // --axis auto, the default, is what Slicer passes when nobody chose an axis.
  if (args.slices.isSet() || (args.axis.isSet() && args.axis.getValue() != "auto"))
  {
    throw InputError("--slices and --axis apply to a label map, not to --sections (sections carry their own poses)");
  }
}

/** The label-map mode: INPUT and OUTPUT, and no --sections option. */
void
CheckLabelMapMode(const Arguments & args, const CommandLineOptions & options)
{
  if (args.reference.isSet() || (args.spacing.isSet() && options.spacing != 0.0))
  {
    throw InputError("--reference and --spacing apply to --sections; a label map's output has its own grid");
  }
  if (options.input.empty() || options.output.empty())
  {
    throw InputError(options.input.empty() ? "missing INPUT and OUTPUT (see --help)"
                                           : "missing the output file OUTPUT, where to write the dense label map");
  }
}

/** The file arguments and the sections' grid, by the mode (label map or --sections). */
void
ReadFiles(const Arguments & args, CommandLineOptions & options)
{
  const std::vector<std::string> positional = args.files.getValue();
  if (positional.size() > 2)
  {
    throw InputError("too many file arguments (" + std::to_string(positional.size()) +
                     "): give INPUT OUTPUT, or OUTPUT with --sections");
  }
  options.input = positional.size() > 0 ? positional[0] : "";
  std::string second = positional.size() > 1 ? positional[1] : "";
  if (args.input.isSet())
  {
    if (args.sections.isSet())
    {
      throw InputError("--input " + args.input.getValue() +
                       " (a label map) and --sections are two inputs: give one of them (with --sections, an output "
                       "grid is --reference IMAGE or --spacing MM)");
    }
    if (args.input.getValue().empty())
    {
      throw InputError("--input needs a file name");
    }
    if (positional.size() > 1)
    {
      throw InputError("with --input " + args.input.getValue() + " give OUTPUT only; got the file arguments " +
                       positional[0] + " and " + positional[1]);
    }
    second = options.input;
    options.input = args.input.getValue();
  }
  options.output = second;
  options.sections = args.sections.getValue();
  options.reference = args.reference.getValue();
  options.spacing = args.spacing.getValue();
  options.skipInvalidContours = args.skipInvalidContours.getValue();
  options.rtstructOut = args.rtstructOut.getValue();
  options.contourSpacing = args.contourSpacing.getValue();
  if (!(options.contourSpacing >= 0.0) || !std::isfinite(options.contourSpacing))
  {
    throw InputError("--contour-spacing must be a positive number of mm (0: the output grid's); got " +
                     std::to_string(options.contourSpacing));
  }
  if (!options.rtstructOut.empty() && !EndsWithIgnoringCase(options.rtstructOut, ".dcm"))
  {
    throw InputError("--rtstruct-out " + options.rtstructOut + ": a structure set is a .dcm file");
  }
  if (args.sections.isSet())
  {
    CheckSectionsMode(args, second, options);
  }
  else
  {
    CheckLabelMapMode(args, options);
  }
}

/** What to interpolate and how: --method, --axis, --labels and --slices. */
void
ReadInterpolation(const Arguments & args, CommandLineOptions & options)
{
  options.method = args.method.getValue();
  {
    MethodEnum m;
    if (!MethodFromName(options.method, m))
    {
      throw InputError("--method must be one of " + MethodNameList() + "; got '" + options.method + "'");
    }
  }
  options.labelSlices = args.labelSlices.getValue();
  {
    LabelSlicesEnum rule;
    if (!LabelSlicesFromName(options.labelSlices, rule))
    {
      throw InputError("--label-slices must be one of " + LabelSlicesNameList() + "; got '" + options.labelSlices +
                       "'");
    }
  }
  const std::string a = args.axis.getValue();
  if (a == "auto")
  {
    options.axis = -1;
  }
  else if (a == "0" || a == "1" || a == "2")
  {
    options.axis = a[0] - '0';
  }
  else
  {
    throw InputError("--axis must be auto, 0, 1 or 2; got '" + a + "'");
  }
  if (args.labels.isSet())
  {
    try
    {
      options.labels = ParseLabelList(args.labels.getValue(), "--labels");
    }
    catch (const InputError & e)
    {
      // Names, perhaps: a structure set's ROIs and a segmentation's segments have them.
      options.labelsError = e.what();
      std::stringstream items(args.labels.getValue());
      for (std::string item; std::getline(items, item, ',');)
      {
        options.labelNames.push_back(item);
      }
    }
  }
  if (args.slices.isSet())
  {
    options.slices = ParseIntegerList(args.slices.getValue(), "--slices");
    if (options.axis < 0)
    {
      throw InputError("--slices needs --axis: slice indices are along one axis");
    }
  }
}

/** What to write besides the dense map: --debug-dir, --progress, the surfaces and the report. */
void
ReadOutputs(const Arguments & args, CommandLineOptions & options)
{
  options.debugDir = args.debugDir.getValue();
  options.progress = args.progress.getValue();
  options.surface = args.surface.getValue();
  options.surfaceSpacing = args.surfaceSpacing.getValue();
  options.plainSurface = args.plainSurface.getValue();
  options.surfacePerLabel = args.surfacePerLabel.getValue();
  options.report = args.report.getValue();
  if (!(options.surfaceSpacing >= 0.0 && std::isfinite(options.surfaceSpacing)))
  {
    throw InputError("--surface-spacing must be a positive number of mm, or 0 for the finest input spacing; got " +
                     std::to_string(options.surfaceSpacing));
  }
  if (!options.surface.empty() && !IsModelFile(options.surface))
  {
    throw InputError("--surface " + options.surface +
                     " has an unsupported extension; use .vtk, .vtp, .stl, .obj or .ply");
  }
}

/** The machine's share: --threads and --memory-limit (its default from the physical memory). */
void
ReadResources(const Arguments & args, CommandLineOptions & options)
{
  options.threads = args.threads.getValue();
  if (options.threads < 0 || options.threads > static_cast<int>(ITK_MAX_THREADS))
  {
    throw InputError("--threads must be between 1 and " + std::to_string(ITK_MAX_THREADS) +
                     ", or 0 for all cores; got " + std::to_string(options.threads));
  }
  const long long memoryLimit = args.memoryLimit.getValue();
  if (memoryLimit < 0 || memoryLimit > (1ll << 40))
  {
    throw InputError("--memory-limit must be a number of megabytes between 1 and 2^40, or 0 for 80% of the "
                     "physical memory; got " +
                     std::to_string(memoryLimit));
  }
  options.memoryLimit = memoryLimit > 0
                          ? static_cast<unsigned long long>(memoryLimit) << 20
                          : static_cast<unsigned long long>(0.8 * static_cast<double>(PhysicalMemoryBytes()));
  if (options.memoryLimit == 0)
  {
    options.memoryLimit = ~0ull; // physical memory unknown: no limit
  }
}
} // namespace

CommandLineOptions
ParseCommandLine(int argc, char * argv[])
{
  Arguments args;
  RefuseUnknownOptions(args.cmd, argc, argv);
  args.cmd.parse(argc, argv);
  // The checks in the order the messages were always given: files and mode first.
  CommandLineOptions options;
  ReadFiles(args, options);
  ReadInterpolation(args, options);
  ReadOutputs(args, options);
  ReadResources(args, options);
  return options;
}

} // namespace dgi
