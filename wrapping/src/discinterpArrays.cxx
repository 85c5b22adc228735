// The non-template part of discinterpArrays.h: Repr, the geometry's checks (MakeGeometry), the
// preparation of a numpy array (PrepareArray) and the check of float label values
// (IntegerValues).
#include "discinterpArrays.h"

#include <cmath>
#include <limits>

namespace discinterp
{

namespace
{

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

} // namespace

std::string
Repr(const py::handle & value)
{
  return py::repr(value).cast<std::string>();
}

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
    // write_image's image may hold any integer, bool or float values; a label map integers,
    // or floats whose values are integers.
    const bool image = std::string(role) == "image";
    throw py::type_error(std::string(role) + " has dtype " + py::str(dtype).cast<std::string>() +
                         (image        ? "; an image needs integer, bool or float values"
                          : allowFloat ? "; a label map needs integer (or integer-valued float) values"
                                       : "; a label map needs integer values"));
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

std::vector<int>
IntegerValues(const double *      v,
              const LabelArray &  in,
              const std::string & who,
              const std::string & dtypeName,
              bool                numpyIndex)
{
  std::vector<int> ints(in.Voxels());
  for (std::size_t n = 0; n < ints.size(); ++n)
  {
    const bool integral = std::isfinite(v[n]) && v[n] == std::round(v[n]);
    if (!integral || std::abs(v[n]) > static_cast<double>(std::numeric_limits<int>::max()))
    {
      const std::size_t  i = n % in.Shape[2], j = (n / in.Shape[2]) % in.Shape[1], k = n / (in.Shape[2] * in.Shape[1]);
      std::ostringstream m;
      m << who << " has " << dtypeName << " pixels with value " << v[n] << " at [" << i << ", " << j << ", " << k
        << "]";
      if (numpyIndex)
      {
        m << " (array[" << k << ", " << j << ", " << i << "])";
      }
      if (integral)
      {
        m << ", an integer outside the range of 32-bit integers (-2147483648 to 2147483647), as which float label "
             "maps are interpolated: give the map an integer dtype (e.g. array.astype(numpy.int64))";
      }
      else
      {
        m << "; a label map needs integer values";
      }
      throw py::value_error(m.str());
    }
    ints[n] = static_cast<int>(v[n]);
  }
  return ints;
}

} // namespace discinterp
