// discinterp._discinterp: the compiled part of the Python package (pybind11 on numpy).
//
// numpy arrays are indexed [k, j, i] (C order, i fastest), as in ITK's own Python: the ITK
// index (i, j, k) of voxel array[k, j, i]. Spacing and origin are given in ITK order (x, y, z),
// direction is ITK's matrix (column c: the physical direction of index axis c), and `axis` and
// `slices` are ITK index axes and indices, exactly as on the command line.
//
// The computation runs with the GIL released; it is re-acquired only to call the progress
// callback (and to check for Ctrl-C). The checks and messages mirror the command line
// (SlicerModule/DiscGuidedInterpolation.cxx).
#include "dgiImageIO.h"
#include "dgiInterpolationRequest.h"
#include "dgiProcess.h"
#include "dgiSectionIO.h"
#include "itkDiscGuidedInterpolationImageFilter.h"

#include "itkCommand.h"
#include "itkImportImageContainer.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace py = pybind11;

namespace
{

/** Raised as OSError (FileNotFoundError when the file is missing). */
class FileError : public std::runtime_error
{
public:
  FileError(const std::string & message, bool missing)
    : std::runtime_error(message)
    , m_Missing(missing)
  {}
  bool
  Missing() const
  {
    return m_Missing;
  }

private:
  bool m_Missing;
};

/** Raised as discinterp.Cancelled (a RuntimeError). */
class CancelledError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

template <typename T>
std::string
Str(const T & value)
{
  std::ostringstream s;
  s << value;
  return s.str();
}

std::string
Repr(const py::handle & value)
{
  return py::repr(value).cast<std::string>();
}

// ---------------------------------------------------------------------------------------------
// Geometry

struct Geometry
{
  std::array<double, 3>     Spacing{ 1.0, 1.0, 1.0 };
  std::array<double, 3>     Origin{ 0.0, 0.0, 0.0 };
  itk::Matrix<double, 3, 3> Direction;
};

const char * const AxisName[3] = { "x", "y", "z" };

std::array<double, 3>
Triple(const py::handle & value, const char * name)
{
  auto a = py::array_t<double, py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
  {
    throw py::value_error(std::string(name) + " must be 3 numbers in ITK order (x, y, z); got " + Repr(value));
  }
  return { a.at(0), a.at(1), a.at(2) };
}

/** Spacing (positive, finite), origin (finite) and direction (3x3, finite, non-singular);
 * ValueError naming the problem. Orthonormality is the filter's check (its message). */
Geometry
MakeGeometry(const py::handle & spacing, const py::handle & origin, const py::handle & direction)
{
  Geometry g;
  g.Spacing = Triple(spacing, "spacing");
  g.Origin = Triple(origin, "origin");
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (!std::isfinite(g.Spacing[d]) || !(g.Spacing[d] > 0.0))
    {
      throw py::value_error("spacing " + Str(g.Spacing[d]) + " on axis " + std::to_string(d) + " (" + AxisName[d] +
                            "); spacing must be positive and finite");
    }
    if (!std::isfinite(g.Origin[d]))
    {
      throw py::value_error("origin is not finite on axis " + std::to_string(d) + " (" + AxisName[d] + ")");
    }
  }
  g.Direction.SetIdentity();
  if (!direction.is_none())
  {
    auto m = py::array_t<double, py::array::forcecast>::ensure(direction);
    if (!m || m.ndim() != 2 || m.shape(0) != 3 || m.shape(1) != 3)
    {
      std::string shape = m ? Repr(m.attr("shape")) : "not a matrix";
      throw py::value_error("direction must be a 3x3 matrix (ITK's: column c is the direction of index axis c); got " +
                            shape);
    }
    for (unsigned int r = 0; r < 3; ++r)
    {
      for (unsigned int c = 0; c < 3; ++c)
      {
        g.Direction[r][c] = m.at(r, c);
        if (!std::isfinite(g.Direction[r][c]))
        {
          throw py::value_error("direction has a non-finite entry at [" + std::to_string(r) + ", " + std::to_string(c) +
                                "]");
        }
      }
    }
    const double det = vnl_determinant(g.Direction.GetVnlMatrix());
    if (!(std::abs(det) > 1e-12))
    {
      throw py::value_error("direction matrix is singular (determinant " + Str(det) +
                            "); its columns must be independent axis directions");
    }
  }
  return g;
}

template <typename TImage>
void
ApplyGeometry(TImage * image, const Geometry & g)
{
  typename TImage::SpacingType spacing;
  typename TImage::PointType   origin;
  for (unsigned int d = 0; d < 3; ++d)
  {
    spacing[d] = g.Spacing[d];
    origin[d] = g.Origin[d];
  }
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(g.Direction);
}

template <typename TImage>
py::tuple
GeometryTuple(const TImage * image)
{
  const auto &        s = image->GetSpacing();
  const auto &        o = image->GetOrigin();
  const auto &        d = image->GetDirection();
  py::array_t<double> direction({ 3, 3 });
  auto                m = direction.template mutable_unchecked<2>();
  for (py::ssize_t r = 0; r < 3; ++r)
  {
    for (py::ssize_t c = 0; c < 3; ++c)
    {
      m(r, c) = d[r][c];
    }
  }
  return py::make_tuple(py::make_tuple(s[0], s[1], s[2]), py::make_tuple(o[0], o[1], o[2]), direction);
}

// ---------------------------------------------------------------------------------------------
// Arrays

/** A 3-D numpy array ready to be wrapped: C-contiguous, aligned, native byte order (a copy only
 * where the input is not). */
struct LabelArray
{
  py::array                  Array;
  py::dtype                  Dtype; // the input's dtype, native byte order: the result's dtype
  char                       Kind = 0;
  std::size_t                ItemSize = 0;
  std::array<std::size_t, 3> Shape{}; // numpy order: [k, j, i]
  bool                       Copied = false;

  itk::Size<3>
  ITKSize() const
  {
    itk::Size<3> size;
    size[0] = Shape[2];
    size[1] = Shape[1];
    size[2] = Shape[0];
    return size;
  }
  std::size_t
  Voxels() const
  {
    return Shape[0] * Shape[1] * Shape[2];
  }
};

