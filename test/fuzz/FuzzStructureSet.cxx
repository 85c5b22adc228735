// libFuzzer harness: the RT structure set reader dgi::ReadStructureSet (IO/dgiStructureSetIO.cxx;
// DCMTK parses the file, our code walks its sequences, checks the contours, groups them by plane
// and puts overlapping structures in layers) and the rasterisation of its sections. The first
// byte picks the rasterisation spacing and --skip-invalid-contours; the rest (at most 16 kB) is
// the file. Valid outcomes: structures with labels 1..N, each section's contours labelled with
// one of them, layers below the number of structures; or dgi::InputError.
#include "dgiFuzzSupport.h"
#include "dgiImageIO.h"
#include "dgiStructureSetIO.h"

#include <set>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size < 1 || size > 16384)
  {
    return -1;
  }
  static const double spacings[4] = { 1.0, 2.0, 5.0, 0.5 };
  const double        spacing = spacings[data[0] & 3u];
  const bool          skip = data[0] & 4u;
  const std::string   path = dgi::fuzz::WriteInputFile("plan.dcm", data + 1, size - 1);
  try
  {
    const dgi::StructureSet set = dgi::ReadStructureSet(path, spacing, skip);
    std::set<unsigned long> labels;
    for (std::size_t s = 0; s < set.Structures.size(); ++s)
    {
      if (set.Structures[s].Value != s + 1 || set.Structures[s].Layer >= set.Structures.size())
      {
        __builtin_trap();
      }
      labels.insert(static_cast<unsigned long>(s + 1));
    }
    for (const auto & section : set.Sections)
    {
      if (section.Contours.empty() || section.Contours.size() != section.Labels.size())
      {
        __builtin_trap();
      }
      for (const unsigned long l : section.Labels)
      {
        if (!labels.count(l))
        {
          __builtin_trap(); // a contour of no structure
        }
      }
      double lo[2] = { 1e300, 1e300 }, hi[2] = { -1e300, -1e300 };
      for (const auto & contour : section.Contours)
      {
        for (const auto & p : contour)
        {
          for (unsigned int d = 0; d < 2; ++d)
          {
            lo[d] = std::min(lo[d], p[d]);
            hi[d] = std::max(hi[d], p[d]);
          }
        }
      }
      if ((hi[0] - lo[0]) / spacing * (hi[1] - lo[1]) / spacing < double(1u << 18))
      {
        dgi::RasteriseContourSection(section, spacing);
      }
    }
    for (unsigned int l = 0; l < dgi::LayerCount(set.Structures); ++l)
    {
      dgi::SectionsOfLayer(set, l);
    }
  }
  catch (const dgi::InputError &)
  {}
  return 0;
}
