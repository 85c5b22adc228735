// One set-up of the interpolation filter for the command line and the Python module: the
// methods by their names, the settings both expose, the inputs (a label map, or oriented
// sections with their output grid), and the refusal of a run above its memory limit worded
// from the filter's estimate (byte counts written as the filter writes them).
#ifndef dgiInterpolationRequest_h
#define dgiInterpolationRequest_h

#include "dgiInputError.h"
#include "dgiText.h"

#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>
#include <vector>

namespace dgi
{

using MethodEnum = itk::DiscGuidedInterpolationImageFilterEnums::Method;

/** The methods by the names users type, in the order the help lists them. */
const std::vector<std::pair<std::string, MethodEnum>> &
MethodNames();

/** "shape, centroid, disc-1999, disc, disc-aligned": the names for messages. */
std::string
MethodNameList();

/** The method of a name of MethodNames; false if there is none. */
bool
MethodFromName(const std::string & name, MethodEnum & method);

/** The name of a method ("disc-aligned"). */
std::string
MethodName(MethodEnum method);

using LabelSlicesEnum = itk::DiscGuidedInterpolationImageFilterEnums::LabelSlices;

/** The label-slice rules by the names users type ("auto", "shared", "per-label"). */
const std::vector<std::pair<std::string, LabelSlicesEnum>> &
LabelSlicesNames();

/** "auto, shared, per-label": the names for messages. */
std::string
LabelSlicesNameList();

/** The rule of a name of LabelSlicesNames; false if there is none. */
bool
LabelSlicesFromName(const std::string & name, LabelSlicesEnum & rule);

/** The name of a rule ("per-label"). */
std::string
LabelSlicesName(LabelSlicesEnum rule);

/** A warning where a label map's update interpolated nothing: every slice from the first to the
 * last annotated one along the used axis is annotated, so the output is the input (a dense map,
 * or an axis given wrongly: numpy's axis 0 is ITK's axis 2). Empty where something was
 * interpolated, or where the slices were listed (`listed`: adjacent slices given on purpose). */
template <typename TFilter>
std::string
NothingInterpolatedWarning(const TFilter * filter, bool listed)
{
  const auto & slices = filter->GetUsedSlices();
  if (listed || filter->GetUsedSectionLayout() != TFilter::SectionLayoutEnum::SlicesAlongOneAxis || slices.size() < 2 ||
      slices.back() - slices.front() + 1 != static_cast<itk::IndexValueType>(slices.size()))
  {
    return {};
  }
  return "every slice from " + std::to_string(slices.front()) + " to " + std::to_string(slices.back()) +
         " along axis " + std::to_string(filter->GetUsedSliceAxis()) +
         " is annotated, so nothing was interpolated and the output is the input (is the axis right? ITK's axis 0 is "
         "the fastest index, numpy's axis 2)";
}

/** The settings the command line and the Python module both give the filter. */
struct InterpolationRequest
{
  MethodEnum             Method = MethodEnum::DiscGuidedAligned;
  LabelSlicesEnum        LabelSlices = LabelSlicesEnum::Auto;
  int                    Axis = -1; // -1: detect it
  std::vector<long long> Slices;    // empty: detect them
  int                    Threads = 0;
  bool                   KeepIntermediates = false;
  bool                   Surfaces = false;
  double                 SurfaceSpacing = 0.0;
  bool                   Regularise = true;
  unsigned long long     MemoryLimit = 0; // bytes; 0: none
  double                 HeldBytes = 0.0; // what the caller holds besides the filter's inputs
};

/** Oriented sections instead of a label map: single-slice images in sweep order, and the output
 * grid as a reference image's geometry or a spacing. */
template <typename TImage>
struct SectionInputs
{
  std::vector<typename TImage::Pointer> Sections;
  itk::ImageBase<3>::ConstPointer       Reference;
  double                                Spacing = 0.0;
};

/** The budget of the filters: the limit less what the caller holds (0, no limit, without one). */
inline itk::SizeValueType
MemoryBudgetOf(const InterpolationRequest & request)
{
  if (request.MemoryLimit == 0)
  {
    return 0;
  }
  return static_cast<itk::SizeValueType>(std::max(1.0, static_cast<double>(request.MemoryLimit) - request.HeldBytes));
}

/** Gives the interpolation filter the request's settings, the labels and the inputs: `image`,
 * or (image null) the oriented sections. It keeps its distance function where surfaces follow. */
template <typename TFilter>
void
ConfigureFilter(TFilter *                                               filter,
                const InterpolationRequest &                            request,
                const std::vector<typename TFilter::LabelType> &        labels,
                const typename TFilter::LabelImageType *                image,
                const SectionInputs<typename TFilter::LabelImageType> * sections = nullptr)
{
  filter->SetMethod(request.Method);
  filter->SetSliceAxis(request.Axis);
  filter->SetLabelSlices(request.LabelSlices);
  filter->SetLabels(labels);
  filter->SetAnnotatedSlices(typename TFilter::SliceListType(request.Slices.begin(), request.Slices.end()));
  if (request.Threads > 0)
  {
    filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(request.Threads));
  }
  filter->SetKeepIntermediates(request.KeepIntermediates);
  filter->SetKeepDistanceFunction(request.Surfaces);
  if (image)
  {
    filter->SetInput(image);
  }
  if (sections)
  {
    for (const auto & section : sections->Sections)
    {
      filter->AddSection(section);
    }
    filter->SetReferenceImage(sections->Reference);
    filter->SetOutputSpacing(sections->Spacing);
  }
  filter->SetMemoryBudget(MemoryBudgetOf(request));
}