LabelArray
PrepareArray(const py::handle & object, const char * role, bool allowFloat)
{
  py::module_ np = py::module_::import("numpy");
  LabelArray  result;
  py::object  asarray = np.attr("asarray")(object);
  py::array   a = py::reinterpret_borrow<py::array>(asarray);
  if (a.ndim() != 3)
  {
    throw py::type_error(std::string(role) + " must be a 3-D array indexed [k, j, i]; got a " +
                         std::to_string(a.ndim()) + "-D array");
  }
  py::dtype  dtype = a.dtype();
  const char kind = dtype.kind();
  const bool integer = kind == 'i' || kind == 'u' || kind == 'b';
  const bool real = kind == 'f';
  if (!integer && !(real && allowFloat))
  {
    throw py::type_error(std::string(role) + " has dtype " + py::str(dtype).cast<std::string>() +
                         (allowFloat ? "; a label map needs integer (or integer-valued float) values"
                                     : "; an image needs integer, bool or float values"));
  }
  if (real && dtype.itemsize() != 4 && dtype.itemsize() != 8)
  {
    // float16, longdouble: checked and computed as float64.
    a = py::reinterpret_borrow<py::array>(a.attr("astype")("float64"));
    result.Copied = true;
  }
  if (!dtype.attr("isnative").cast<bool>())
  {
    a = py::reinterpret_borrow<py::array>(a.attr("astype")(dtype.attr("newbyteorder")("=")));
    result.Copied = true;
  }
  const bool contiguous = (a.flags() & py::array::c_style) != 0;
  const bool aligned = a.attr("flags").attr("aligned").cast<bool>();
  if (!contiguous || !aligned)
  {
    a = py::reinterpret_borrow<py::array>(np.attr("array")(a, py::arg("order") = "C", py::arg("copy") = true));
    result.Copied = true;
  }
  result.Array = a;
  result.Dtype = a.dtype();
  result.Kind = result.Dtype.kind();
  result.ItemSize = static_cast<std::size_t>(result.Dtype.itemsize());
  for (unsigned int d = 0; d < 3; ++d)
  {
    result.Shape[d] = static_cast<std::size_t>(a.shape(d));
  }
  return result;
}

/** Calls f(T{}) with the C++ pixel type of an integer (or bool) numpy dtype. */
template <typename F>
decltype(auto)
DispatchInteger(char kind, std::size_t size, F && f)
{
  if (kind == 'i')
  {
    switch (size)
    {
      case 1:
        return f(static_cast<signed char>(0));
      case 2:
        return f(static_cast<short>(0));
      case 4:
        return f(static_cast<int>(0));
      case 8:
        return f(static_cast<long long>(0));
    }
  }
  else if (kind == 'u' || kind == 'b')
  {
    switch (size)
    {
      case 1:
        return f(static_cast<unsigned char>(0));
      case 2:
        return f(static_cast<unsigned short>(0));
      case 4:
        return f(static_cast<unsigned int>(0));
      case 8:
        return f(static_cast<unsigned long long>(0));
    }
  }
  throw py::type_error("unsupported integer dtype (kind '" + std::string(1, kind) + "', " + std::to_string(size) +
                       " bytes)");
}

/** An ITK image over a buffer it does not own (the numpy array's, kept alive by the caller). */
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
WrapBuffer(const TPixel * buffer, const itk::Size<3> & size, const Geometry & geometry)
{
  using ImageType = itk::Image<TPixel, 3>;
  auto                           image = ImageType::New();
  typename ImageType::RegionType region;
  region.SetSize(size);
  image->SetRegions(region);
  auto container = ImageType::PixelContainer::New();
  container->SetImportPointer(const_cast<TPixel *>(buffer), region.GetNumberOfPixels(), false);
  image->SetPixelContainer(container);
  ApplyGeometry(image.GetPointer(), geometry);
  return image;
}

/** A numpy array over an ITK image's buffer, which the array keeps alive (no copy). */
template <typename TImage>
py::array
ArrayOfImage(const typename TImage::Pointer & image, const py::dtype & dtype)
{
  using PixelType = typename TImage::PixelType;
  if (static_cast<std::size_t>(dtype.itemsize()) != sizeof(PixelType))
  {
    throw std::logic_error("dtype and pixel type differ in size");
  }
  const auto &             size = image->GetBufferedRegion().GetSize();
  const auto               s = static_cast<py::ssize_t>(sizeof(PixelType));
  std::vector<py::ssize_t> shape{ static_cast<py::ssize_t>(size[2]),
                                  static_cast<py::ssize_t>(size[1]),
                                  static_cast<py::ssize_t>(size[0]) };
  std::vector<py::ssize_t> strides{ shape[1] * shape[2] * s, shape[2] * s, s };
  auto *                   holder = new typename TImage::Pointer(image);
  py::capsule              base(holder, [](void * p) { delete static_cast<typename TImage::Pointer *>(p); });
  return py::array(dtype, shape, strides, image->GetBufferPointer(), base);
}

// ---------------------------------------------------------------------------------------------
// Options

/** The filter's settings as the command line gives them (MemoryLimit: memory_limit_mb, by
 * default 80% of the physical memory; HeldBytes: the copies the package makes besides the
 * filter's input), and the labels to interpolate. */
struct Options : dgi::InterpolationRequest
{
  std::vector<long long> Labels;
};

long long
Integer(const py::handle & value, const std::string & what)
{
  if (py::isinstance<py::bool_>(value) || py::isinstance<py::float_>(value))
  {
    throw py::type_error(what + " must be an integer; got " + Repr(value));
  }
  PyObject * index = PyNumber_Index(value.ptr());
  if (!index)
  {
    PyErr_Clear();
    throw py::type_error(what + " must be an integer; got " + Repr(value));
  }
  const long long v = PyLong_AsLongLong(index);
  Py_DECREF(index);
  if (v == -1 && PyErr_Occurred())
  {
    PyErr_Clear();
    throw py::value_error(what + " " + Repr(value) + " is out of range");
  }
  return v;
}

