// DiscGuidedInterpolation: the command-line tool (it becomes the Slicer CLI module).
//
//   DiscGuidedInterpolation [--method shape|centroid|disc-1999|disc|disc-aligned] [--axis auto|0|1|2]
//                           [--labels L,..] [--slices I,..] [--threads N] INPUT OUTPUT
//   DiscGuidedInterpolation --sections LIST [--reference IMAGE | --spacing MM] [options] OUTPUT
//
// Reads a sparsely annotated 3-D label map (NRRD, NIfTI, MetaImage), interpolates it and
// writes the dense label map with the input's geometry and pixel type; or interpolates oriented
// single-slice images (a text list, or a tracked .seq.mha/.seq.nrrd sequence) onto a reference
// grid. Exit 0 on success; on bad input one line on stderr and exit 1, and no output file.
#include "dgiCommandLine.h"
#include "dgiCommandLineOptions.h"
#include "dgiDebugPictures.h"
#include "dgiImageIO.h"
#include "dgiInterpolationRequest.h"
#include "dgiProcess.h"
#include "dgiSectionIO.h"
#include "dgiSlicerCommandLine.h"
#include "dgiSurfaceIO.h"
#include "itkDiscGuidedInterpolationImageFilter.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkCommand.h"
#include "itkMultiThreaderBase.h"

#include <nlohmann/json.hpp>
#include <tclap/CmdLine.h>

#include <chrono>
#include <fstream>
#include <map>

#include <cctype>
#include <filesystem>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#ifndef DGI_VERSION
#  define DGI_VERSION "0.0.0"
#endif

namespace
{
using Options = dgi::CommandLineOptions;

/** The request to the filter that the options make. */
dgi::InterpolationRequest
RequestOf(const Options & options)
{
  dgi::InterpolationRequest request;
  dgi::MethodFromName(options.method, request.Method); // checked by ParseCommandLine
  dgi::LabelSlicesFromName(options.labelSlices, request.LabelSlices);
  request.Axis = options.axis;
  request.Slices = options.slices;
  request.Threads = options.threads;
  request.KeepIntermediates = !options.debugDir.empty();
  // Surfaces where they are asked for; a report alone gives voxel volumes without waiting for meshes.
  request.Surfaces = !options.surface.empty();
  request.SurfaceSpacing = options.surfaceSpacing;
  request.Regularise = !options.plainSurface;
  request.MemoryLimit = options.memoryLimit;
  // What the tool already holds (its libraries, the images it read) besides the filter's input,
  // which the filter counts itself.
  request.HeldBytes = static_cast<double>(options.baseMemory) + options.heldBytes;
  return request;
}

/** The number of voxels of each label in the dense map. */
template <typename TImage>
std::map<typename TImage::PixelType, std::size_t>
LabelVoxelCounts(const TImage * output)
{
  using LabelType = typename TImage::PixelType;
  std::map<LabelType, std::size_t> counts;
  const LabelType *                p = output->GetBufferPointer();
  const std::size_t                n = output->GetBufferedRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    if (p[i] != LabelType{})
    {
      ++counts[p[i]];
    }
  }
  return counts;
}

/** Writes the labels' surfaces (--surface): all in that file, or with --surface-per-label and
 * several labels one file per label, name-label<L>.ext. Returns each label's file. */
template <typename TPipeline>
std::vector<std::string>
WriteSurfaceFiles(const TPipeline & pipeline, const Options & options)
{
  std::vector<std::string> surfaceFiles;
  if (options.surface.empty())
  {
    return surfaceFiles;
  }
  const auto & labels = pipeline.Dense->GetUsedLabels();
  const auto & surfaces = pipeline.GetSurfaces();
  if (options.surfacePerLabel && surfaces.size() > 1)
  {
    for (std::size_t l = 0; l < surfaces.size(); ++l)
    {
      const std::string path = dgi::LabelSurfacePath(options.surface, static_cast<long long>(labels[l]));
      dgi::WriteSurface(surfaces[l], path);
      surfaceFiles.push_back(path);
    }
    return surfaceFiles;
  }
  std::vector<long long> values;
  for (std::size_t l = 0; l < surfaces.size(); ++l)
  {
    values.push_back(static_cast<long long>(labels[l]));
  }
  dgi::WriteLabelledSurfaces(surfaces, values, options.surface);
  surfaceFiles.assign(surfaces.size(), options.surface);
  return surfaceFiles;
}

