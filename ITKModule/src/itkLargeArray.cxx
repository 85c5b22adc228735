/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkLargeArray.h"

#if defined(__linux__)
#  include <sys/mman.h>
#endif

namespace dgi
{

void
AdviseHugePages(void * data, std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t huge = std::size_t{ 1 } << 21;
  const auto            begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) / huge * huge;
  const auto            end = (reinterpret_cast<std::uintptr_t>(data) + bytes) / huge * huge;
  if (end > begin)
  {
    madvise(reinterpret_cast<void *>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)data;
  (void)bytes;
#endif
}

} // namespace dgi