std::vector<long long>
IntegerList(const py::handle & value, const std::string & name)
{
  std::vector<long long> values;
  if (value.is_none())
  {
    return values;
  }
  if (PyNumber_Check(value.ptr()) && !py::isinstance<py::array>(value))
  {
    values.push_back(Integer(value, name));
    return values;
  }
  if (py::isinstance<py::str>(value) || !py::hasattr(value, "__iter__"))
  {
    throw py::type_error(name + " must be None, an integer or a sequence of integers; got " + Repr(value));
  }
  for (const py::handle item : value)
  {
    values.push_back(Integer(item, name + " entries"));
  }
  if (values.empty())
  {
    throw py::value_error(name + " is empty; give None for the default");
  }
  return values;
}

/** memory_limit_mb as the command line's --memory-limit MB: None or 0 for 80% of the physical
 * memory (no limit when that is unknown), else 1 to 2^40 megabytes. */
unsigned long long
MemoryLimit(const py::handle & value)
{
  const long long mb = value.is_none() ? 0 : Integer(value, "memory_limit_mb");
  if (mb < 0 || mb > (1ll << 40))
  {
    throw py::value_error("memory_limit_mb must be a number of megabytes between 1 and 2^40, or None (or 0) for 80% "
                          "of the physical memory; got " +
                          std::to_string(mb));
  }
  const unsigned long long bytes =
    mb > 0 ? static_cast<unsigned long long>(mb) << 20
           : static_cast<unsigned long long>(0.8 * static_cast<double>(dgi::PhysicalMemoryBytes()));
  return bytes == 0 ? ~0ull : bytes;
}

Options
MakeOptions(const std::string & method,
            const py::handle &  axis,
            const py::handle &  labels,
            const py::handle &  slices,
            const py::handle &  threads,
            const py::handle &  memoryLimit)
{
  Options options;
  options.MemoryLimit = MemoryLimit(memoryLimit);
  if (!dgi::MethodFromName(method, options.Method))
  {
    throw py::value_error("method must be one of " + dgi::MethodNameList() + "; got '" + method + "'");
  }
  if (py::isinstance<py::str>(axis))
  {
    const std::string a = axis.cast<std::string>();
    if (a == "auto")
    {
      options.Axis = -1;
    }
    else if (a == "0" || a == "1" || a == "2")
    {
      options.Axis = a[0] - '0';
    }
    else
    {
      throw py::value_error("axis must be 'auto', 0, 1 or 2 (an ITK index axis); got '" + a + "'");
    }
  }
  else if (axis.is_none())
  {
    options.Axis = -1;
  }
  else
  {
    const long long a = Integer(axis, "axis");
    if (a < 0 || a > 2)
    {
      throw py::value_error("axis must be 'auto', 0, 1 or 2 (an ITK index axis); got " + std::to_string(a));
    }
    options.Axis = static_cast<int>(a);
  }
  options.Labels = IntegerList(labels, "labels");
  options.Slices = IntegerList(slices, "slices");
  if (!options.Slices.empty() && options.Axis < 0)
  {
    throw py::value_error("slices needs axis (0, 1 or 2): slice indices are along one axis");
  }
  if (!threads.is_none())
  {
    const long long t = Integer(threads, "threads");
    if (t < 1 || t > static_cast<long long>(ITK_MAX_THREADS))
    {
      throw py::value_error("threads must be between 1 and " + std::to_string(ITK_MAX_THREADS) + "; got " +
                            std::to_string(t));
    }
    options.Threads = static_cast<int>(t);
  }
  return options;
}

template <typename TPixel>
std::vector<TPixel>
LabelsOfType(const std::vector<long long> & values, const std::string & dtypeName)
{
  std::vector<TPixel> labels;
  for (const long long v : values)
  {
    if (v == 0)
    {
      throw py::value_error("labels: label 0 is the background and cannot be interpolated");
    }
    if (v < static_cast<long long>(std::numeric_limits<TPixel>::lowest()) ||
        static_cast<double>(v) > static_cast<double>(std::numeric_limits<TPixel>::max()))
    {
      throw py::value_error("labels: label " + std::to_string(v) + " cannot occur in this array's dtype (" + dtypeName +
                            ")");
    }
    labels.push_back(static_cast<TPixel>(v));
  }
  return labels;
}

// ---------------------------------------------------------------------------------------------
// Progress, cancel, Ctrl-C

struct ProgressState
{
  py::object                             Callback; // None or a callable(float)
  std::mutex                             Mutex;
  float                                  Last = -1.0f;
  bool                                   Cancelled = false;
  std::unique_ptr<py::error_already_set> Pending; // raised by the callback, or KeyboardInterrupt
};

void
OnProgress(itk::Object * caller, const itk::EventObject &, void * data)
{
  auto *                      state = static_cast<ProgressState *>(data);
  auto *                      process = static_cast<itk::ProcessObject *>(caller);
  std::lock_guard<std::mutex> lock(state->Mutex);
  if (state->Cancelled || state->Pending)
  {
    process->AbortGenerateDataOn();
    return;
  }
  const float            p = process->GetProgress();
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0)
  {
    state->Pending = std::make_unique<py::error_already_set>();
    process->AbortGenerateDataOn();
    return;
  }
  if (state->Callback.is_none() || !(p > state->Last))
  {
    return;
  }
  state->Last = p;
  try
  {
    py::object answer = state->Callback(p);
    if (answer.ptr() == Py_False)
    {
      state->Cancelled = true;
      process->AbortGenerateDataOn();
    }
  }
  catch (py::error_already_set & e)
  {
    state->Pending = std::make_unique<py::error_already_set>(std::move(e));
    process->AbortGenerateDataOn();
  }
}

/** After an update, with the GIL held: raises what the callback raised, or Cancelled. */
void
RaiseIfStopped(ProgressState & state)
{
  if (state.Pending)
  {
    py::error_already_set e = std::move(*state.Pending);
    state.Pending.reset();
    throw e;
  }
  if (state.Cancelled)
  {
    throw CancelledError("interpolation cancelled: the progress callback returned False");
  }
}

