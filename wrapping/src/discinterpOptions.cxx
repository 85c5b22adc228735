// The non-template part of discinterpOptions.h: the parsing of integer arguments and lists
// (Integer, Label, List), memory_limit_mb (MemoryLimit), MakeOptions and SurfaceSpacing.
#include "discinterpOptions.h"

#include "dgiProcess.h"

#include <cmath>

namespace discinterp
{

namespace
{

/** None (an empty list), one value or a sequence of values, each read by parse(item, what);
 * TypeError or ValueError naming `name`. */
template <typename TParse>
auto
List(const py::handle & value, const std::string & name, TParse && parse)
{
  std::vector<decltype(parse(value, name))> values;
  if (value.is_none())
  {
    return values;
  }
  if (PyNumber_Check(value.ptr()) && !py::isinstance<py::array>(value))
  {
    values.push_back(parse(value, name));
    return values;
  }
  if (py::isinstance<py::str>(value) || !py::hasattr(value, "__iter__"))
  {
    throw py::type_error(name + " must be None, an integer or a sequence of integers; got " + Repr(value));
  }
  for (const py::handle item : value)
  {
    values.push_back(parse(item, name + " entries"));
  }
  if (values.empty())
  {
    throw py::value_error(name + " is empty; give None for the default");
  }
  return values;
}

/** `value` as a Python int (its __index__; not a bool or a float), a new reference; TypeError
 * naming `what`. */
py::object
IndexOf(const py::handle & value, const std::string & what)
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
  return py::reinterpret_steal<py::object>(index);
}

/** One label: a Python integer from -2^63 to 2^64 - 1 (the values int64 and uint64 maps hold). */
dgi::LabelValue
Label(const py::handle & value, const std::string & what)
{
  const py::object index = IndexOf(value, what);
  int              overflow = 0;
  const long long  v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (!(v == -1 && PyErr_Occurred()))
  {
    if (overflow == 0)
    {
      return dgi::LabelValue::FromSigned(v);
    }
    if (overflow > 0)
    {
      const unsigned long long u = PyLong_AsUnsignedLongLong(index.ptr());
      if (!(u == static_cast<unsigned long long>(-1) && PyErr_Occurred()))
      {
        return dgi::LabelValue::FromUnsigned(u);
      }
    }
  }
  PyErr_Clear();
  throw py::value_error(what + " " + Repr(value) + " is out of range: labels go from -2**63 to 2**64 - 1");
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

} // namespace

long long
Integer(const py::handle & value, const std::string & what)
{
  const py::object index = IndexOf(value, what);
  const long long  v = PyLong_AsLongLong(index.ptr());
  if (v == -1 && PyErr_Occurred())
  {
    PyErr_Clear();
    throw py::value_error(what + " " + Repr(value) + " is out of range");
  }
  return v;
}

void
SetLabelSlices(Options & options, const std::string & labelSlices)
{
  if (!dgi::LabelSlicesFromName(labelSlices, options.LabelSlices))
  {
    throw py::value_error("label_slices must be one of " + dgi::LabelSlicesNameList() + "; got '" + labelSlices + "'");
  }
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
  options.Labels = List(labels, "labels", Label);
  options.Slices = List(slices, "slices", Integer);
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

} // namespace discinterp
