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
#include "dgiContourTracing.h"
#include "dgiDebugPictures.h"
#include "dgiDicomSeries.h"
#include "dgiImageIO.h"
#include "dgiInterpolationRequest.h"
#include "dgiNamedLabels.h"
#include "dgiProcess.h"
#include "dgiSectionIO.h"
#include "dgiSegmentationIO.h"
#include "dgiSlicerCommandLine.h"
#include "dgiStructureSetIO.h"
#include "dgiSurfaceIO.h"
#include "itkDiscGuidedInterpolationImageFilter.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkCommand.h"
#include "itkMultiThreaderBase.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <memory>
#include <fstream>
#include <map>
#include <set>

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

/** Every label of the runs (one run per layer), in order: its run, its index there, its value. */
template <typename TPipeline>
struct RunLabel
{
  const TPipeline * Run;
  std::size_t       Index;
  long long         Value;
};

template <typename TPipeline>
std::vector<RunLabel<TPipeline>>
LabelsOfRuns(const std::vector<const TPipeline *> & runs)
{
  std::vector<RunLabel<TPipeline>> labels;
  for (const TPipeline * run : runs)
  {
    const auto & used = run->Dense->GetUsedLabels();
    for (std::size_t l = 0; l < used.size(); ++l)
    {
      labels.push_back({ run, l, static_cast<long long>(used[l]) });
    }
  }
  return labels;
}

/** Writes the labels' surfaces (--surface): all in that file, or with --surface-per-label and
 * several labels one file per label, name-label<L>.ext. Returns each label's file. */
template <typename TPipeline>
std::vector<std::string>
WriteSurfaceFiles(const std::vector<const TPipeline *> & runs, const Options & options)
{
  std::vector<std::string> surfaceFiles;
  if (options.surface.empty())
  {
    return surfaceFiles;
  }
  std::vector<dgi::TriangleMesh> surfaces;
  std::vector<long long>         values;
  for (const auto & label : LabelsOfRuns(runs))
  {
    if (label.Index < label.Run->GetSurfaces().size())
    {
      surfaces.push_back(label.Run->GetSurfaces()[label.Index]);
      values.push_back(label.Value);
    }
  }
  if (options.surfacePerLabel && surfaces.size() > 1)
  {
    for (std::size_t l = 0; l < surfaces.size(); ++l)
    {
      const std::string path = dgi::LabelSurfacePath(options.surface, values[l]);
      dgi::WriteSurface(surfaces[l], path);
      surfaceFiles.push_back(path);
    }
    return surfaceFiles;
  }
  dgi::WriteLabelledSurfaces(surfaces, values, options.surface);
  surfaceFiles.assign(surfaces.size(), options.surface);
  return surfaceFiles;
}

/** The report's run description: tool, files, method, section layout, parameters, timings and
 * memory. */
template <typename TPipeline>
nlohmann::json
RunReport(const std::vector<const TPipeline *> & runs, const Options & options, double seconds)
{
  using TFilter = typename TPipeline::DenseFilter;
  const TPipeline & pipeline = *runs.front();
  const TFilter *   filter = pipeline.Dense.GetPointer();
  nlohmann::json    report;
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
  double surfaceSeconds = 0.0, estimate = 0.0;
  for (const TPipeline * run : runs)
  {
    surfaceSeconds += run->SurfaceSeconds();
    estimate = std::max(estimate, run->EstimatedMemory());
  }
  report["seconds"] = { { "total", seconds }, { "surfaces", surfaceSeconds } };
  report["memory"] = { { "estimate_bytes", estimate + static_cast<double>(options.baseMemory) + options.heldBytes },
                       { "limit_bytes", options.memoryLimit } };
  if (runs.size() > 1)
  {
    // Overlapping structures are interpolated in layers, one run each; the fields above are the
    // first layer's.
    report["layers"] = runs.size();
  }
  nlohmann::json discs = nlohmann::json::array();
  for (const auto & c : filter->GetDiscCounts())
  {
    discs.push_back({ { "internal", c[0] }, { "external", c[1] } });
  }
  report["maximal_discs_per_section"] = discs;
  return report;
}

/** The report's entry of each label: voxels and volume (in its layer's map), its name, colour
 * and source identifier where the input names it, and its surface's size, volume and topology. */
