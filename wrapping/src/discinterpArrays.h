// numpy arrays and geometry on the C++ side, the base every other file of the module includes:
// how a value is written into a message (Str, Repr); the geometry of an image (Geometry,
// MakeGeometry: spacing and origin in ITK order (x, y, z), direction ITK's matrix) and its
// transfer to and from ITK images; a 3-D numpy array indexed [k, j, i] (C order, i fastest: ITK
// index (i, j, k)) made ready to wrap (LabelArray, PrepareArray); the C++ pixel type of an
// integer dtype (DispatchInteger); an ITK image over a numpy buffer and a numpy array over an ITK
// image, neither copying (WrapBuffer, ArrayOfImage); and the check of float label values
// (IntegerValues).
#ifndef discinterpArrays_h
#define discinterpArrays_h

#include "itkImage.h"
#include "itkImportImageContainer.h"
#include "itkMatrix.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;

namespace discinterp
{

/** `value` as operator<< writes it (a number in a message). */
template <typename T>
std::string
Str(const T & value)
{
  std::ostringstream s;
  s << value;
  return s.str();
}

/** Python's repr() of `value`. */
std::string
Repr(const py::handle & value);

/** An image's geometry in ITK order (x, y, z); Direction: column c is index axis c. */
struct Geometry
{
  std::array<double, 3>     Spacing{ 1.0, 1.0, 1.0 };
  std::array<double, 3>     Origin{ 0.0, 0.0, 0.0 };
  itk::Matrix<double, 3, 3> Direction;
};

/** Spacing (positive, finite), origin (finite) and direction (3x3, finite, non-singular);
 * ValueError naming the problem. Orthonormality is the filter's check (its message). */
Geometry
MakeGeometry(const py::handle & spacing, const py::handle & origin, const py::handle & direction);

/** Sets `image`'s spacing, origin and direction to `g`. */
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

/** `image`'s (spacing, origin, direction) as Python returns them: two 3-tuples and a 3x3 array. */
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

/** `object` as a 3-D numpy array (numpy.asarray) ready to wrap; TypeError naming `role` unless
 * it is 3-D with an integer or bool dtype (or float, where `allowFloat`). */
LabelArray
PrepareArray(const py::handle & object, const char * role, bool allowFloat);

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

/** The values `v` (the array `in` as float64) of a float label map or section as int, where every
 * value is an integer in int's range (as on the command line); else ValueError naming `who`, the
 * dtype and the first other pixel's ITK index (and, where `numpyIndex`, its numpy index). */
std::vector<int>
IntegerValues(const double *      v,
              const LabelArray &  in,
              const std::string & who,
              const std::string & dtypeName,
              bool                numpyIndex);

} // namespace discinterp

#endif