// ---------------------------------------------------------------------------------------------
// The filter

struct SurfaceData
{
  long long                                 Label = 0;
  std::vector<std::array<double, 3>>        Points;
  std::vector<std::array<std::uint32_t, 3>> Triangles;
  double                                    Volume = 0.0;
  double                                    VoxelVolume = 0.0;
  bool                                      Closed = false;
};

template <typename TPixel>
struct FilterResult
{
  typename itk::Image<TPixel, 3>::Pointer Image;
  std::vector<SurfaceData>                Surfaces;
  std::vector<long long>                  SectionOrder; // oriented sections: the order they were interpolated in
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
  using Filter = itk::DiscGuidedInterpolationImageFilter<ImageType>;
  auto filter = Filter::New();
  dgi::ConfigureFilter(filter.GetPointer(), options, labels, image.GetPointer(), sectionInput);
  auto observer = itk::CStyleCommand::New();
  observer->SetCallback(&OnProgress);
  observer->SetClientData(&state);
  filter->AddObserver(itk::ProgressEvent(), observer);
  try
  {
    filter->Update();
  }
  catch (const itk::MemoryAllocationError &)
  {
    throw py::value_error(dgi::MemoryLimitMessage(filter.GetPointer(), options, "copies", "memory_limit_mb"));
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
  if (sectionInput)
  {
    const auto & order = filter->GetUsedSectionOrder();
    result.SectionOrder.assign(order.begin(), order.end());
  }
  if (options.Surfaces)
  {
    const auto &                  used = filter->GetUsedLabels();
    const auto &                  surfaces = filter->GetSurfaces();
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

py::list
SurfaceList(const std::vector<SurfaceData> & surfaces)
{
  py::list list;
  for (const auto & s : surfaces)
  {
    py::array_t<double>    vertices({ static_cast<py::ssize_t>(s.Points.size()), py::ssize_t{ 3 } });
    py::array_t<long long> faces({ static_cast<py::ssize_t>(s.Triangles.size()), py::ssize_t{ 3 } });
    auto                   v = vertices.mutable_unchecked<2>();
    auto                   f = faces.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(s.Points.size()); ++i)
    {
      for (py::ssize_t c = 0; c < 3; ++c)
      {
        v(i, c) = s.Points[i][c];
      }
    }
    for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(s.Triangles.size()); ++i)
    {
      for (py::ssize_t c = 0; c < 3; ++c)
      {
        f(i, c) = static_cast<long long>(s.Triangles[i][c]);
      }
    }
    py::dict entry;
    entry["label"] = s.Label;
    entry["vertices"] = vertices;
    entry["faces"] = faces;
    entry["volume"] = s.Volume;
    entry["voxel_volume"] = s.VoxelVolume;
    entry["closed"] = s.Closed;
    list.append(entry);
  }
  return list;
}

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
  return { ArrayOfImage<ImageType>(result.Image, resultDtype), std::move(result.Surfaces) };
}

/** The common path of interpolate() and surface(). */
std::pair<py::array, std::vector<SurfaceData>>
Compute(const py::handle & labelMap, const Geometry & geometry, Options options, const py::object & progress)
{
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
  {
    throw py::type_error("progress must be None or a callable taking a float from 0 to 1; got " + Repr(progress));
  }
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
  std::vector<int>                                               ints(in.Voxels());
  // Held besides the filter's (int32) input: the float64 copy, when one was made.
  options.HeldBytes += values.data() != in.Array.data() ? 8.0 * static_cast<double>(in.Voxels()) : 0.0;
  {
    const double * v = values.data();
    for (std::size_t n = 0; n < ints.size(); ++n)
    {
      if (!std::isfinite(v[n]) || v[n] != std::round(v[n]) ||
          std::abs(v[n]) > static_cast<double>(std::numeric_limits<int>::max()))
      {
        const std::size_t i = n % in.Shape[2], j = (n / in.Shape[2]) % in.Shape[1], k = n / (in.Shape[2] * in.Shape[1]);
        std::ostringstream m;
        m << "label map has " << dtypeName << " pixels with value " << v[n] << " at [" << i << ", " << j << ", " << k
          << "] (array[" << k << ", " << j << ", " << i << "]); a label map needs integer values";
        throw py::value_error(m.str());
      }
      ints[n] = static_cast<int>(v[n]);
    }
  }
  const auto labels = LabelsOfType<int>(options.Labels, dtypeName);
  auto       result = InterpolateInteger<int>(
    ints.data(), py::none(), in.ITKSize(), geometry, options, labels, state, py::dtype::of<int>());
  result.first = py::reinterpret_borrow<py::array>(result.first.attr("astype")(in.Dtype));
  return result;
}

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
            const py::handle &  memoryLimit)
{
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  const Options  options = MakeOptions(method, axis, labels, slices, threads, memoryLimit);
  return Compute(labelMap, geometry, options, progress).first;
}

/** surface_spacing: None (0: the finest spacing) or a positive number of mm. */
double
SurfaceSpacing(const py::handle & surfaceSpacing)
{
  if (surfaceSpacing.is_none())
  {
    return 0.0;
  }
  double h = 0.0;
  try
  {
    h = surfaceSpacing.cast<double>();
  }
  catch (const py::cast_error &)
  {
    throw py::type_error("surface_spacing must be None or a number of mm; got " + Repr(surfaceSpacing));
  }
  if (!(h > 0.0) || !std::isfinite(h))
  {
    throw py::value_error("surface_spacing must be a positive number of mm; got " + Str(h));
  }
  return h;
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
        const py::handle &  memoryLimit)
{
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  Options        options = MakeOptions(method, axis, labels, slices, threads, memoryLimit);
  options.Surfaces = true;
  options.Regularise = regularise;
  options.SurfaceSpacing = SurfaceSpacing(surfaceSpacing);
  auto result = Compute(labelMap, geometry, options, progress);
  return py::make_tuple(SurfaceList(result.second), result.first);
}

