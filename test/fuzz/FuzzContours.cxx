// libFuzzer harness: the contour reader dgi::ReadContourSections and dgi::RasteriseContourSection
// (SlicerModule/dgiContourIO.cxx; VTK legacy .vtk and XML .vtp polydata). The first byte picks
// the file kind and the rasterisation spacing; the rest (at most 4 kB, to bound VTK's parsing
// and the O(n^2) self-intersection check) is the file. Each section is rasterised when its
// grid is at most 2^18 pixels (a larger valid grid is legitimate work, only slow); a grid wider
// than the rasteriser's limit must be refused with InputError. Valid outcomes: sections whose
// pixels hold only their contours' labels, or dgi::InputError.
#include "dgiContourIO.h"
#include "dgiFuzzSupport.h"
#include "dgiImageIO.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace
{
/** The rasteriser's grid size along u and v for a section (as RasteriseContourSection sizes it). */
std::array<double, 2>
GridSize(const dgi::ContourSection & section, double spacing)
{
  std::array<double, 2> n{};
  for (unsigned int d = 0; d < 2; ++d)
  {
    double lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
    for (const auto & contour : section.Contours)
    {
      for (const auto & p : contour)
      {
        lo = std::min(lo, p[d]);
        hi = std::max(hi, p[d]);
      }
    }
    const double start = lo - 2.0 * spacing; // the rasteriser's own expressions
    n[d] = std::ceil((hi + 2.0 * spacing - start) / spacing) + 1.0;
  }
  return n;
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size < 1 || size > 4096)
  {
    return -1;
  }
  static const double spacings[8] = { 1.0, 0.5, 0.25, 2.0, 3.7, 1.3, 0.1, 10.0 };
  const bool          xml = data[0] & 1u;
  const double        spacing = spacings[(data[0] >> 1) & 7u];
  const std::string   path = dgi::fuzz::WriteInputFile(xml ? "contours.vtp" : "contours.vtk", data + 1, size - 1);
  try
  {
    const auto sections = dgi::ReadContourSections(path, spacing);
    for (const auto & section : sections)
    {
      if (section.Contours.empty() || section.Contours.size() != section.Labels.size())
      {
        __builtin_trap();
      }
      const auto n = GridSize(section, spacing);
      if (n[0] <= 65536.0 && n[1] <= 65536.0 && n[0] * n[1] > double(1u << 18))
      {
        continue; // valid, but too much work for a fuzzing run
      }
      const auto image = dgi::RasteriseContourSection(section, spacing);
      if (n[0] > 65536.0 || n[1] > 65536.0)
      {
        __builtin_trap(); // must have been refused
      }
      const std::set<unsigned long> labels(section.Labels.begin(), section.Labels.end());
      const unsigned short *        p = image->GetBufferPointer();
      for (std::size_t i = 0, count = image->GetBufferedRegion().GetNumberOfPixels(); i < count; ++i)
      {
        if (p[i] != 0 && !labels.count(p[i]))
        {
          __builtin_trap(); // a label no contour has
        }
      }
    }
  }
  catch (const dgi::InputError &)
  {}
  return 0;
}