template <typename TPipeline>
nlohmann::json
LabelReports(const std::vector<const TPipeline *> & runs,
             const std::vector<std::string> &       surfaceFiles,
             const dgi::NamedLabels *               names)
{
  nlohmann::json perLabel = nlohmann::json::array();
  std::map<const TPipeline *, std::map<typename TPipeline::DenseFilter::LabelType, std::size_t>> counts;
  std::size_t                                                                                    surfaceIndex = 0;
  for (const auto & label : LabelsOfRuns(runs))
  {
    const auto * output = label.Run->Dense->GetOutput();
    if (!counts.count(label.Run))
    {
      counts[label.Run] = LabelVoxelCounts(output);
    }
    const auto &   spacing = output->GetSpacing();
    const double   voxel = spacing[0] * spacing[1] * spacing[2];
    const auto     value = label.Run->Dense->GetUsedLabels()[label.Index];
    const auto     voxels = counts[label.Run][value];
    nlohmann::json entry;
    entry["label"] = value; // its own type: uint64 labels above 2^63 stay positive
    const std::size_t layer = static_cast<std::size_t>(std::find(runs.begin(), runs.end(), label.Run) - runs.begin());
    if (names)
    {
      for (const auto & named : *names)
      {
        if (named.Layer == layer && static_cast<long long>(named.Value) == label.Value)
        {
          entry["name"] = named.Name;
          if (named.HasColour)
          {
            entry["colour"] = named.Colour;
          }
          if (!named.Id.empty())
          {
            entry["id"] = named.Id;
          }
        }
      }
    }
    if (runs.size() > 1)
    {
      entry["layer"] = layer;
    }
    entry["voxels"] = voxels;
    entry["voxel_volume_mm3"] = static_cast<double>(voxels) * voxel;
    if (label.Index < label.Run->GetSurfaces().size())
    {
      const auto & mesh = label.Run->GetSurfaces()[label.Index];
      entry["mesh_volume_mm3"] = mesh.Volume();
      entry["triangles"] = mesh.Triangles.size();
      entry["vertices"] = mesh.Points.size();
      const auto topology = mesh.ComputeTopology();
      entry["closed_manifold"] = topology.BadEdges == 0 && topology.MisorientedEdges == 0;
      entry["euler_characteristic"] = topology.EulerCharacteristic;
      entry["degenerate_triangles"] = topology.DegenerateTriangles;
      if (surfaceIndex < surfaceFiles.size())
      {
        entry["surface"] = surfaceFiles[surfaceIndex];
      }
      ++surfaceIndex;
    }
    perLabel.push_back(entry);
  }
  return perLabel;
}