// ---------------------------------------------------------------------------------------------
// Oriented sections

/** One oriented section: its pixels (a 3-D array, one axis of size 1) and its geometry. */
struct SectionArray
{
  LabelArray Pixels;
  Geometry   Pose;
};

std::string
DtypeName(const py::dtype & dtype)
{
  return py::str(py::handle(dtype)).cast<std::string>();
}

std::string
SectionName(std::size_t k)
{
  return "section " + std::to_string(k);
}

/** A geometry of a section or a reference, its messages prefixed with `who`. */
Geometry
MakeGeometryOf(const std::string & who,
               const py::handle &  spacing,
               const py::handle &  origin,
               const py::handle &  direction)
{
  try
  {
    return MakeGeometry(spacing, origin, direction);
  }
  catch (const py::value_error & e)
  {
    throw py::value_error(who + ": " + e.what());
  }
}

/** A section given as a dict {"array", "spacing", "origin", "direction"} or a tuple
 * (array, spacing, origin, direction) (missing entries: spacing 1, origin 0, identity). A 2-D
 * array [j, i] is the plane k = 0: numpy shape (1, j, i), no copy. */
SectionArray
MakeSection(const py::handle & object, std::size_t k)
{
  const std::string who = SectionName(k);
  py::object        array, spacing = py::make_tuple(1.0, 1.0, 1.0), origin = py::make_tuple(0.0, 0.0, 0.0),
                    direction = py::none();
  if (py::isinstance<py::dict>(object))
  {
    const py::dict d = py::reinterpret_borrow<py::dict>(object);
    for (const auto & item : d)
    {
      const std::string key = py::str(item.first).cast<std::string>();
      if (key != "array" && key != "spacing" && key != "origin" && key != "direction")
      {
        throw py::type_error(who + " has an unknown key " + Repr(item.first) +
                             "; a section dict has the keys 'array', 'spacing', 'origin', 'direction'");
      }
    }
    if (!d.contains("array"))
    {
      throw py::type_error(who + " has no 'array'; a section dict has the keys 'array', 'spacing', 'origin', "
                                 "'direction'");
    }
    array = d["array"];
    spacing = d.contains("spacing") ? py::object(d["spacing"]) : spacing;
    origin = d.contains("origin") ? py::object(d["origin"]) : origin;
    direction = d.contains("direction") ? py::object(d["direction"]) : direction;
  }
  else if (py::isinstance<py::tuple>(object) || py::isinstance<py::list>(object))
  {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(object);
    if (s.size() < 1 || s.size() > 4)
    {
      throw py::type_error(who + " must be (array, spacing, origin, direction); got a sequence of " +
                           std::to_string(s.size()) + " items");
    }
    array = s[0];
    if (s.size() > 1)
    {
      spacing = s[1];
    }
    if (s.size() > 2)
    {
      origin = s[2];
    }
    if (s.size() > 3)
    {
      direction = s[3];
    }
  }
  else
  {
    throw py::type_error(who + " must be a tuple (array, spacing, origin, direction) or a dict with those keys; got " +
                         std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  }
  py::array a = py::reinterpret_borrow<py::array>(py::module_::import("numpy").attr("asarray")(array));
  if (a.ndim() == 2)
  {
    a = py::reinterpret_borrow<py::array>(a.attr("reshape")(py::make_tuple(1, a.shape(0), a.shape(1))));
  }
  else if (a.ndim() != 3)
  {
    throw py::type_error(who + " must be a 2-D array [j, i] or a 3-D array [k, j, i] with one axis of size 1; got a " +
                         std::to_string(a.ndim()) + "-D array");
  }
  SectionArray section;
  section.Pixels = PrepareArray(a, who.c_str(), true);
  section.Pose = MakeGeometryOf(who, spacing, origin, direction);
  const auto & shape = section.Pixels.Shape;
  if (section.Pixels.Voxels() == 0)
  {
    // The filter's message (it would reject the empty section the same way).
    throw py::value_error("Section " + std::to_string(k) + " has size " + std::to_string(shape[2]) + " x " +
                          std::to_string(shape[1]) + " x " + std::to_string(shape[0]) +
                          "; an oriented section is a plane: one pixel thick along exactly one axis.");
  }
  return section;
}

std::vector<SectionArray>
MakeSections(const py::handle & sections)
{
  if (py::isinstance<py::array>(sections) || py::isinstance<py::str>(sections) || py::isinstance<py::dict>(sections) ||
      !py::hasattr(sections, "__iter__"))
  {
    throw py::type_error("sections must be a sequence of sections, each (array, spacing, origin, direction) or a dict; "
                         "got " +
                         std::string(py::str(py::type::handle_of(sections).attr("__name__"))));
  }
  std::vector<SectionArray> result;
  for (const py::handle item : sections)
  {
    result.push_back(MakeSection(item, result.size()));
  }
  for (std::size_t k = 1; k < result.size(); ++k)
  {
    const LabelArray & a = result[k].Pixels;
    const LabelArray & first = result[0].Pixels;
    if (a.Kind != first.Kind || a.ItemSize != first.ItemSize)
    {
      throw py::type_error("section " + std::to_string(k) + " has dtype " + DtypeName(a.Dtype) + ", the first has " +
                           DtypeName(first.Dtype) + "; give every section the same dtype");
    }
  }
  return result;
}

/** The output grid: `reference` as (shape, spacing, origin, direction) or a dict with those
 * keys, shape in numpy order [k, j, i] (or an array, whose shape is taken), or a spacing. */
struct OutputGrid
{
  itk::ImageBase<3>::Pointer Reference;
  double                     Spacing = 0.0;
};

OutputGrid
MakeOutputGrid(const py::handle & reference, const py::handle & spacing)
{
  if (reference.is_none() == spacing.is_none())
  {
    throw py::value_error("oriented sections need the output grid: give reference (a geometry) or spacing (mm), one "
                          "of them");
  }
  OutputGrid grid;
  if (!spacing.is_none())
  {
    if (py::isinstance<py::bool_>(spacing) || !PyNumber_Check(spacing.ptr()) || py::isinstance<py::array>(spacing))
    {
      throw py::type_error("spacing must be a number of mm (the output's isotropic voxel size); got " + Repr(spacing));
    }
    const double h = spacing.cast<double>();
    if (!(h > 0.0) || !std::isfinite(h))
    {
      throw py::value_error("spacing must be a positive number of mm; got " + Str(h));
    }
    grid.Spacing = h;
    return grid;
  }
  py::object shape, s = py::make_tuple(1.0, 1.0, 1.0), o = py::make_tuple(0.0, 0.0, 0.0), d = py::none();
  if (py::isinstance<py::dict>(reference))
  {
    const py::dict r = py::reinterpret_borrow<py::dict>(reference);
    if (!r.contains("shape"))
    {
      throw py::type_error("reference has no 'shape'; a reference dict has the keys 'shape', 'spacing', 'origin', "
                           "'direction'");
    }
    shape = r["shape"];
    s = r.contains("spacing") ? py::object(r["spacing"]) : s;
    o = r.contains("origin") ? py::object(r["origin"]) : o;
    d = r.contains("direction") ? py::object(r["direction"]) : d;
  }
  else if (py::isinstance<py::tuple>(reference) || py::isinstance<py::list>(reference))
  {
    const py::sequence r = py::reinterpret_borrow<py::sequence>(reference);
    if (r.size() != 4)
    {
      throw py::type_error("reference must be (shape, spacing, origin, direction); got a sequence of " +
                           std::to_string(r.size()) + " items");
    }
    shape = r[0];
    s = r[1];
    o = r[2];
    d = r[3];
  }
  else
  {
    throw py::type_error("reference must be a geometry (shape, spacing, origin, direction) or a dict with those keys; "
                         "got " +
                         std::string(py::str(py::type::handle_of(reference).attr("__name__"))));
  }
  if (py::isinstance<py::array>(shape) && py::reinterpret_borrow<py::array>(shape).ndim() == 3)
  {
    shape = shape.attr("shape"); // an image as read_image returns it: its array's shape
  }
  std::vector<long long> n;
  if (!py::isinstance<py::str>(shape) && py::hasattr(shape, "__iter__"))
  {
    for (const py::handle item : shape)
    {
      n.push_back(Integer(item, "reference shape entries"));
    }
  }
  if (n.size() != 3)
  {
    throw py::value_error("reference shape must be 3 integers in numpy order [k, j, i]; got " + Repr(shape));
  }
  const Geometry g = MakeGeometryOf("reference", s, o, d);
  using GridType = itk::Image<unsigned char, 3>; // geometry only, no pixels (as the command line's)
  auto               image = GridType::New();
  GridType::SizeType size;
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (n[2 - a] < 1)
    {
      throw py::value_error("reference shape must be positive; got " + Repr(shape));
    }
    size[a] = static_cast<itk::SizeValueType>(n[2 - a]);
  }
  image->SetRegions(size);
  ApplyGeometry(image.GetPointer(), g);
  grid.Reference = image.GetPointer();
  return grid;
}

