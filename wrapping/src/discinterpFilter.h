// The filter run as the command line runs it, on a label map or on oriented sections, with the GIL
// released (RunFilter), and its results: the output image, the section order and the surfaces
// (FilterResult, SurfaceData), the latter as the Python list of dicts (SurfaceList).
#ifndef discinterpFilter_h
#define discinterpFilter_h

#include "discinterpOptions.h"
#include "discinterpProgress.h"

#include "dgiInterpolationRequest.h"
#include "dgiText.h"
#include "itkDiscGuidedInterpolationImageFilter.h"

#include "itkCommand.h"

#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <map>
#include <vector>

namespace discinterp
{

/** One label's surface: the mesh, its enclosed volume, the volume of its voxels in the output and
 * whether the mesh is closed and consistently oriented. */
struct SurfaceData
{
  long long                                 Label = 0;
  std::vector<std::array<double, 3>>        Points;
  std::vector<std::array<std::uint32_t, 3>> Triangles;
  double                                    Volume = 0.0;
  double                                    VoxelVolume = 0.0;
  bool                                      Closed = false;
};

/** What one filter update gives. */
template <typename TPixel>
struct FilterResult
{
  typename itk::Image<TPixel, 3>::Pointer Image;
  std::vector<SurfaceData>                Surfaces;
  std::vector<long long>                  SectionOrder; // oriented sections: the order they were interpolated in
  std::string                             Warning;      // NothingInterpolatedWarning, or empty
};

/** Oriented sections instead of a label map (the command line's --sections with --reference or
 * --spacing). */
template <typename TPixel>
using SectionInput = dgi::SectionInputs<itk::Image<TPixel, 3>>;

/** Runs the filter as the command line does (Interpolate<TPixel>): on `image`, or on the
 * oriented sections of `sectionInput` when `image` is null. Called with the GIL released. */
template <typename TPixel>
FilterResult<TPixel>
RunFilter(const typename itk::Image<TPixel, 3>::Pointer & image,
          const Options &                                 options,
          const std::vector<TPixel> &                     labels,
          ProgressState &                                 state,
          const SectionInput<TPixel> *                    sectionInput = nullptr)
{
  using ImageType = itk::Image<TPixel, 3>;
  dgi::InterpolationPipeline<ImageType> pipeline(options, labels, image.GetPointer(), sectionInput);
  const auto &                          filter = pipeline.Dense;
  auto                                  observer = itk::CStyleCommand::New();
  observer->SetCallback(&OnProgress);
  observer->SetClientData(&state);
  state.RunProgress = [&pipeline](const itk::ProcessObject * process) { return pipeline.Progress(process); };
  pipeline.AddObserver(itk::ProgressEvent(), observer);
  try
  {
    pipeline.Update();
  }
  catch (const itk::MemoryAllocationError &)
  {
    throw py::value_error(dgi::MemoryLimitMessage(pipeline, options, "copies", "memory_limit_mb"));
  }
  catch (const itk::ProcessAborted &)
  {
    if (!state.Cancelled && !state.Pending)
    {
      throw CancelledError("interpolation aborted");
    }
    return {};
  }
  catch (const itk::ExceptionObject & e)
  {
    throw py::value_error(dgi::OneLine(e.GetDescription()));
  }
  if (state.Cancelled || state.Pending)
  {
    return {};
  }
  FilterResult<TPixel> result;
  result.Image = filter->GetOutput();
  result.Image->DisconnectPipeline();
  result.Warning =
    image ? dgi::NothingInterpolatedWarning(filter.GetPointer(), !options.Slices.empty()) : std::string();
  if (sectionInput)
  {
    const auto & order = filter->GetUsedSectionOrder();
    result.SectionOrder.assign(order.begin(), order.end());
  }
  if (options.Surfaces)
  {
    const auto &                  used = filter->GetUsedLabels();
    const auto &                  surfaces = pipeline.GetSurfaces();
    const auto &                  spacing = result.Image->GetSpacing();
    const double                  voxel = spacing[0] * spacing[1] * spacing[2];
    std::map<TPixel, std::size_t> counts;
    const TPixel *                p = result.Image->GetBufferPointer();
    const std::size_t             n = result.Image->GetBufferedRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i)
    {
      if (p[i] != TPixel{})
      {
        ++counts[p[i]];
      }
    }
    for (std::size_t l = 0; l < used.size() && l < surfaces.size(); ++l)
    {
      SurfaceData s;
      s.Label = static_cast<long long>(used[l]);
      s.Points = surfaces[l].Points;
      s.Triangles = surfaces[l].Triangles;
      s.Volume = surfaces[l].Volume();
      s.VoxelVolume = static_cast<double>(counts[used[l]]) * voxel;
      const auto topology = surfaces[l].ComputeTopology();
      s.Closed = topology.BadEdges == 0 && topology.MisorientedEdges == 0;
      result.Surfaces.push_back(std::move(s));
    }
  }
  return result;
}

/** The surfaces as discinterp returns them: a list of dicts {"label", "vertices" (n x 3 float64),
 * "faces" (m x 3 int64), "volume", "voxel_volume", "closed"}. */
py::list
SurfaceList(const std::vector<SurfaceData> & surfaces);

} // namespace discinterp

#endif