/** Writes the surfaces and the JSON report of finished runs (one per layer). */
template <typename TPipeline>
void
WriteSurfacesAndReport(const std::vector<const TPipeline *> & runs,
                       const Options &                        options,
                       double                                 seconds,
                       const dgi::NamedLabels *               names = nullptr)
{
  const std::vector<std::string> surfaceFiles = WriteSurfaceFiles(runs, options);
  if (options.report.empty())
  {
    return;
  }
  nlohmann::json report = RunReport(runs, options, seconds);
  report["labels"] = LabelReports(runs, surfaceFiles, names);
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

template <typename TPixel>
using PipelineOf = dgi::InterpolationPipeline<itk::Image<TPixel, 3>>;

/** Runs the interpolation (and surfaces) of a label image of pixel type TPixel, or (image null)
 * of the oriented sections, with `labels` (all if empty). */
template <typename TPixel>
std::unique_ptr<PipelineOf<TPixel>>
RunInterpolation(const typename itk::Image<TPixel, 3>::Pointer &              image,
                 const Options &                                              options,
                 const std::vector<TPixel> &                                  labels,
                 const std::vector<typename itk::Image<TPixel, 3>::Pointer> & sections = {},
                 const itk::ImageBase<3> *                                    reference = nullptr)
{
  using ImageType = itk::Image<TPixel, 3>;
  const dgi::InterpolationRequest request = RequestOf(options);
  dgi::SectionInputs<ImageType>   sectionInputs{ sections, reference, options.spacing };
  auto                            pipeline =
    std::make_unique<PipelineOf<TPixel>>(request, labels, image.GetPointer(), image ? nullptr : &sectionInputs);
  ObserveInterrupts(*pipeline);
  if (options.progress)
  {
    ObserveProgress(*pipeline);
  }
  if (!options.rtstructOut.empty())
  {
    pipeline->Dense->SetKeepDistanceFunction(true); // the contours are traced from it
  }
  RunPipeline(*pipeline, request);
  if (!options.debugDir.empty())
  {
    WriteDebugOutputs(*pipeline, options);
  }
  return pipeline;
}

/** Interpolates a label image of pixel type TPixel, or (image null) the oriented sections, and
 * writes the surfaces and the report. */
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
Interpolate(const typename itk::Image<TPixel, 3>::Pointer &              image,
            const Options &                                              options,
            const std::vector<typename itk::Image<TPixel, 3>::Pointer> & sections = {},
            const itk::ImageBase<3> *                                    reference = nullptr)
{
  const auto start = std::chrono::steady_clock::now();
  const auto pipeline =
    RunInterpolation<TPixel>(image,
                             options,
                             dgi::LabelsOfType<TPixel>(options.labels, "--labels", "this image's pixel type"),
                             sections,
                             reference);
  WriteSurfacesAndReport<PipelineOf<TPixel>>(
    { pipeline.get() }, options, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return pipeline->Dense->GetOutput();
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

/** The output grid of a reference image: its geometry, no pixels. */
itk::ImageBase<3>::Pointer
ReferenceGrid(const std::string & path)
{
  const dgi::ImageHeader                      header = dgi::ReadLabelMapHeader(path, "reference");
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
  return grid.GetPointer();
}

/** The labels of `layer` that --labels selects (all without it): names or values, each of
 * which must name some label. */
std::vector<unsigned short>
SelectedLabels(const Options & options, const dgi::NamedLabels & labels, unsigned int layer, const std::string & source)
{
  std::vector<std::string> wanted = options.labelNames;
  for (const auto & v : options.labels)
  {
    wanted.push_back(v.ToString());
  }
  std::vector<unsigned short> selected;
  for (const std::string & item : wanted)
  {
    const dgi::NamedLabel * found = nullptr;
    for (const auto & l : labels)
    {
      if (l.Name == item || std::to_string(l.Value) == item)
      {
        found = &l;
        break;
      }
    }
    for (const auto & l : labels)
    {
      if (!found && dgi::Lower(l.Name) == dgi::Lower(item))
      {
        found = &l;
      }
    }
    if (!found)
    {
      std::string known;
      for (const auto & l : labels)
      {
        known += (known.empty() ? "" : ", ") + std::to_string(l.Value) + " '" + l.Name + "'";
      }
      throw dgi::InputError("--labels: " + source + " has no structure named or numbered '" + item + "' (it has " +
                            known + ")");
    }
    if (found->Layer == layer)
    {
      selected.push_back(static_cast<unsigned short>(found->Value));
    }
  }
  return selected;
}

/** The sections of a structure set's contours, rasterised at `spacing`. */
std::vector<itk::Image<unsigned short, 3>::Pointer>
RasterisedSections(const std::vector<dgi::ContourSection> & contours, double spacing)
{
  std::vector<itk::Image<unsigned short, 3>::Pointer> sections;
  for (const auto & c : contours)
  {
    sections.push_back(dgi::RasteriseContourSection(c, spacing));
  }
  return sections;
}

/** The output grid the filter makes of sections at the options' spacing (their bounding box). */
itk::ImageBase<3>::Pointer
GridOfSections(const std::vector<itk::Image<unsigned short, 3>::Pointer> & sections, double spacing)
{
  auto probe = itk::DiscGuidedInterpolationImageFilter<itk::Image<unsigned short, 3>>::New();
  for (const auto & section : sections)
  {
    probe->AddSection(section);
  }
  probe->SetOutputSpacing(spacing);
  try
  {
    probe->UpdateOutputInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw dgi::InputError(dgi::OneLine(e.GetDescription()));
  }
  auto grid = itk::Image<unsigned char, 3>::New();
  grid->CopyInformation(probe->GetOutput());
  grid->SetRegions(probe->GetOutput()->GetLargestPossibleRegion());
  return grid.GetPointer();
}

/** --rtstruct-out: each structure's contours traced from its layer's interpolated distance. */
template <typename TPipeline>
void
WriteInterpolatedStructureSet(const std::vector<const TPipeline *> & runs,
                              const dgi::NamedLabels &               named,
                              const dgi::StructureSet &              set,
                              const Options &                        options,
                              const dgi::DicomSeries *               images)
{
  const auto &                        first = set.Sections.front();
  std::array<double, 3>               normal{ first.U[1] * first.V[2] - first.U[2] * first.V[1],
                                first.U[2] * first.V[0] - first.U[0] * first.V[2],
                                first.U[0] * first.V[1] - first.U[1] * first.V[0] };
  std::vector<dgi::StructureContours> structures;
  for (const auto & label : named)
  {
    const TPipeline * run = runs[label.Layer];
    const auto *      distance = run->Dense->GetDistanceOutput();
    const auto &      labels = distance->GetLabels();
    const auto        value = static_cast<typename TPipeline::DenseFilter::LabelType>(label.Value);
    const auto        index = static_cast<std::size_t>(std::find(labels.begin(), labels.end(), value) - labels.begin());
    dgi::StructureContours out;
    out.Structure = label;
    if (index < labels.size())
    {
      const dgi::PlaneStack planes = dgi::TracingPlanes(run->Dense->GetOutput(), value, normal, options.contourSpacing);
      out.Contours = dgi::TraceContours(*distance, index, planes);
    }
    structures.push_back(std::move(out));
    dgi::ThrowIfInterrupted();
  }
  dgi::WriteStructureSet(options.rtstructOut, set.Source, structures, {}, images);
}

/** The labels of `layer` among named labels that --labels selects (all without it), as TPixel:
 * names or values, each of which must name some label. */
template <typename TPixel>
std::vector<TPixel>
SelectedLabelsOfLayer(const Options &          options,
                      const dgi::NamedLabels & labels,
                      unsigned int             layer,
                      const std::string &      source)
{
  std::vector<TPixel> selected;
  for (const unsigned short v : SelectedLabels(options, labels, layer, source))
  {
    selected.push_back(static_cast<TPixel>(v));
  }
  return selected;
}

/** A Slicer segmentation (.seg.nrrd): each layer interpolated as a label map; written back as a
 * segmentation with the same segments (extents updated) where OUTPUT is a .seg.nrrd, else (one
 * layer) as a plain label map. */
template <typename TPixel>
void
RunSegmentation(const dgi::ImageHeader & header, const Options & options)
{
  auto segmentation = dgi::ReadSegmentation<TPixel>(header);
  dgi::ThrowIfInterrupted();
  dgi::NamedLabels & segments = segmentation.Segments;
  const unsigned int layers = static_cast<unsigned int>(segmentation.Layers.size());
  if (segments.empty())
  {
    // No segment keys: every label of the (one-layer) map is a segment named by its value.
    if (layers != 1)
    {
      throw dgi::InputError(header.Path + " holds " + std::to_string(layers) + " layers but no Segment keys");
    }
    std::set<long long> values;
    const TPixel *      p = segmentation.Layers[0]->GetBufferPointer();
    for (std::size_t i = 0; i < segmentation.Layers[0]->GetBufferedRegion().GetNumberOfPixels(); ++i)
    {
      if (p[i] > TPixel{})
      {
        values.insert(static_cast<long long>(p[i]));
      }
    }
    for (const long long v : values)
    {
      dgi::NamedLabel s;
      s.Value = static_cast<unsigned long long>(v);
      s.Name = s.Id = "Segment_" + std::to_string(v);
      segments.push_back(s);
    }
  }
  if (layers > 1 && !dgi::IsSegmentationFile(options.output))
  {
    throw dgi::InputError(header.Path + " has " + std::to_string(layers) +
                          " layers (overlapping segments), which one label map cannot hold: write OUTPUT as .seg.nrrd");
  }
  for (auto & s : segments)
  {
    if (s.Value > 65535)
    {
      throw dgi::InputError(header.Path + ": segment '" + s.Name + "' has label value " + std::to_string(s.Value) +
                            " (at most 65535 here)");
    }
  }
  const auto                                           start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<PipelineOf<TPixel>>>     runs;
  std::vector<typename itk::Image<TPixel, 3>::Pointer> results = segmentation.Layers;
  dgi::NamedLabels                                     named;
  for (unsigned int layer = 0; layer < layers; ++layer)
  {
    const std::vector<TPixel> labels = SelectedLabelsOfLayer<TPixel>(options, segments, layer, header.Path);
    const bool                chosen = !labels.empty() || (options.labels.empty() && options.labelNames.empty());
    const auto                of = dgi::LabelsOfLayer(segments, layer);
    bool                      drawn = false;
    for (const dgi::NamedLabel * s : of)
    {
      drawn = drawn || std::any_of(segmentation.Layers[layer]->GetBufferPointer(),
                                   segmentation.Layers[layer]->GetBufferPointer() +
                                     segmentation.Layers[layer]->GetBufferedRegion().GetNumberOfPixels(),
                                   [s](TPixel v) { return static_cast<unsigned long long>(v) == s->Value; });
    }
    if (!chosen || !drawn)
    {
      continue; // left as it is: not selected, or a layer of empty segments
    }
    for (const dgi::NamedLabel * s : of)
    {
      if (labels.empty() || std::find(labels.begin(), labels.end(), static_cast<TPixel>(s->Value)) != labels.end())
      {
        named.push_back(*s);
        named.back().Layer = static_cast<unsigned int>(runs.size());
      }
    }
    runs.push_back(RunInterpolation<TPixel>(segmentation.Layers[layer], options, labels));
    results[layer] = runs.back()->Dense->GetOutput();
  }
  if (runs.empty())
  {
    throw dgi::InputError(header.Path + ": no segment has voxels to interpolate" +
                          std::string(options.labels.empty() && options.labelNames.empty() ? "" : " among --labels"));
  }
  std::vector<const PipelineOf<TPixel> *> finished;
  for (const auto & run : runs)
  {
    finished.push_back(run.get());
  }
  WriteSurfacesAndReport(
    finished, options, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), &named);
  if (dgi::IsSegmentationFile(options.output))
  {
    dgi::WriteSegmentation<TPixel>(results, segments, segmentation.Other, options.output);
  }
  else
  {
    dgi::WriteImage(results.front().GetPointer(), options.output);
  }
}

/** A DICOM RT structure set: each layer of structures (those that overlap none of the others
 * there) interpolated as one multi-label set of sections on one grid; the dense map holds the
 * later layer where layers overlap. */
void
RunStructureSet(const Options & options)
{
  using Pixel = unsigned short;
  itk::ImageBase<3>::Pointer reference;
  double                     contourSpacing = options.spacing;
  std::string                frame;  // the reference series' frame of reference
  dgi::DicomSeries           series; // and its images, which the structure set out references
  if (!options.reference.empty())
  {
    std::error_code ec;
    if (std::filesystem::is_directory(options.reference, ec))
    {
      // A CT series folder: the series the structure set was drawn on, if the folder has several.
      series = dgi::ReadDicomSeries(options.reference, dgi::ReferencedSeries(options.sections));
      reference = series.Grid;
      frame = series.FrameOfReferenceUID;
    }
    else
    {
      reference = ReferenceGrid(options.reference);
    }
    const auto & spacing = reference->GetSpacing();
    contourSpacing = std::min({ spacing[0], spacing[1], spacing[2] });
  }
  const dgi::StructureSet set = dgi::ReadStructureSet(options.sections, contourSpacing, options.skipInvalidContours);
  const std::string setFrame = set.Source.count("FrameOfReferenceUID") ? set.Source.at("FrameOfReferenceUID") : "";
  if (!frame.empty() && !setFrame.empty() && frame != setFrame)
  {
    throw dgi::InputError("the reference series " + options.reference + " has frame of reference " + frame +
                          ", the structure set " + setFrame + ": they are not in one patient coordinate system");
  }
  for (const auto & note : set.Notes)
  {
    std::cerr << "DiscGuidedInterpolation: note: " << note << std::endl;
  }
  std::vector<std::string> inputs{ options.sections };
  if (!options.reference.empty())
  {
    inputs.push_back(options.reference);
  }
  dgi::CheckOutputPath(options.output, inputs);
  if (!options.rtstructOut.empty() && std::filesystem::exists(options.rtstructOut) &&
      std::filesystem::equivalent(options.rtstructOut, options.sections))
  {
    throw dgi::InputError("--rtstruct-out " + options.rtstructOut + " is the input structure set; choose another name");
  }
  const unsigned int layers = dgi::LayerCount(set.Structures);
  if (!reference && layers > 1)
  {
    // One grid for every layer: the box of all sections.
    reference = GridOfSections(RasterisedSections(set.Sections, contourSpacing), options.spacing);
  }
  const auto                                      start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<PipelineOf<Pixel>>> runs;
  dgi::NamedLabels                                named; // the structures, their layers as the runs' indices
  for (unsigned int layer = 0; layer < layers; ++layer)
  {
    std::vector<Pixel> labels = SelectedLabels(options, set.Structures, layer, options.sections);
    if (labels.empty() && (!options.labels.empty() || !options.labelNames.empty()))
    {
      continue; // --labels selects none of this layer's structures
    }
    for (const dgi::NamedLabel * l : dgi::LabelsOfLayer(set.Structures, layer))
    {
      if (labels.empty() || std::find(labels.begin(), labels.end(), l->Value) != labels.end())
      {
        named.push_back(*l);
        named.back().Layer = static_cast<unsigned int>(runs.size());
      }
    }
    runs.push_back(RunInterpolation<Pixel>(
      nullptr, options, labels, RasterisedSections(dgi::SectionsOfLayer(set, layer), contourSpacing), reference));
  }
  // The layers in one label map: the later layer's label where they overlap (a copy: each
  // run's own map gives its labels' volumes and contours).
  itk::Image<Pixel, 3>::Pointer dense = runs.front()->Dense->GetOutput();
  if (runs.size() > 1)
  {
    const auto * first = runs.front()->Dense->GetOutput();
    dense = itk::Image<Pixel, 3>::New();
    dense->CopyInformation(first);
    dense->SetRegions(first->GetLargestPossibleRegion());
    dense->Allocate();
    std::copy(first->GetBufferPointer(),
              first->GetBufferPointer() + first->GetBufferedRegion().GetNumberOfPixels(),
              dense->GetBufferPointer());
  }
  for (std::size_t r = 1; r < runs.size(); ++r)
  {
    const Pixel *     from = runs[r]->Dense->GetOutput()->GetBufferPointer();
    Pixel *           to = dense->GetBufferPointer();
    const std::size_t n = dense->GetBufferedRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i)
    {
      if (from[i] != 0)
      {
        to[i] = from[i];
      }
    }
  }
  std::vector<const PipelineOf<Pixel> *> finished;
  for (const auto & run : runs)
  {
    finished.push_back(run.get());
  }
  if (!options.rtstructOut.empty())
  {
    WriteInterpolatedStructureSet(finished, named, set, options, series.Images.empty() ? nullptr : &series);
  }
  WriteSurfacesAndReport(
    finished, options, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), &named);
  if (dgi::IsSegmentationFile(options.output))
  {
    // A Slicer segmentation: each ROI a segment with its name and colour, one layer per run.
    std::vector<itk::Image<Pixel, 3>::Pointer> layerMaps;
    for (const auto & run : runs)
    {
      layerMaps.push_back(run->Dense->GetOutput());
    }
    dgi::NamedLabels segments = named;
    for (auto & segment : segments)
    {
      segment.Fields.clear();
      segment.Id = "ROI_" + segment.Id;
    }
    dgi::WriteSegmentation<Pixel>(layerMaps, segments, dgi::NewSegmentationFields(), options.output);
    return;
  }
  dgi::WriteImage(dense.GetPointer(), options.output);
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
    reference = ReferenceGrid(options.reference);
    const auto & spacing = reference->GetSpacing();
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
  if (!options.sections.empty() && dgi::IsDicomFile(options.sections))
  {
    return RunStructureSet(options);
  }
  if (!options.rtstructOut.empty())
  {
    throw dgi::InputError("--rtstruct-out needs an RT structure set as --sections (its patient, study and frame of "
                          "reference)");
  }
  if (!options.labelNames.empty() && !dgi::IsSegmentationFile(options.input))
  {
    throw dgi::InputError(options.labelsError + " (label names need an input that names its labels: an RT "
                                                "structure set or a .seg.nrrd)");
  }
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
    // A layered segmentation: every layer a component of the voxels.
    const double component = static_cast<double>(header.IO->GetComponentSize()) * std::max(1u, header.Components);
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
  if (dgi::IsSegmentationFile(options.input))
  {
    return dgi::DispatchIntegerComponent(
      header.ComponentType,
      [&](auto pixel) { RunSegmentation<decltype(pixel)>(header, options); },
      [&] {
        throw dgi::InputError("segmentation " + header.Path + " has " + dgi::ComponentName(header.ComponentType) +
                              " pixels; Slicer writes segmentations with integer pixels");
      });
  }
  if (header.Components != 1)
  {
    throw dgi::InputError("input " + header.Path + " has " + std::to_string(header.Components) +
                          " components per voxel; a label map has one");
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