struct SectionsResult
{
  py::array                Array;
  py::tuple                Geometry; // (spacing, origin, direction)
  std::vector<SurfaceData> Surfaces;
  std::vector<long long>   Order;
};

/** Interpolates sections of pixel type TPixel read from `buffers` (one per section, kept alive
 * by the caller); GIL held on entry and exit, released while computing. */
template <typename TPixel>
SectionsResult
InterpolateSectionsOf(const std::vector<const TPixel *> & buffers,
                      const std::vector<SectionArray> &   sections,
                      const OutputGrid &                  grid,
                      const Options &                     options,
                      const std::vector<TPixel> &         labels,
                      ProgressState &                     state,
                      const py::dtype &                   resultDtype)
{
  using ImageType = itk::Image<TPixel, 3>;
  FilterResult<TPixel> result;
  {
    py::gil_scoped_release release;
    SectionInput<TPixel>   input;
    for (std::size_t k = 0; k < sections.size(); ++k)
    {
      input.Sections.push_back(WrapBuffer<TPixel>(buffers[k], sections[k].Pixels.ITKSize(), sections[k].Pose));
    }
    input.Reference = grid.Reference.GetPointer();
    input.Spacing = grid.Spacing;
    result = RunFilter<TPixel>(nullptr, options, labels, state, &input);
  }
  RaiseIfStopped(state);
  SectionsResult out;
  out.Geometry = GeometryTuple(result.Image.GetPointer());
  out.Array = ArrayOfImage<ImageType>(result.Image, resultDtype);
  out.Surfaces = std::move(result.Surfaces);
  out.Order = std::move(result.SectionOrder);
  return out;
}

