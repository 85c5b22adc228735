/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCentroidGuidedInterpolation.h"

#include "itkDiscCorrespondence.h"

#include <algorithm>
#include <limits>

namespace dgi
{
namespace
{
/** overlap[a][b]: some pixel of B's region b, projected onto A, lies in A's region a. */
std::vector<std::vector<char>>
OverlapOfRegions(const SectionPairGeometry & geometry, const SectionRegions & ra, const SectionRegions & rb)
{
  std::vector<std::vector<char>> overlap(ra.Regions.size(), std::vector<char>(rb.Regions.size(), 0));
  for (std::size_t b = 0; b < rb.Regions.size(); ++b)
  {
    for (const auto & p : rb.Regions[b].Pixels)
    {
      double ai, aj;
      geometry.BToA(static_cast<double>(p[0]), static_cast<double>(p[1]), ai, aj);
      const int a = ra.LabelAt(ai, aj);
      if (a >= 0)
      {
        overlap[a][b] = 1;
      }
    }
  }
  return overlap;
}
} // namespace

CentroidGuidedPair::CentroidGuidedPair(const CrossSection &                             sectionA,
                                       const CrossSection &                             sectionB,
                                       itk::SignedChamferDistanceImageFilterEnums::Mask mask,
                                       unsigned int                                     marginPixels)
  : m_FarValue(sectionA.GetFarValue())
{
  const SectionPairGeometry  geometry(sectionA.GetPose(), sectionB.GetPose());
  const SectionRegions       ra = FindSectionRegions(sectionA);
  const SectionRegions       rb = FindSectionRegions(sectionB);
  const std::vector<Contour> ca = MakeContours(sectionA, ra, mask, marginPixels);
  const std::vector<Contour> cb = MakeContours(sectionB, rb, mask, marginPixels);
  std::vector<char>          pairedA(ca.size(), 0), pairedB(cb.size(), 0);
  this->PairOverlapping(ca, cb, OverlapOfRegions(geometry, ra, rb), pairedA, pairedB);
  this->PairNearestReciprocal(ca, cb, pairedA, pairedB);
  for (std::size_t a = 0; a < ca.size(); ++a)
  {
    if (!pairedA[a])
    {
      m_AloneA.push_back(ca[a]);
    }
  }
  for (std::size_t b = 0; b < cb.size(); ++b)
  {
    if (!pairedB[b])
    {
      m_AloneB.push_back(cb[b]);
    }
  }
}

std::vector<CentroidGuidedPair::Contour>
CentroidGuidedPair::MakeContours(const CrossSection &                             section,
                                 const SectionRegions &                           regions,
                                 itk::SignedChamferDistanceImageFilterEnums::Mask mask,
                                 unsigned int                                     marginPixels)
{
  std::vector<Contour> contours;
  const auto &         pose = section.GetPose();
  for (const auto & region : regions.Regions)
  {
    Contour                    c;
    std::vector<unsigned char> mask2(pose.Size[0] * pose.Size[1], 0);
    for (const auto & p : region.Pixels)
    {
      mask2[p[0] + p[1] * pose.Size[0]] = 1;
    }
    std::array<std::size_t, 2> lo, hi;
    for (unsigned int d = 0; d < 2; ++d)
    {
      lo[d] = static_cast<std::size_t>(region.Lo[d]) > marginPixels
                ? static_cast<std::size_t>(region.Lo[d]) - marginPixels
                : 0;
      hi[d] = std::min<std::size_t>(pose.Size[d], static_cast<std::size_t>(region.Hi[d]) + 1 + marginPixels);
    }
    c.Field = CrossSection(pose, mask2, lo, { hi[0] - lo[0], hi[1] - lo[1] }, mask, section.GetFarValue());
    c.Centroid = pose.ToPhysical(region.Centroid[0], region.Centroid[1]);
    for (unsigned int d = 0; d < 2; ++d)
    {
      c.Extent[d] = (region.Hi[d] - region.Lo[d] + 1.0) * pose.Spacing[d];
    }
    contours.push_back(std::move(c));
  }
  return contours;
}

void
CentroidGuidedPair::PairOverlapping(const std::vector<Contour> &           ca,
                                    const std::vector<Contour> &           cb,
                                    const std::vector<std::vector<char>> & overlap,
                                    std::vector<char> &                    pairedA,
                                    std::vector<char> &                    pairedB)
{
  for (std::size_t a = 0; a < ca.size(); ++a)
  {
    for (std::size_t b = 0; b < cb.size(); ++b)
    {
      if (overlap[a][b])
      {
        m_Pairs.push_back({ ca[a], cb[b] });
        pairedA[a] = pairedB[b] = 1;
      }
    }
  }
}

void
CentroidGuidedPair::PairNearestReciprocal(const std::vector<Contour> & ca,
                                          const std::vector<Contour> & cb,
                                          std::vector<char> &          pairedA,
                                          std::vector<char> &          pairedB)
{
  auto nearest = [](const Contour & c, const std::vector<Contour> & others, const std::vector<char> & paired) {
    int    best = -1;
    double bestD = std::numeric_limits<double>::max();
    for (std::size_t o = 0; o < others.size(); ++o)
    {
      const Vec3   d = others[o].Centroid - c.Centroid;
      const double dd = d * d;
      if (!paired[o] && dd < bestD)
      {
        bestD = dd;
        best = static_cast<int>(o);
      }
    }
    return best;
  };
  for (std::size_t a = 0; a < ca.size(); ++a)
  {
    if (pairedA[a])
    {
      continue;
    }
    const int b = nearest(ca[a], cb, pairedB);
    if (b >= 0 && nearest(cb[b], ca, pairedA) == static_cast<int>(a))
    {
      m_Pairs.push_back({ ca[a], cb[b] });
      pairedA[a] = pairedB[b] = 1;
    }
  }
}

} // namespace dgi
