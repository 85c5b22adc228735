/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkGridSampler_h
#define itkGridSampler_h

#include "itkCrossSection.h"
#include "itkProcessObject.h"

namespace dgi
{

/** Throws ProcessAborted when `filter`'s abort flag is set (a progress observer's cancel). */
inline void
ThrowIfAborted(const itk::ProcessObject * filter)
{
  if (filter && filter->GetAbortGenerateData())
  {
    itk::ProcessAborted e(__FILE__, __LINE__);
    e.SetDescription(std::string(filter->GetNameOfClass()) + ": aborted by the user");
    throw e;
  }
}

/** Samples a function of physical position onto the voxels of `region` of `image`, row by
 * row: for every row of `region` along index axis 0, calls
 * fn(x0, dx, index, n, out) with x0 the physical centre of the row's first voxel, dx the
 * physical step between neighbours in the row, `index` the first voxel's index, n the row's
 * length and `out` the row's pixels in the image buffer. Lets a function reuse work along a
 * row (a row parallel to the sections shares one pair of sections). Checks `filter`'s abort
 * flag once a row (throws ProcessAborted), so that a long sampling can be cancelled from a
 * progress observer. */
template <typename TImage, typename TRowFunction>
void
SampleRowsOnImageGrid(TImage *                            image,
                      const typename TImage::RegionType & region,
                      TRowFunction                        fn,
                      const itk::ProcessObject *          filter)
{
  static_assert(TImage::ImageDimension == 3, "the grid sampler works on 3-D images");
  using IndexType = typename TImage::IndexType;
  const auto & direction = image->GetDirection();
  const auto & spacing = image->GetSpacing();
  const auto & origin = image->GetOrigin();
  double       m[3][3];
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
    {
      m[r][c] = direction[r][c] * spacing[c];
    }
  }
  const section_math::Vec3 dx = section_math::MakeVec3(m[0][0], m[1][0], m[2][0]);
  const auto               n = region.GetSize(0);
  IndexType                index = region.GetIndex();
  for (itk::SizeValueType k = 0; k < region.GetSize(2); ++k)
  {
    index[2] = region.GetIndex(2) + static_cast<itk::IndexValueType>(k);
    for (itk::SizeValueType j = 0; j < region.GetSize(1); ++j)
    {
      ThrowIfAborted(filter);
      index[1] = region.GetIndex(1) + static_cast<itk::IndexValueType>(j);
      index[0] = region.GetIndex(0);
      section_math::Vec3 x0;
      for (unsigned int r = 0; r < 3; ++r)
      {
        x0[r] = origin[r] + m[r][0] * index[0] + m[r][1] * index[1] + m[r][2] * index[2];
      }
      fn(x0, dx, index, n, image->GetBufferPointer() + image->ComputeOffset(index));
    }
  }
}

} // namespace dgi

#endif