/** The report's run description: tool, files, method, section layout, parameters, timings and
 * memory. */
template <typename TPipeline>
nlohmann::json
RunReport(const TPipeline & pipeline, const Options & options, double seconds)
{
  using TFilter = typename TPipeline::DenseFilter;
  const TFilter * filter = pipeline.Dense.GetPointer();
  nlohmann::json  report;
  report["tool"] = "DiscGuidedInterpolation";
  report["version"] = DGI_VERSION;
  if (options.sections.empty())
  {
    report["input"] = options.input;
  }
  else
  {
    report["sections"] = options.sections;
    report["section_order"] = filter->GetUsedSectionOrder();
    if (!options.reference.empty())
    {
      report["reference"] = options.reference;
    }
    else
    {
      report["spacing_mm"] = options.spacing;
    }
  }
  report["output"] = options.output;
  report["method"] = dgi::MethodName(filter->GetMethod());
  report["slice_axis"] = filter->GetUsedSliceAxis();
  if (filter->GetUsedSectionLayout() != TFilter::SectionLayoutEnum::SlicesAlongOneAxis)
  {
    report["slice_axis"] = nullptr;
    report["slice_layout"] =
      filter->GetUsedSectionLayout() == TFilter::SectionLayoutEnum::OrientedSections ? "oriented" : "several-axes";
  }
  report["annotated_slices"] = filter->GetUsedSlices();
  if (filter->GetUsedSectionLayout() == TFilter::SectionLayoutEnum::SlicesAlongSeveralAxes)
  {
    report["axis_slices"] = filter->GetUsedAxisSlices(); // per index axis; empty where none
  }
  report["label_slices"] = dgi::LabelSlicesName(filter->GetUsedLabelSlices());
  const auto & dp = filter->GetDiscParameters();
  report["parameters"] = { { "minimum_disc_radius_pixels", dp.MinimumRadiusPixels },
                           { "disc_coverage_factor", dp.CoverageFactor },
                           { "external_discs", dp.External },
                           { "ridge_tolerance", dp.RidgeTolerance },
                           { "maximum_external_radius_ratio", dp.MaximumExternalRadiusRatio },
                           { "band_margin_pixels", filter->GetBandMarginPixels() },
                           { "surface_spacing_mm", options.surfaceSpacing },
                           { "surface_regularised", !options.plainSurface } };
  report["seconds"] = { { "total", seconds }, { "surfaces", pipeline.SurfaceSeconds() } };
  report["memory"] = { { "estimate_bytes",
                         pipeline.EstimatedMemory() + static_cast<double>(options.baseMemory) + options.heldBytes },
                       { "limit_bytes", options.memoryLimit } };
  nlohmann::json discs = nlohmann::json::array();
  for (const auto & c : filter->GetDiscCounts())
  {
    discs.push_back({ { "internal", c[0] }, { "external", c[1] } });
  }
  report["maximal_discs_per_section"] = discs;
  return report;
}

/** The report's entry of each label: voxels and volume, and its surface's size, volume and
 * topology. */
template <typename TPipeline>
nlohmann::json
LabelReports(const TPipeline & pipeline, const std::vector<std::string> & surfaceFiles)
{
  const auto *   output = pipeline.Dense->GetOutput();
  const auto &   labels = pipeline.Dense->GetUsedLabels();
  const auto &   spacing = output->GetSpacing();
  const double   voxel = spacing[0] * spacing[1] * spacing[2];
  auto           counts = LabelVoxelCounts(output);
  nlohmann::json perLabel = nlohmann::json::array();
  for (std::size_t l = 0; l < labels.size(); ++l)
  {
    nlohmann::json entry;
    entry["label"] = labels[l]; // its own type: uint64 labels above 2^63 stay positive
    entry["voxels"] = counts[labels[l]];
    entry["voxel_volume_mm3"] = static_cast<double>(counts[labels[l]]) * voxel;
    if (l < pipeline.GetSurfaces().size())
    {
      const auto & mesh = pipeline.GetSurfaces()[l];
      entry["mesh_volume_mm3"] = mesh.Volume();
      entry["triangles"] = mesh.Triangles.size();
      entry["vertices"] = mesh.Points.size();
      const auto topology = mesh.ComputeTopology();
      entry["closed_manifold"] = topology.BadEdges == 0 && topology.MisorientedEdges == 0;
      entry["euler_characteristic"] = topology.EulerCharacteristic;
      entry["degenerate_triangles"] = topology.DegenerateTriangles;
      if (l < surfaceFiles.size())
      {
        entry["surface"] = surfaceFiles[l];
      }
    }
    perLabel.push_back(entry);
  }
  return perLabel;
}