/** The common path of interpolate_sections() and surface_sections(). */
SectionsResult
ComputeSections(const py::handle & sectionObjects,
                const py::handle & reference,
                const py::handle & spacing,
                const Options &    options,
                const py::object & progress)
{
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
  {
    throw py::type_error("progress must be None or a callable taking a float from 0 to 1; got " + Repr(progress));
  }
  const std::vector<SectionArray> sections = MakeSections(sectionObjects);
  const OutputGrid                grid = MakeOutputGrid(reference, spacing);
  if (sections.empty())
  {
    // The filter's message for fewer than two.
    throw py::value_error("Interpolation needs at least two oriented sections; got 0.");
  }
  ProgressState state;
  state.Callback = progress;
  const LabelArray & first = sections[0].Pixels;
  const std::string  dtypeName = DtypeName(first.Dtype);
  if (first.Kind != 'f')
  {
    return DispatchInteger(first.Kind, first.ItemSize, [&](auto tag) {
      using TPixel = decltype(tag);
      std::vector<const TPixel *> buffers;
      for (const auto & s : sections)
      {
        buffers.push_back(static_cast<const TPixel *>(s.Pixels.Array.data()));
      }
      const auto labels = LabelsOfType<TPixel>(options.Labels, dtypeName);
      return InterpolateSectionsOf<TPixel>(buffers, sections, grid, options, labels, state, first.Dtype);
    });
  }
  // Float sections: accepted when every value is an integer, computed as int32 and returned in
  // the sections' float dtype.
  std::vector<std::vector<int>> ints(sections.size());
  std::vector<const int *>      buffers;
  for (std::size_t s = 0; s < sections.size(); ++s)
  {
    const LabelArray &                                             in = sections[s].Pixels;
    py::array_t<double, py::array::c_style | py::array::forcecast> values(in.Array);
    const double *                                                 v = values.data();
    ints[s].resize(in.Voxels());
    for (std::size_t n = 0; n < ints[s].size(); ++n)
    {
      if (!std::isfinite(v[n]) || v[n] != std::round(v[n]) ||
          std::abs(v[n]) > static_cast<double>(std::numeric_limits<int>::max()))
      {
        const std::size_t i = n % in.Shape[2], j = (n / in.Shape[2]) % in.Shape[1], k = n / (in.Shape[2] * in.Shape[1]);
        std::ostringstream m;
        m << "section " << s << " has " << dtypeName << " pixels with value " << v[n] << " at [" << i << ", " << j
          << ", " << k << "]; a label map needs integer values";
        throw py::value_error(m.str());
      }
      ints[s][n] = static_cast<int>(v[n]);
    }
    buffers.push_back(ints[s].data());
  }

  const auto labels = LabelsOfType<int>(options.Labels, dtypeName);
  auto       result = InterpolateSectionsOf<int>(buffers, sections, grid, options, labels, state, py::dtype::of<int>());
  result.Array = py::reinterpret_borrow<py::array>(result.Array.attr("astype")(first.Dtype));
  return result;
}

py::list
OrderList(const std::vector<long long> & order)
{
  py::list list;
  for (const long long k : order)
  {
    list.append(k);
  }
  return list;
}

py::tuple
InterpolateSections(const py::handle &  sections,
                    const py::handle &  reference,
                    const py::handle &  spacing,
                    const std::string & method,
                    const py::handle &  labels,
                    const py::handle &  threads,
                    const py::object &  progress,
                    const py::handle &  memoryLimit)
{
  const Options options = MakeOptions(method, py::none(), labels, py::none(), threads, memoryLimit);
  auto          result = ComputeSections(sections, reference, spacing, options, progress);
  return py::make_tuple(result.Array, result.Geometry, OrderList(result.Order));
}

py::tuple
SurfaceSections(const py::handle &  sections,
                const py::handle &  reference,
                const py::handle &  spacing,
                const std::string & method,
                const py::handle &  labels,
                const py::handle &  threads,
                const py::object &  progress,
                const py::handle &  surfaceSpacing,
                bool                regularise,
                const py::handle &  memoryLimit)
{
  Options options = MakeOptions(method, py::none(), labels, py::none(), threads, memoryLimit);
  options.Surfaces = true;
  options.Regularise = regularise;
  options.SurfaceSpacing = SurfaceSpacing(surfaceSpacing);
  auto result = ComputeSections(sections, reference, spacing, options, progress);
  return py::make_tuple(SurfaceList(result.Surfaces), result.Array, result.Geometry, OrderList(result.Order));
}

// ---------------------------------------------------------------------------------------------
// Files

/** dgi::ReadLabelMapHeader and dgi::ReadImage swap std::cout's and std::cerr's buffers while
 * they run (CaptureConsole): one reader at a time, or two Python threads would restore each
 * other's buffers. */
std::mutex &
ConsoleMutex()
{
  static std::mutex mutex;
  return mutex;
}

std::string
PathString(const py::handle & path)
{
  py::object os = py::module_::import("os");
  py::object p;
  try
  {
    p = os.attr("fspath")(path);
  }
  catch (py::error_already_set &)
  {
    throw py::type_error("path must be a str or os.PathLike; got " + Repr(path));
  }
  if (!py::isinstance<py::str>(p))
  {
    throw py::type_error("path must be a str or os.PathLike; got " + Repr(path));
  }
  return p.cast<std::string>();
}

py::tuple
ReadImage(const py::handle & pathObject)
{
  const std::string path = PathString(pathObject);
  using C = itk::IOComponentEnum;
  dgi::ImageHeader header;
  {
    py::gil_scoped_release      release;
    std::lock_guard<std::mutex> lock(ConsoleMutex());
    try
    {
      header = dgi::ReadLabelMapHeader(path);
    }
    catch (const dgi::InputError & e)
    {
      std::error_code ec;
      throw FileError(dgi::OneLine(e.what()), !std::filesystem::exists(path, ec));
    }
  }
  auto read = [&](auto tag) -> py::tuple {
    using TPixel = decltype(tag);
    using ImageType = itk::Image<TPixel, 3>;
    typename ImageType::Pointer image;
    {
      py::gil_scoped_release      release;
      std::lock_guard<std::mutex> lock(ConsoleMutex());
      try
      {
        image = dgi::ReadImage<ImageType>(header);
      }
      catch (const dgi::InputError & e)
      {
        throw FileError(dgi::OneLine(e.what()), false);
      }
    }
    py::tuple geometry = GeometryTuple(image.GetPointer());
    return py::make_tuple(
      ArrayOfImage<ImageType>(image, py::dtype::of<TPixel>()), geometry[0], geometry[1], geometry[2]);
  };
  return dgi::DispatchIntegerComponent(header.ComponentType, read, [&]() -> py::tuple {
    if (header.ComponentType == C::FLOAT)
    {
      return read(0.0f);
    }
    if (header.ComponentType == C::DOUBLE)
    {
      return read(0.0);
    }
    throw FileError("input " + path + " has unsupported pixel type " + dgi::ComponentName(header.ComponentType), false);
  });
}

/** The oriented sections of a section list, a tracked sequence or a contour file, through the
 * command line's readers (dgi::ReadSections): a list of (array, spacing, origin, direction),
 * each array 3-D with one axis of size 1. */
