// The filter's settings from the Python arguments, checked as the command line checks them:
// Options (dgi::InterpolationRequest and the labels) made by MakeOptions from method, axis,
// labels, slices, threads and memory_limit_mb; surface_spacing (SurfaceSpacing); an integer
// argument (Integer); and the labels in an array's pixel type (LabelsOfType).
#ifndef discinterpOptions_h
#define discinterpOptions_h

#include "discinterpArrays.h"
#include "dgiInterpolationRequest.h"

#include <limits>
#include <string>
#include <vector>

namespace discinterp
{

/** The filter's settings as the command line gives them (MemoryLimit: memory_limit_mb, by
 * default 80% of the physical memory; HeldBytes: the copies the package makes besides the
 * filter's input), and the labels to interpolate. */
struct Options : dgi::InterpolationRequest
{
  std::vector<long long> Labels;
};

/** `value` as an integer (an int or an object with __index__, not a bool or a float); TypeError
 * or ValueError naming `what`. */
long long
Integer(const py::handle & value, const std::string & what);

/** The options of a call, checked (ValueError or TypeError with the command line's rule). */
Options
MakeOptions(const std::string & method,
            const py::handle &  axis,
            const py::handle &  labels,
            const py::handle &  slices,
            const py::handle &  threads,
            const py::handle &  memoryLimit);

/** surface_spacing: None (0: the finest spacing) or a positive number of mm. */
double
SurfaceSpacing(const py::handle & surfaceSpacing);

/** The labels to interpolate as pixels of TPixel; ValueError for 0 or a label that the array's
 * dtype `dtypeName` cannot hold. */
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

} // namespace discinterp

#endif
