/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationMemory_h
#define itkDiscGuidedInterpolationMemory_h

#include "itkIntTypes.h"
#include "itkMacro.h"

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace itk
{

/** \class DiscGuidedInterpolationMemoryEstimate
 * \brief One estimate of the memory a run of the interpolation or surface filter needs: its
 * total in bytes (the parts and 10% for the allocator) and the parts it adds up, each named as
 * a user reads it ("output image", "the surface lattice of label 3 (40 x 40 x 50 cells of 1 mm)").
 *
 * The filters estimate before they allocate, and refuse a run above their memory budget with
 * an itk::MemoryAllocationError instead of being killed by the system.
 * \ingroup DiscGuidedInterpolation
 */
struct DiscGuidedInterpolationMemoryEstimate
{
  struct Part
  {
    std::string What;
    double      Bytes{ 0.0 };
  };
  double            Bytes{ 0.0 };
  std::vector<Part> Parts;
};

namespace interpolation_detail
{
/** "12.3 GB", "850 MB", "4 KB": a byte count as the filters' messages write it (powers of
 * 1024); the tools word their memory refusals with it too. */
inline std::string
FormatBytes(double bytes)
{
  static const char * units[] = { "bytes", "KB", "MB", "GB", "TB", "PB", "EB" };
  unsigned int        u = 0;
  while (bytes >= 1024.0 && u + 1 < sizeof(units) / sizeof(units[0]))
  {
    bytes /= 1024.0;
    ++u;
  }
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(u == 0 || bytes >= 100.0 ? 0 : 1);
  out << bytes << " " << units[u];
  return out.str();
}

/** Records `estimate`: `largest` becomes the largest total so far and `kept` the largest
 * estimate (or the refused one). Above a non-zero `budget`, throws MemoryAllocationError
 * naming the estimate, its parts and the budget. */
inline void
CheckMemoryBudget(const DiscGuidedInterpolationMemoryEstimate & estimate,
                  SizeValueType                                 budget,
                  SizeValueType &                               largest,
                  DiscGuidedInterpolationMemoryEstimate &       kept)
{
  largest = std::max(largest, static_cast<SizeValueType>(std::min(estimate.Bytes, 1.8e19)));
  const bool refused = budget > 0 && estimate.Bytes > static_cast<double>(budget);
  if (refused || estimate.Bytes >= kept.Bytes)
  {
    kept = estimate;
  }
  if (refused)
  {
    std::ostringstream m;
    m << "This run needs about " << FormatBytes(estimate.Bytes) << " (";
    for (const auto & part : estimate.Parts)
    {
      m << part.What << " " << FormatBytes(part.Bytes) << ", ";
    }
    m << "10% for the allocator), above the memory budget of " << FormatBytes(static_cast<double>(budget)) << ".";
    throw MemoryAllocationError(__FILE__, __LINE__, m.str(), ITK_LOCATION);
  }
}
} // namespace interpolation_detail

} // namespace itk

#endif