/** Writes the surfaces and the JSON report of a finished run. */
template <typename TPipeline>
void
WriteSurfacesAndReport(const TPipeline & pipeline, const Options & options, double seconds)
{
  const std::vector<std::string> surfaceFiles = WriteSurfaceFiles(pipeline, options);
  if (options.report.empty())
  {
    return;
  }
  nlohmann::json report = RunReport(pipeline, options, seconds);
  report["labels"] = LabelReports(pipeline, surfaceFiles);
  dgi::WriteAtomically(options.report, [&report](const std::string & path) {
    std::ofstream out(path);
    out << report.dump(2) << std::endl;
    if (!out)
    {
      throw dgi::InputError("cannot write the report");
    }
  });
}

/** A signal aborts the run at its next progress event (the filter then throws ProcessAborted). */
template <typename TPipeline>
void
ObserveInterrupts(TPipeline & pipeline)
{
  auto interrupt = itk::CStyleCommand::New();
  interrupt->SetCallback([](itk::Object * caller, const itk::EventObject &, void *) {
    if (dgi::InterruptSignal() != 0)
    {
      static_cast<itk::ProcessObject *>(caller)->AbortGenerateDataOn();
    }
  });
  pipeline.AddObserver(itk::ProgressEvent(), interrupt);
}

/** Progress for long runs, in the form the Slicer execution model reads on stdout. */
template <typename TPipeline>
void
ObserveProgress(TPipeline & pipeline)
{
  auto observer = itk::CStyleCommand::New();
  observer->SetClientData(&pipeline);
  observer->SetCallback([](itk::Object * caller, const itk::EventObject & event, void * data) {
    const auto * process = static_cast<itk::ProcessObject *>(caller);
    const auto * run = static_cast<const TPipeline *>(data);
    if (itk::StartEvent().CheckEvent(&event) && process == run->Dense.GetPointer())
    {
      std::cout << "<filter-start><filter-name>DiscGuidedInterpolation</filter-name>"
                   "<filter-comment>interpolating the label map</filter-comment></filter-start>"
                << std::endl;
    }
    else if (itk::ProgressEvent().CheckEvent(&event))
    {
      std::cout << "<filter-progress>" << run->Progress(process) << "</filter-progress>" << std::endl;
    }
    else if (itk::EndEvent().CheckEvent(&event) && process == run->Last())
    {
      std::cout << "<filter-end><filter-name>DiscGuidedInterpolation</filter-name></filter-end>" << std::endl;
    }
  });
  pipeline.AddObserver(itk::StartEvent(), observer);
  pipeline.AddObserver(itk::ProgressEvent(), observer);
  pipeline.AddObserver(itk::EndEvent(), observer);
}

/** Runs the pipeline; its failures (memory, a signal, ITK's exceptions) become InputError or
 * the interruption. */
template <typename TPipeline>
void
RunPipeline(TPipeline & pipeline, const dgi::InterpolationRequest & request)
{
  try
  {
    pipeline.Update();
  }
  catch (const itk::MemoryAllocationError &)
  {
    throw dgi::InputError(dgi::MemoryLimitMessage(pipeline, request, "the program", "--memory-limit MB"));
  }
  catch (const itk::ProcessAborted & e)
  {
    dgi::ThrowIfInterrupted();
    throw dgi::InputError(dgi::OneLine(e.GetDescription()));
  }
  catch (const itk::ExceptionObject & e)
  {
    dgi::ThrowIfInterrupted();
    throw dgi::InputError(dgi::OneLine(e.GetDescription()));
  }
  dgi::ThrowIfInterrupted();
  const std::string warning = dgi::NothingInterpolatedWarning(pipeline.Dense.GetPointer(), !request.Slices.empty());
  if (!warning.empty())
  {
    std::cerr << "DiscGuidedInterpolation: warning: " << warning << "." << std::endl;
  }
}

