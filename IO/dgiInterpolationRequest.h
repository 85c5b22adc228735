// One set-up of the interpolation filter for the command line and the Python module: the
// methods by their names, the settings both expose, the inputs (a label map, or oriented
// sections with their output grid), and the refusal of a run above its memory limit worded
// from the filter's estimate (byte counts written as the filter writes them).
#ifndef dgiInterpolationRequest_h
#define dgiInterpolationRequest_h

#include "dgiText.h"

#include "itkDiscGuidedInterpolationImageFilter.h"

#include <algorithm>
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

/** The settings the command line and the Python module both give the filter. */
struct InterpolationRequest
{
  MethodEnum             Method = MethodEnum::DiscGuidedAligned;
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

/** Gives `filter` the request's settings, the labels and the inputs: `image`, or (image null)
 * the oriented sections. The memory budget is the limit less what the caller holds. */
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
  filter->SetLabels(labels);
  filter->SetAnnotatedSlices(typename TFilter::SliceListType(request.Slices.begin(), request.Slices.end()));
  if (request.Threads > 0)
  {
    filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(request.Threads));
  }
  filter->SetKeepIntermediates(request.KeepIntermediates);
  filter->SetComputeSurfaces(request.Surfaces);
  filter->SetSurfaceSpacing(request.SurfaceSpacing);
  itk::MarchingTetrahedraParameters surfaceParameters;
  surfaceParameters.Regularise = request.Regularise;
  filter->SetSurfaceParameters(surfaceParameters);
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
  if (request.MemoryLimit > 0)
  {
    filter->SetMemoryBudget(
      static_cast<itk::SizeValueType>(std::max(1.0, static_cast<double>(request.MemoryLimit) - request.HeldBytes)));
  }
}

/** "this run needs about 1.2 GB (inputs 10 MB, ..., 10% for the allocator, HELDNAME 20 MB),
 * above the memory limit of 1.0 GB (OPTION)": the refusal of a run, worded from the filter's
 * estimate and what the caller holds. */
std::string
MemoryLimitMessage(double                           bytes,
                   const std::vector<std::string> & parts,
                   double                           heldBytes,
                   const std::string &              heldName,
                   unsigned long long               limit,
                   const std::string &              option);

template <typename TFilter>
std::string
MemoryLimitMessage(const TFilter *              filter,
                   const InterpolationRequest & request,
                   const std::string &          heldName,
                   const std::string &          option)
{
  const auto &             estimate = filter->GetMemoryEstimate();
  std::vector<std::string> parts;
  for (const auto & part : estimate.Parts)
  {
    parts.push_back(part.What + " " + itk::interpolation_detail::FormatBytes(part.Bytes));
  }
  return MemoryLimitMessage(
    static_cast<double>(filter->GetEstimatedMemory()), parts, request.HeldBytes, heldName, request.MemoryLimit, option);
}

} // namespace dgi

#endif
