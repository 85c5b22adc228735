// Accuracy measures for interpolated label maps against a truth: Dice, 95% Hausdorff distance,
// volume error and connected components, optionally restricted to a region (the span of the
// kept slices). Used by the tests, DiscGuidedInterpolationEvaluate and the benchmarks.
#ifndef dgiEvaluation_h
#define dgiEvaluation_h

#include "itkBinaryThresholdImageFilter.h"
#include "itkConnectedComponentImageFilter.h"
#include "itkImage.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkRegionOfInterestImageFilter.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dgi
{
namespace evaluation
{
using MaskImage = itk::Image<unsigned char, 3>;

/** Mask of `label` in `image` (label 0 means any non-zero label), cropped to `region`. */
template <typename TImage>
MaskImage::Pointer
LabelMask(const TImage * image, typename TImage::PixelType label, const itk::ImageRegion<3> & region)
{
  auto mask = MaskImage::New();
  mask->SetRegions(region);
  mask->CopyInformation(image);
  mask->SetRegions(region);
  mask->Allocate(true);
  itk::ImageRegionConstIteratorWithIndex<TImage> it(image, region);
  for (; !it.IsAtEnd(); ++it)
  {
    const auto v = it.Get();
    const bool in = label == typename TImage::PixelType{} ? v != typename TImage::PixelType{} : v == label;
    mask->SetPixel(it.GetIndex(), in ? 1 : 0);
  }
  return mask;
}

inline std::size_t
Count(const MaskImage * mask)
{
  const auto * p = mask->GetBufferPointer();
  return static_cast<std::size_t>(std::count(p, p + mask->GetBufferedRegion().GetNumberOfPixels(), 1));
}

inline double
Dice(const MaskImage * a, const MaskImage * b)
{
  const auto *      pa = a->GetBufferPointer();
  const auto *      pb = b->GetBufferPointer();
  const std::size_t n = a->GetBufferedRegion().GetNumberOfPixels();
  std::size_t       both = 0, na = 0, nb = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    na += pa[i];
    nb += pb[i];
    both += pa[i] & pb[i];
  }
  return na + nb == 0 ? 1.0 : 2.0 * both / static_cast<double>(na + nb);
}

/** Volume of `result` relative to `truth`, in per cent (positive: too large). */
inline double
VolumeErrorPercent(const MaskImage * result, const MaskImage * truth)
{
  const double t = static_cast<double>(Count(truth));
  return t == 0.0 ? 0.0 : 100.0 * (static_cast<double>(Count(result)) - t) / t;
}

/** Boundary voxels of a mask: inside voxels with a face neighbour outside (or at the border). */
inline std::vector<MaskImage::IndexType>
BoundaryVoxels(const MaskImage * mask)
{
  std::vector<MaskImage::IndexType>                 boundary;
  const auto                                        region = mask->GetBufferedRegion();
  itk::ImageRegionConstIteratorWithIndex<MaskImage> it(mask, region);
  for (; !it.IsAtEnd(); ++it)
  {
    if (!it.Get())
    {
      continue;
    }
    const auto idx = it.GetIndex();
    bool       edge = false;
    for (unsigned int d = 0; d < 3 && !edge; ++d)
    {
      for (int s : { -1, 1 })
      {
        auto n = idx;
        n[d] += s;
        if (!region.IsInside(n) || !mask->GetPixel(n))
        {
          edge = true;
          break;
        }
      }
    }
    if (edge)
    {
      boundary.push_back(idx);
    }
  }
  return boundary;
}

/** Symmetric 95th percentile of the distances (mm) between the boundary voxels of the two
 * masks. Infinite if exactly one mask is empty, 0 if both are. */
inline double
Hausdorff95(const MaskImage * a, const MaskImage * b)
{
  const auto ba = BoundaryVoxels(a);
  const auto bb = BoundaryVoxels(b);
  if (ba.empty() && bb.empty())
  {
    return 0.0;
  }
  if (ba.empty() || bb.empty())
  {
    return std::numeric_limits<double>::infinity();
  }
  using FloatImage = itk::Image<float, 3>;
  std::vector<double> distances;
  auto                collect = [&distances](const MaskImage * to, const std::vector<MaskImage::IndexType> & from) {
    using Maurer = itk::SignedMaurerDistanceMapImageFilter<MaskImage, FloatImage>;
    auto maurer = Maurer::New();
    maurer->SetInput(to);
    maurer->SquaredDistanceOff();
    maurer->UseImageSpacingOn();
    maurer->Update();
    for (const auto & idx : from)
    {
      // Distance to the other mask's boundary voxels: Maurer's signed map is zero on them.
      distances.push_back(std::abs(maurer->GetOutput()->GetPixel(idx)));
    }
  };
  collect(b, ba);
  collect(a, bb);
  std::sort(distances.begin(), distances.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.95 * distances.size())) - 1;
  return distances[std::min(k, distances.size() - 1)];
}

/** Number of face-connected components of a mask. */
inline unsigned long
Components(const MaskImage * mask)
{
  using CC = itk::ConnectedComponentImageFilter<MaskImage, itk::Image<unsigned int, 3>>;
  auto cc = CC::New();
  cc->SetInput(mask);
  cc->FullyConnectedOff();
  cc->Update();
  return cc->GetObjectCount();
}

struct Scores
{
  double        Dice = 0.0;
  double        Hausdorff95 = 0.0;
  double        VolumeErrorPercent = 0.0;
  unsigned long TruthComponents = 0;
  unsigned long ResultComponents = 0;
};

template <typename TImage>
Scores
Compare(const TImage *              result,
        const TImage *              truth,
        typename TImage::PixelType  label,
        const itk::ImageRegion<3> & region)
{
  const auto r = LabelMask(result, label, region);
  const auto t = LabelMask(truth, label, region);
  Scores     s;
  s.Dice = Dice(r, t);
  s.Hausdorff95 = Hausdorff95(r, t);
  s.VolumeErrorPercent = VolumeErrorPercent(r, t);
  s.TruthComponents = Components(t);
  s.ResultComponents = Components(r);
  return s;
}

/** The slab of `image` between two slices along `axis` (inclusive). */
template <typename TImage>
itk::ImageRegion<3>
Slab(const TImage * image, unsigned int axis, itk::IndexValueType first, itk::IndexValueType last)
{
  auto region = image->GetLargestPossibleRegion();
  region.SetIndex(axis, first);
  region.SetSize(axis, static_cast<itk::SizeValueType>(last - first + 1));
  return region;
}

} // namespace evaluation
} // namespace dgi

#endif