/** The surface filter's settings of a request. */
template <typename TFilter>
void
ConfigureSurfaceFilter(TFilter * filter, const InterpolationRequest & request)
{
  filter->SetSurfaceSpacing(request.SurfaceSpacing);
  dgi::MarchingTetrahedraParameters surfaceParameters;
  surfaceParameters.Regularise = request.Regularise;
  filter->SetSurfaceParameters(surfaceParameters);
  if (request.Threads > 0)
  {
    filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(request.Threads));
  }
  filter->SetMemoryBudget(MemoryBudgetOf(request));
}

/** The filters a request runs, configured and connected: the interpolation, and the surfaces
 * where the request asks for them. */
template <typename TImage>
class InterpolationPipeline
{
public:
  using DenseFilter = itk::DiscGuidedInterpolationImageFilter<TImage>;
  using SurfaceFilter = itk::DiscGuidedInterpolationSurfaceFilter<TImage>;

  InterpolationPipeline(const InterpolationRequest &                    request,
                        const std::vector<typename TImage::PixelType> & labels,
                        const TImage *                                  image,
                        const SectionInputs<TImage> *                   sections = nullptr)
  {
    ConfigureFilter(Dense.GetPointer(), request, labels, image, sections);
    if (request.Surfaces)
    {
      Surfaces = SurfaceFilter::New();
      ConfigureSurfaceFilter(Surfaces.GetPointer(), request);
      Surfaces->SetInput(Dense->GetOutput());
      Surfaces->SetDistance(Dense->GetDistanceOutput());
    }
  }

  /** Adds `command` as an observer of `event` to both filters. */
  void
  AddObserver(const itk::EventObject & event, itk::Command * command)
  {
    Dense->AddObserver(event, command);
    if (Surfaces)
    {
      Surfaces->AddObserver(event, command);
    }
  }

  /** The progress of the whole run at a progress event of `filter`: the interpolation takes
   * 0 to 0.7 where surfaces follow, the surfaces the rest. */
  float
  Progress(const itk::ProcessObject * filter) const
  {
    if (!Surfaces)
    {
      return filter->GetProgress();
    }
    return filter == Dense.GetPointer() ? 0.7f * filter->GetProgress() : 0.7f + 0.3f * filter->GetProgress();
  }

  /** The last filter of the run: its EndEvent ends the run. */
  const itk::ProcessObject *
  Last() const
  {
    return Surfaces ? static_cast<const itk::ProcessObject *>(Surfaces.GetPointer()) : Dense.GetPointer();
  }