/** Prints the mean and the largest number of maximal discs per section (--debug-dir). */
void
PrintDiscCounts(const std::vector<std::array<std::size_t, 2>> & counts)
{
  if (counts.empty())
  {
    return;
  }
  std::size_t internal = 0, external = 0, most = 0;
  for (const auto & c : counts)
  {
    internal += c[0];
    external += c[1];
    most = std::max(most, c[0] + c[1]);
  }
  std::cout << "Maximal discs per section: " << static_cast<double>(internal) / counts.size() << " internal, "
            << static_cast<double>(external) / counts.size() << " external on average, at most " << most << " ("
            << counts.size() << " sections)" << std::endl;
}

/** --debug-dir: the correspondence pictures, the sections with the first surface, the disc
 * counts. */
template <typename TPipeline>
void
WriteDebugOutputs(const TPipeline & pipeline, const Options & options)
{
  const auto & filter = pipeline.Dense;
  const auto   files =
    dgi::WriteCorrespondencePictures(options.debugDir, filter->GetSections(), filter->GetPairCorrespondences());
  if (!pipeline.GetSurfaces().empty() && !filter->GetSections().empty())
  {
    // The sections and the first label's surface together (the fan of an ultrasound sweep).
    const std::string picture = (std::filesystem::path(options.debugDir) / "sections-and-surface.png").string();
    dgi::WriteSectionsAndSurfacePicture(picture, filter->GetSections(), pipeline.GetSurfaces()[0]);
    std::cout << "Wrote " << picture << std::endl;
  }
  std::cout << "Wrote " << files.size() << " correspondence pictures to " << options.debugDir
            << (files.empty() ? " (none: the method has no disc correspondence)" : "") << std::endl;
  PrintDiscCounts(filter->GetDiscCounts());
}

/** Interpolates a label image of pixel type TPixel, or (image null) the oriented sections. */
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
Interpolate(const typename itk::Image<TPixel, 3>::Pointer &              image,
            const Options &                                              options,
            const std::vector<typename itk::Image<TPixel, 3>::Pointer> & sections = {},
            const itk::ImageBase<3> *                                    reference = nullptr)
{
  using ImageType = itk::Image<TPixel, 3>;
  using Pipeline = dgi::InterpolationPipeline<ImageType>;
  const dgi::InterpolationRequest request = RequestOf(options);
  dgi::SectionInputs<ImageType>   sectionInputs{ sections, reference, options.spacing };
  Pipeline                        pipeline(request,
                    dgi::LabelsOfType<TPixel>(options.labels, "--labels", "this image's pixel type"),
                    image.GetPointer(),
                    image ? nullptr : &sectionInputs);
  ObserveInterrupts(pipeline);
  if (options.progress)
  {
    ObserveProgress(pipeline);
  }
  const auto start = std::chrono::steady_clock::now();
  RunPipeline(pipeline, request);
  if (!options.debugDir.empty())
  {
    WriteDebugOutputs(pipeline, options);
  }
  WriteSurfacesAndReport(
    pipeline, options, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return pipeline.Dense->GetOutput();
}

template <typename TPixel>
void
RunInteger(const dgi::ImageHeader & header, const Options & options)
{
  using ImageType = itk::Image<TPixel, 3>;
  auto image = dgi::ReadImage<ImageType>(header);
  dgi::ThrowIfInterrupted();
  auto result = Interpolate<TPixel>(image, options);
  dgi::WriteImage(result.GetPointer(), options.output);
}

/** Float label maps: accepted when every value is an integer; written back as float. */
template <typename TFloat>
void
RunFloat(const dgi::ImageHeader & header, const Options & options)
{
  using FloatImage = itk::Image<TFloat, 3>;
  using IntImage = itk::Image<int, 3>;
  auto image = dgi::ReadImage<FloatImage>(header);
  dgi::ThrowIfInterrupted();
  // The float image, and the float copy of the result written back.
  options.heldBytes = 2.0 * sizeof(TFloat) * static_cast<double>(image->GetLargestPossibleRegion().GetNumberOfPixels());
  auto labels = IntImage::New();
  labels->CopyInformation(image);
  labels->SetRegions(image->GetLargestPossibleRegion());
  labels->Allocate();
  itk::ImageRegionConstIterator<FloatImage> in(image, image->GetLargestPossibleRegion());
  itk::ImageRegionIterator<IntImage>        out(labels, labels->GetLargestPossibleRegion());
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    const TFloat v = in.Get();
    const bool   integral = std::isfinite(v) && v == std::round(v);
    if (!integral || std::abs(v) > static_cast<TFloat>(std::numeric_limits<int>::max()))
    {
      std::ostringstream m;
      m << "input " << header.Path << " has " << dgi::ComponentName(header.ComponentType) << " pixels with value " << v
        << " at " << in.GetIndex()
        << (integral ? ", an integer outside the range of 32-bit integers (-2147483648 to 2147483647), as which float "
                       "label maps are interpolated: store the map with an integer pixel type"
                     : "; a label map needs integer values");
      throw dgi::InputError(m.str());
    }
    out.Set(static_cast<int>(v));
  }
  auto result = Interpolate<int>(labels, options);
  auto back = FloatImage::New();
  back->CopyInformation(result);
  back->SetRegions(result->GetLargestPossibleRegion());
  back->Allocate();
  itk::ImageRegionConstIterator<IntImage> r(result, result->GetLargestPossibleRegion());
  itk::ImageRegionIterator<FloatImage>    b(back, back->GetLargestPossibleRegion());
  for (; !r.IsAtEnd(); ++r, ++b)
  {
    b.Set(static_cast<TFloat>(r.Get()));
  }
  dgi::WriteImage(back.GetPointer(), options.output);
}

