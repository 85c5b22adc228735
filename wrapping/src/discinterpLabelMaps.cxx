// interpolate() and surface() (discinterpLabelMaps.h): the label map checked and wrapped, integer
// dtypes interpolated in their own pixel type and float ones (integer-valued) as int32
// (Compute, InterpolateInteger).
#include "discinterpLabelMaps.h"

#include "discinterpArrays.h"
#include "discinterpFilter.h"
#include "discinterpOptions.h"
#include "discinterpProgress.h"

#include <utility>
#include <vector>

namespace discinterp
{

namespace
{

/** Interpolates an integer array (GIL held on entry and exit, released while computing).
 * Returns (dense array of dtype `resultDtype`, surfaces). */
template <typename TPixel>
std::pair<py::array, std::vector<SurfaceData>>
InterpolateInteger(const TPixel *              buffer,
                   const py::handle &          keepAlive,
                   const itk::Size<3> &        size,
                   const Geometry &            geometry,
                   const Options &             options,
                   const std::vector<TPixel> & labels,
                   ProgressState &             state,
                   const py::dtype &           resultDtype)
{
  using ImageType = itk::Image<TPixel, 3>;
  py::object           alive = py::reinterpret_borrow<py::object>(keepAlive);
  FilterResult<TPixel> result;
  {
    py::gil_scoped_release release;
    auto                   image = WrapBuffer<TPixel>(buffer, size, geometry);
    result = RunFilter<TPixel>(image, options, labels, state);
  }
  RaiseIfStopped(state);
  if (!result.Warning.empty())
  {
    py::module_::import("warnings")
      .attr("warn")(result.Warning, py::module_::import("builtins").attr("UserWarning"), 2);
  }
  return { ArrayOfImage<ImageType>(result.Image, resultDtype), std::move(result.Surfaces) };
}

/** The common path of interpolate() and surface(). */
std::pair<py::array, std::vector<SurfaceData>>
Compute(const py::handle & labelMap, const Geometry & geometry, Options options, const py::object & progress)
{
  CheckProgress(progress);
  LabelArray in = PrepareArray(labelMap, "label map", true);
  if (in.Voxels() == 0)
  {
    throw py::value_error("The label map has no voxels.");
  }
  ProgressState state;
  state.Callback = progress;
  const std::string dtypeName = py::str(in.Dtype).cast<std::string>();
  if (in.Kind != 'f')
  {
    return DispatchInteger(in.Kind, in.ItemSize, [&](auto tag) {
      using TPixel = decltype(tag);
      const auto labels = LabelsOfType<TPixel>(options.Labels, dtypeName);
      return InterpolateInteger<TPixel>(static_cast<const TPixel *>(in.Array.data()),
                                        in.Array,
                                        in.ITKSize(),
                                        geometry,
                                        options,
                                        labels,
                                        state,
                                        in.Dtype);
    });
  }
  // Float label maps: accepted when every value is an integer (as on the command line), computed
  // as int32 and returned in the input's float dtype.
  py::array_t<double, py::array::c_style | py::array::forcecast> values(in.Array);
  // Held besides the filter's (int32) input: the float64 copy, when one was made.
  options.HeldBytes += values.data() != in.Array.data() ? 8.0 * static_cast<double>(in.Voxels()) : 0.0;
  const std::vector<int> ints = IntegerValues(values.data(), in, "label map", dtypeName, true);
  const auto             labels = LabelsOfType<int>(options.Labels, dtypeName);
  auto                   result = InterpolateInteger<int>(
    ints.data(), py::none(), in.ITKSize(), geometry, options, labels, state, py::dtype::of<int>());
  result.first = py::reinterpret_borrow<py::array>(result.first.attr("astype")(in.Dtype));
  return result;
}

} // namespace

py::array
Interpolate(const py::handle &  labelMap,
            const py::handle &  spacing,
            const py::handle &  origin,
            const py::handle &  direction,
            const std::string & method,
            const py::handle &  axis,
            const py::handle &  labels,
            const py::handle &  slices,
            const py::handle &  threads,
            const py::object &  progress,
            const py::handle &  memoryLimit,
            const std::string & labelSlices)
{
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  Options        options = MakeOptions(method, axis, labels, slices, threads, memoryLimit);
  SetLabelSlices(options, labelSlices);
  return Compute(labelMap, geometry, options, progress).first;
}

py::tuple
Surface(const py::handle &  labelMap,
        const py::handle &  spacing,
        const py::handle &  origin,
        const py::handle &  direction,
        const std::string & method,
        const py::handle &  axis,
        const py::handle &  labels,
        const py::handle &  slices,
        const py::handle &  threads,
        const py::object &  progress,
        const py::handle &  surfaceSpacing,
        bool                regularise,
        const py::handle &  memoryLimit,
        const std::string & labelSlices)
{
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  Options        options = MakeOptions(method, axis, labels, slices, threads, memoryLimit);
  SetLabelSlices(options, labelSlices);
  options.Surfaces = true;
  options.Regularise = regularise;
  options.SurfaceSpacing = SurfaceSpacing(surfaceSpacing);
  auto result = Compute(labelMap, geometry, options, progress);
  return py::make_tuple(SurfaceList(result.second), result.first);
}

} // namespace discinterp