  /** Runs the interpolation, then the surfaces (timed). */
  void
  Update()
  {
    Dense->Update();
    if (Surfaces)
    {
      const auto start = std::chrono::steady_clock::now();
      Surfaces->Update();
      m_SurfaceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  }

  double
  SurfaceSeconds() const
  {
    return m_SurfaceSeconds;
  }

  /** The largest memory estimate of the run in bytes, and that estimate. */
  double
  EstimatedMemory() const
  {
    return static_cast<double>(
      std::max<itk::SizeValueType>(Dense->GetEstimatedMemory(), Surfaces ? Surfaces->GetEstimatedMemory() : 0));
  }
  const itk::DiscGuidedInterpolationMemoryEstimate &
  LargestEstimate() const
  {
    return Surfaces && Surfaces->GetMemoryEstimate().Bytes > Dense->GetMemoryEstimate().Bytes
             ? Surfaces->GetMemoryEstimate()
             : Dense->GetMemoryEstimate();
  }

  /** The surfaces of the run (none without them), in the order of the used labels. */
  const std::vector<dgi::TriangleMesh> &
  GetSurfaces() const
  {
    static const std::vector<dgi::TriangleMesh> none;
    return Surfaces ? Surfaces->GetSurfaces() : none;
  }

  typename DenseFilter::Pointer   Dense = DenseFilter::New();
  typename SurfaceFilter::Pointer Surfaces;

private:
  double m_SurfaceSeconds = 0.0;
};

/** "this run needs about 1.2 GB (inputs 10 MB, ..., 10% for the allocator, HELDNAME 20 MB),
 * above the memory limit of 1.0 GB (OPTION)": the refusal of a run, worded from the filters'
 * estimate and what the caller holds. */
std::string
MemoryLimitMessage(double                           bytes,
                   const std::vector<std::string> & parts,
                   double                           heldBytes,
                   const std::string &              heldName,
                   unsigned long long               limit,
                   const std::string &              option);

template <typename TImage>
std::string
MemoryLimitMessage(const InterpolationPipeline<TImage> & pipeline,
                   const InterpolationRequest &          request,
                   const std::string &                   heldName,
                   const std::string &                   option)
{
  std::vector<std::string> parts;
  for (const auto & part : pipeline.LargestEstimate().Parts)
  {
    parts.push_back(part.What + " " + itk::interpolation_detail::FormatBytes(part.Bytes));
  }
  return MemoryLimitMessage(
    pipeline.EstimatedMemory(), parts, request.HeldBytes, heldName, request.MemoryLimit, option);
}

/** The labels to interpolate as pixels of TPixel. InputError where a label is 0 (the background)
 * or one that TPixel cannot hold, named by `option` (the command line's "--labels", Python's
 * "labels") and `pixelType` (such as "this image's pixel type"). */
template <typename TPixel>
std::vector<TPixel>
LabelsOfType(const std::vector<LabelValue> & values, const std::string & option, const std::string & pixelType)
{
  std::vector<TPixel> labels;
  using Limits = std::numeric_limits<TPixel>;
  for (const LabelValue & v : values)
  {
    if (v.Magnitude == 0)
    {
      throw InputError(option + ": label 0 is the background and cannot be interpolated");
    }
    // The largest magnitude TPixel holds on each side (for negatives: -(lowest + 1) + 1).
    const unsigned long long most =
      v.Negative
        ? (Limits::is_signed ? static_cast<unsigned long long>(-(static_cast<long long>(Limits::lowest()) + 1)) + 1ull
                             : 0ull)
        : static_cast<unsigned long long>(Limits::max());
    if (v.Magnitude > most)
    {
      throw InputError(option + ": label " + v.ToString() + " cannot occur in " + pixelType);
    }
    labels.push_back(v.Negative ? static_cast<TPixel>(-static_cast<long long>(v.Magnitude - 1) - 1)
                                : static_cast<TPixel>(v.Magnitude));
  }
  return labels;
}

} // namespace dgi

#endif