/** Oriented sections of pixel type TPixel onto the reference grid or the sections' box. */
template <typename TPixel>
void
RunSections(const Options & options)
{
  using ImageType = itk::Image<TPixel, 3>;
  itk::ImageBase<3>::Pointer reference;
  double                     contourSpacing = options.spacing; // contours: rasterised at the output's finest spacing
  if (!options.reference.empty())
  {
    const dgi::ImageHeader                      header = dgi::ReadLabelMapHeader(options.reference, "reference");
    auto                                        grid = itk::Image<unsigned char, 3>::New(); // geometry only, no pixels
    itk::Image<unsigned char, 3>::SizeType      size;
    itk::Image<unsigned char, 3>::SpacingType   spacing;
    itk::Image<unsigned char, 3>::PointType     origin;
    itk::Image<unsigned char, 3>::DirectionType direction;
    for (unsigned int d = 0; d < 3; ++d)
    {
      size[d] = header.Size[d];
      spacing[d] = header.Spacing[d];
      origin[d] = header.Origin[d];
      for (unsigned int r = 0; r < 3; ++r)
      {
        direction[r][d] = header.Direction[d][r];
      }
    }
    grid->SetRegions(size);
    grid->SetSpacing(spacing);
    grid->SetOrigin(origin);
    grid->SetDirection(direction);
    reference = grid;
    contourSpacing = std::min({ spacing[0], spacing[1], spacing[2] });
  }
  std::vector<std::string> names;
  const auto               sections = dgi::ReadSections<ImageType>(options.sections, names, contourSpacing);
  std::vector<std::string> inputs;
  for (const auto & name : names)
  {
    std::error_code ec;
    if (std::filesystem::exists(name, ec))
    {
      inputs.push_back(name);
    }
  }
  inputs.push_back(options.sections);
  if (!options.reference.empty())
  {
    inputs.push_back(options.reference);
  }
  dgi::CheckOutputPath(options.output, inputs);
  auto result = Interpolate<TPixel>(nullptr, options, sections, reference.GetPointer());
  dgi::WriteImage(result.GetPointer(), options.output);
}