py::list
ReadSectionsFile(const py::handle & pathObject, const py::handle & contourSpacing)
{
  const std::string path = PathString(pathObject);
  double            h = 0.0;
  const bool        contours = dgi::IsContourFile(path);
  if (!contourSpacing.is_none())
  {
    if (py::isinstance<py::bool_>(contourSpacing) || !PyNumber_Check(contourSpacing.ptr()))
    {
      throw py::type_error("contour_spacing must be None or a number of mm; got " + Repr(contourSpacing));
    }
    h = contourSpacing.cast<double>();
    if (!(h > 0.0) || !std::isfinite(h))
    {
      throw py::value_error("contour_spacing must be a positive number of mm; got " + Str(h));
    }
  }
  else if (contours)
  {
    throw py::value_error("contour_spacing is needed for the contours of " + path +
                          ": the pixel size (mm) at which they are rasterised (the command line takes the output's "
                          "finest spacing)");
  }
  auto fail = [&](const dgi::InputError & e) {
    std::error_code ec;
    throw FileError(dgi::OneLine(e.what()), !std::filesystem::exists(path, ec));
  };
  itk::IOComponentEnum type = itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  {
    py::gil_scoped_release      release;
    std::lock_guard<std::mutex> lock(ConsoleMutex());
    try
    {
      type = dgi::SectionComponentType(path);
    }
    catch (const dgi::InputError & e)
    {
      fail(e);
    }
  }
  auto read = [&](auto tag) -> py::list {
    using TPixel = decltype(tag);
    using ImageType = itk::Image<TPixel, 3>;
    std::vector<typename ImageType::Pointer> sections;
    {
      py::gil_scoped_release      release;
      std::lock_guard<std::mutex> lock(ConsoleMutex());
      std::vector<std::string>    names;
      try
      {
        sections = dgi::ReadSections<ImageType>(path, names, h);
      }
      catch (const dgi::InputError & e)
      {
        fail(e);
      }
      catch (const itk::ExceptionObject & e)
      {
        throw FileError(dgi::OneLine(e.GetDescription()), false);
      }
    }
    py::list list;
    for (const auto & section : sections)
    {
      py::tuple geometry = GeometryTuple(section.GetPointer());
      list.append(py::make_tuple(
        ArrayOfImage<ImageType>(section, py::dtype::of<TPixel>()), geometry[0], geometry[1], geometry[2]));
    }
    return list;
  };
  // Sections are integer label images (SectionComponentType refuses others).
  return dgi::DispatchIntegerComponent(type, read, [&] { return read(static_cast<long long>(0)); });
}

void
WriteImage(const py::handle & pathObject,
           const py::handle & array,
           const py::handle & spacing,
           const py::handle & origin,
           const py::handle & direction)
{
  const std::string path = PathString(pathObject);
  LabelArray        in = PrepareArray(array, "image", true);
  if (in.Voxels() == 0)
  {
    throw py::value_error("image has no voxels (a size of 0 on an axis)");
  }
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  auto           write = [&](auto tag) {
    using TPixel = decltype(tag);
    const auto *           buffer = static_cast<const TPixel *>(in.Array.data());
    py::gil_scoped_release release;
    try
    {
      dgi::CheckOutputPath(path, {});
      auto image = WrapBuffer<TPixel>(buffer, in.ITKSize(), geometry);
      dgi::WriteImage(image.GetPointer(), path);
    }
    catch (const dgi::InputError & e)
    {
      throw FileError(dgi::OneLine(e.what()), false);
    }
  };
  if (in.Kind == 'f')
  {
    if (in.ItemSize == 4)
    {
      write(0.0f);
    }
    else
    {
      write(0.0);
    }
    return;
  }
  DispatchInteger(in.Kind, in.ItemSize, [&](auto tag) { write(tag); });
}

} // namespace

PYBIND11_MODULE(_discinterp, m)
{
  m.doc() = "Compiled part of discinterp (see the package docstring).";

  static py::exception<CancelledError> cancelled(m, "Cancelled", PyExc_RuntimeError);
  cancelled.doc() = "Raised when the progress callback returns False (the filter is aborted).";
  py::register_exception_translator([](std::exception_ptr p) {
    try
    {
      if (p)
      {
        std::rethrow_exception(p);
      }
    }
    catch (const FileError & e)
    {
      PyErr_SetString(e.Missing() ? PyExc_FileNotFoundError : PyExc_OSError, e.what());
    }
    catch (const CancelledError & e)
    {
      cancelled(e.what());
    }
  });

  const py::object identity = py::none();
  m.def("interpolate",
        &Interpolate,
        py::arg("label_map"),
        py::pos_only(),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity,
        py::arg("method") = "disc-aligned",
        py::arg("axis") = "auto",
        py::arg("labels") = py::none(),
        py::arg("slices") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("memory_limit_mb") = py::none());
  m.def("surface",
        &Surface,
        py::arg("label_map"),
        py::pos_only(),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity,
        py::arg("method") = "disc-aligned",
        py::arg("axis") = "auto",
        py::arg("labels") = py::none(),
        py::arg("slices") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("surface_spacing") = py::none(),
        py::arg("regularise") = true,
        py::arg("memory_limit_mb") = py::none());
  m.def("interpolate_sections",
        &InterpolateSections,
        py::arg("sections"),
        py::pos_only(),
        py::arg("reference") = py::none(),
        py::arg("spacing") = py::none(),
        py::arg("method") = "disc-aligned",
        py::arg("labels") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("memory_limit_mb") = py::none());
  m.def("surface_sections",
        &SurfaceSections,
        py::arg("sections"),
        py::pos_only(),
        py::arg("reference") = py::none(),
        py::arg("spacing") = py::none(),
        py::arg("method") = "disc-aligned",
        py::arg("labels") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("surface_spacing") = py::none(),
        py::arg("regularise") = true,
        py::arg("memory_limit_mb") = py::none());
  m.def("read_image", &ReadImage, py::arg("path"));
  m.def("read_sections", &ReadSectionsFile, py::arg("path"), py::arg("contour_spacing") = py::none());
  m.def("write_image",
        &WriteImage,
        py::arg("path"),
        py::arg("array"),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity);
  m.attr("ITK_MAX_THREADS") = ITK_MAX_THREADS;
}
