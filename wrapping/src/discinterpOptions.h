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
  std::vector<dgi::LabelValue> Labels; // -2^63 .. 2^64 - 1, as uint64 and int64 maps need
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

/** label_slices: "auto", "shared" or "per-label" (ValueError otherwise). */
void
SetLabelSlices(Options & options, const std::string & labelSlices);

/** surface_spacing: None (0: the finest spacing) or a positive number of mm. */
double
SurfaceSpacing(const py::handle & surfaceSpacing);

/** The labels to interpolate as pixels of TPixel; ValueError for 0 or a label that the array's
 * dtype `dtypeName` cannot hold (dgi::LabelsOfType, which the command line shares). */
template <typename TPixel>
std::vector<TPixel>
LabelsOfType(const std::vector<dgi::LabelValue> & values, const std::string & dtypeName)
{
  try
  {
    return dgi::LabelsOfType<TPixel>(values, "labels", "this array's dtype (" + dtypeName + ")");
  }
  catch (const dgi::InputError & e)
  {
    throw py::value_error(e.what());
  }
}

} // namespace discinterp

#endif