void
Run(const Options & options)
{
  if (!options.sections.empty())
  {
    // Sections are integer label images (SectionComponentType refuses others).
    return dgi::DispatchIntegerComponent(
      dgi::SectionComponentType(options.sections),
      [&](auto pixel) { RunSections<decltype(pixel)>(options); },
      [&] { RunSections<long long>(options); });
  }
  const dgi::ImageHeader header = dgi::ReadLabelMapHeader(options.input, "input", false);
  {
    // Refuse a header announcing more than the memory limit before reading any pixel: the
    // image, and an output of its size (float maps: also their integer copies).
    double voxels = 1.0;
    for (const auto n : header.Size)
    {
      voxels *= static_cast<double>(n);
    }
    const bool real =
      header.ComponentType == itk::IOComponentEnum::FLOAT || header.ComponentType == itk::IOComponentEnum::DOUBLE;
    const double component = static_cast<double>(header.IO->GetComponentSize());
    const double bytes =
      voxels * (real ? 2.0 * component + 2.0 * sizeof(int) : 2.0 * component) + static_cast<double>(options.baseMemory);
    if (bytes > static_cast<double>(options.memoryLimit))
    {
      std::ostringstream size;
      size << header.Size[0] << " x " << header.Size[1] << " x " << header.Size[2];
      throw dgi::InputError("input " + header.Path + " announces " + size.str() + " voxels of " +
                            dgi::ComponentName(header.ComponentType) + ": " +
                            dgi::MemoryLimitMessage(bytes, {}, 0.0, "", options.memoryLimit, "--memory-limit MB"));
    }
  }
  dgi::CheckVoxelCount(header, "input");
  dgi::CheckOutputPath(options.output, { options.input });
  for (const std::string & extra : { options.surface, options.report })
  {
    if (!extra.empty())
    {
      const auto      parent = std::filesystem::path(extra).parent_path();
      std::error_code ec;
      if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
      {
        throw dgi::InputError("output folder does not exist: " + parent.string());
      }
    }
  }
  return dgi::DispatchIntegerComponent(
    header.ComponentType,
    [&](auto pixel) { RunInteger<decltype(pixel)>(header, options); },
    [&] {
      if (header.ComponentType == itk::IOComponentEnum::FLOAT)
      {
        return RunFloat<float>(header, options);
      }
      if (header.ComponentType == itk::IOComponentEnum::DOUBLE)
      {
        return RunFloat<double>(header, options);
      }
      throw dgi::InputError("input " + header.Path + " has unsupported pixel type " +
                            dgi::ComponentName(header.ComponentType));
    });
}
} // namespace

#ifdef main
// Built by SlicerExecutionModel's SEMMacroBuildCLI, which compiles this file with
// -Dmain=ModuleEntryPoint and calls the entry point from a wrapper that declares
// extern "C" int ModuleEntryPoint(int, char*[]) (CMake/SEMCommandLineLibraryWrapper.cxx); real
// CLIs get the same C declaration from their generated <name>CLP.h (GenerateCLP.cxx,
// GeneratePluginEntryPoints). Declared here, the entry point below has C linkage, as the
// wrapper expects; in the standalone build main is main.
extern "C" int
main(int argc, char * argv[]);
#endif

int
main(int argc, char * argv[])
{
  const std::string name = "DiscGuidedInterpolation";
  dgi::InstallInterruptHandlers();
  dgi::TrackCommittedFiles();
  return dgi::RunCommandLineTool(
    name,
    [&] {
      // 3D Slicer: --xml prints the module description; Slicer's own arguments and its
      // underscore spellings of our options are handled here (dgiSlicerCommandLine.h).
      dgi::SlicerCommandLine slicer(argc, argv);
      if (slicer.PrintXml())
      {
        std::cout << dgi::SlicerModuleDescription() << std::flush;
        return 0;
      }
      Options options = dgi::ParseCommandLine(slicer.Argc(), slicer.Argv());
      options.baseMemory = dgi::ResidentMemoryBytes();
      if (options.threads > 0)
      {
        itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(static_cast<itk::ThreadIdType>(options.threads));
      }
      // A failure after some outputs were written (an interruption while writing the surfaces,
      // a full disk) removes them: a run leaves all its outputs or none.
      try
      {
        Run(options);
        if (!slicer.ReturnParameterFile().empty())
        {
          dgi::WriteReturnParameters(slicer.ReturnParameterFile(), {}); // no return parameters declared
        }
        dgi::ThrowIfInterrupted();
      }
      catch (...)
      {
        dgi::RemoveCommittedFiles();
        throw;
      }
      return 0;
    },
    "error: ");
}
