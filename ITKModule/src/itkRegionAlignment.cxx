/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkRegionAlignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace dgi
{

int
SectionRegions::Nearest(double i, double j, const std::array<double, 2> & spacing) const
{
  const int inside = LabelAt(i, j);
  if (inside >= 0)
  {
    return inside;
  }
  int    best = -1;
  double bestD = std::numeric_limits<double>::max();
  for (std::size_t r = 0; r < Regions.size(); ++r)
  {
    // A region whose bounding box is no nearer than the best pixel so far has no nearer pixel.
    const double bx = std::max({ Regions[r].Lo[0] - i, 0.0, i - Regions[r].Hi[0] }) * spacing[0];
    const double by = std::max({ Regions[r].Lo[1] - j, 0.0, j - Regions[r].Hi[1] }) * spacing[1];
    if (bx * bx + by * by >= bestD)
    {
      continue;
    }
    for (const auto & p : Regions[r].Pixels)
    {
      const double dx = (static_cast<double>(p[0]) - i) * spacing[0];
      const double dy = (static_cast<double>(p[1]) - j) * spacing[1];
      const double d = dx * dx + dy * dy;
      if (d < bestD)
      {
        bestD = d;
        best = static_cast<int>(r);
      }
    }
  }
  return best;
}

SectionRegions
FindSectionRegions(const CrossSection & section)
{
  SectionRegions result;
  // The region labels cover the object's bounding box only (LabelAt is -1 beyond it): the
  // distance box of a small object on a large grid is mostly outside, and the labels are kept
  // for the whole run (the intersection test of the dense sampling reads them).
  std::array<std::size_t, 2> lo, hi;
  if (!section.GetObjectBox(lo, hi))
  {
    result.BoxIndex = section.GetBoxIndex();
    return result;
  }
  const std::size_t stride = section.GetBoxSize()[0];
  result.BoxIndex = { section.GetBoxIndex()[0] + lo[0], section.GetBoxIndex()[1] + lo[1] };
  result.BoxSize = { hi[0] - lo[0], hi[1] - lo[1] };
  const auto & size = result.BoxSize;
  result.Label.assign(size[0] * size[1], -1);
  // The stack and each region's pixels are gathered in per-thread buffers, and a region keeps
  // an exactly sized copy (as BandScratch: growing each region's list afresh touched new
  // pages at every doubling).
  // The stack holds coordinates in the object's box (no division per pixel).
  thread_local std::vector<std::array<std::size_t, 2>> stack;
  thread_local std::vector<std::array<std::size_t, 2>> pixels;
  const float * const                                  data = section.GetBoxData() + lo[0] + lo[1] * stride;
  auto inside = [&](std::size_t i, std::size_t j) { return data[i + j * stride] > 0.0f; };
  for (std::size_t sj = 0, start = 0; sj < size[1]; ++sj)
  {
    for (std::size_t si = 0; si < size[0]; ++si, ++start)
    {
      if (result.Label[start] >= 0 || !inside(si, sj))
      {
        continue;
      }
      const int     label = static_cast<int>(result.Regions.size());
      SectionRegion region;
      region.Lo[0] = region.Lo[1] = std::numeric_limits<double>::max();
      region.Hi[0] = region.Hi[1] = std::numeric_limits<double>::lowest();
      stack.assign(1, { si, sj });
      pixels.clear();
      result.Label[start] = label;
      while (!stack.empty())
      {
        const auto [i, j] = stack.back();
        stack.pop_back();
        const std::size_t gi = i + result.BoxIndex[0], gj = j + result.BoxIndex[1];
        pixels.push_back({ gi, gj });
        region.Centroid[0] += static_cast<double>(gi);
        region.Centroid[1] += static_cast<double>(gj);
        region.Lo[0] = std::min(region.Lo[0], static_cast<double>(gi));
        region.Lo[1] = std::min(region.Lo[1], static_cast<double>(gj));
        region.Hi[0] = std::max(region.Hi[0], static_cast<double>(gi));
        region.Hi[1] = std::max(region.Hi[1], static_cast<double>(gj));
        for (int dj = -1; dj <= 1; ++dj)
        {
          for (int di = -1; di <= 1; ++di)
          {
            const long ni = static_cast<long>(i) + di, nj = static_cast<long>(j) + dj;
            if (ni < 0 || nj < 0 || ni >= static_cast<long>(size[0]) || nj >= static_cast<long>(size[1]))
            {
              continue;
            }
            const std::size_t q = static_cast<std::size_t>(ni) + static_cast<std::size_t>(nj) * size[0];
            if (result.Label[q] < 0 && inside(static_cast<std::size_t>(ni), static_cast<std::size_t>(nj)))
            {
              result.Label[q] = label;
              stack.push_back({ static_cast<std::size_t>(ni), static_cast<std::size_t>(nj) });
            }
          }
        }
      }
      region.Pixels.assign(pixels.begin(), pixels.end());
      region.Centroid[0] /= static_cast<double>(region.Pixels.size());
      region.Centroid[1] /= static_cast<double>(region.Pixels.size());
      result.Regions.push_back(std::move(region));
    }
  }
  return result;
}

PixelSet::PixelSet(const std::vector<std::array<long, 2>> & offsets)
{
  if (offsets.empty())
  {
    return;
  }
  std::array<long, 2> hi = offsets.front();
  m_Lo = offsets.front();
  for (const auto & o : offsets)
  {
    for (unsigned int d = 0; d < 2; ++d)
    {
      m_Lo[d] = std::min(m_Lo[d], o[d]);
      hi[d] = std::max(hi[d], o[d]);
    }
  }
  m_Width = hi[0] - m_Lo[0] + 1;
  m_Height = hi[1] - m_Lo[1] + 1;
  m_Bits.assign(static_cast<std::size_t>(m_Width * m_Height), 0);
  for (const auto & o : offsets)
  {
    auto & bit = m_Bits[static_cast<std::size_t>((o[0] - m_Lo[0]) + (o[1] - m_Lo[1]) * m_Width)];
    m_Size += bit == 0;
    bit = 1;
  }
}

RegionPairs::RegionPairs(const CrossSection &   sectionA,
                         const SectionRegions & regionsA,
                         const CrossSection &   sectionB,
                         const SectionRegions & regionsB,
                         double                 minimumOverlap)
{
  const SectionPairGeometry geometry(sectionA.GetPose(), sectionB.GetPose());
  const std::size_t         nb = regionsB.Regions.size();
  // Per region of A, its overlap with each region of B that it meets (counts indexed by B's
  // region, reset where touched).
  std::vector<std::size_t> overlap(nb, 0);
  std::vector<std::size_t> met;
  for (std::size_t a = 0; a < regionsA.Regions.size(); ++a)
  {
    met.clear();
    for (const auto & p : regionsA.Regions[a].Pixels)
    {
      double bi, bj;
      geometry.AToB(static_cast<double>(p[0]), static_cast<double>(p[1]), bi, bj);
      const int b = regionsB.LabelAt(bi, bj);
      if (b >= 0)
      {
        if (overlap[static_cast<std::size_t>(b)]++ == 0)
        {
          met.push_back(static_cast<std::size_t>(b));
        }
      }
    }
    std::sort(met.begin(), met.end());
    const auto & ra = regionsA.Regions[a];
    for (const std::size_t b : met)
    {
      const auto & rb = regionsB.Regions[b];
      const bool   alike = !(ra.StructureLabel && rb.StructureLabel && ra.StructureLabel != rb.StructureLabel);
      if (alike && static_cast<double>(overlap[b]) >=
                     minimumOverlap * static_cast<double>(std::min(ra.Pixels.size(), rb.Pixels.size())))
      {
        m_Keys.push_back(Key(a, b, nb)); // in increasing order (a, then b)
      }
      overlap[b] = 0;
    }
  }
  m_NB = nb;
}

LooseIslands::LooseIslands(const CrossSection &             sectionA,
                           const SectionRegions &           regionsA,
                           const CrossSection &             sectionB,
                           const SectionRegions &           regionsB,
                           const std::vector<RegionMatch> & matches,
                           double                           thinDepth,
                           std::size_t                      maximumPixels,
                           long                             reachPixels)
{
  m_Sides[0] = Find(sectionA, regionsA, sectionB, regionsB, matches, true, thinDepth, maximumPixels, reachPixels);
  m_Sides[1] = Find(sectionB, regionsB, sectionA, regionsA, matches, false, thinDepth, maximumPixels, reachPixels);
}

LooseIslands::Side
LooseIslands::Find(const CrossSection &             self,
                   const SectionRegions &           regions,
                   const CrossSection &             other,
                   const SectionRegions &           otherRegions,
                   const std::vector<RegionMatch> & matches,
                   bool                             selfIsA,
                   double                           thinDepth,
                   std::size_t                      maximumPixels,
                   long                             reachPixels)
{
  Side side;
  if (regions.Regions.empty() || reachPixels < 0)
  {
    return side;
  }
  std::vector<char> matched(regions.Regions.size(), 0);
  for (const auto & m : matches)
  {
    const int r = selfIsA ? m.RegionA : m.RegionB;
    if (r >= 0 && static_cast<std::size_t>(r) < matched.size())
    {
      matched[static_cast<std::size_t>(r)] = 1;
    }
  }
  using Pixel = std::array<std::size_t, 2>;
  auto depth = [&](const Pixel & p) { return self.SampleAtPixel(p[0], p[1]); };
  // True where no pixel of a piece, projected along the plain direction, lies inside the other
  // section's object.
  const SectionPairGeometry geometry(self.GetPose(), other.GetPose());
  auto                      alone = [&](const std::vector<Pixel> & pixels) {
    for (const auto & p : pixels)
    {
      double oi, oj;
      geometry.AToB(static_cast<double>(p[0]), static_cast<double>(p[1]), oi, oj);
      if (otherRegions.LabelAt(oi, oj) >= 0)
      {
        return false;
      }
    }
    return true;
  };
  std::vector<std::vector<Pixel>> islands;
  std::vector<char>               visited; // over the regions' box, for the corner-hung bits
  std::vector<Pixel>              piece, queue;
  for (std::size_t r = 0; r < regions.Regions.size(); ++r)
  {
    const auto & pixels = regions.Regions[r].Pixels;
    if (matched[r])
    {
      continue;
    }
    const bool deep = std::any_of(pixels.begin(), pixels.end(), [&](const Pixel & p) { return depth(p) >= thinDepth; });
    if (pixels.size() <= maximumPixels)
    {
      // A small region: loose unless deep enough for a disc of the minimum radius (whose
      // correspondence places it) or it meets the other section's object as it lies. Such a
      // region is a structure of its own that may end at this section (a label of a few
      // voxels drawn on one slice of an atlas); the plain ray would carry it on through the
      // gap inside the other section's object.
      if (!deep && alone(pixels))
      {
        islands.push_back(pixels);
      }
      continue;
    }
    if (!deep)
    {
      continue; // a long thin region (a sheet's section line) moves as a whole
    }
    // A body: its thin bits that hang from it by a corner only (their own 4-connected pieces
    // of the object, small and thin) are as loose as islands; the 3-D result, whose pieces
    // are face-connected, keeps them only if the interpolation joins them.
    if (visited.empty())
    {
      visited.assign(regions.BoxSize[0] * regions.BoxSize[1], 0);
    }
    auto at = [&](const Pixel & p) -> char & {
      return visited[(p[0] - regions.BoxIndex[0]) + (p[1] - regions.BoxIndex[1]) * regions.BoxSize[0]];
    };
    for (const auto & start : pixels)
    {
      if (at(start) || depth(start) >= thinDepth)
      {
        continue;
      }
      // The whole 4-connected piece, once: an island if it is small and has no deep pixel.
      piece.clear();
      queue.assign(1, start);
      at(start) = 1;
      bool thin = true;
      while (!queue.empty())
      {
        const Pixel p = queue.back();
        queue.pop_back();
        piece.push_back(p);
        thin = thin && depth(p) < thinDepth;
        const long x = static_cast<long>(p[0]), y = static_cast<long>(p[1]);
        for (const auto & o : { std::array<long, 2>{ { 1, 0 } },
                                std::array<long, 2>{ { -1, 0 } },
                                std::array<long, 2>{ { 0, 1 } },
                                std::array<long, 2>{ { 0, -1 } } })
        {
          if (regions.LabelAt(static_cast<double>(x + o[0]), static_cast<double>(y + o[1])) == static_cast<int>(r))
          {
            const Pixel q{ { static_cast<std::size_t>(x + o[0]), static_cast<std::size_t>(y + o[1]) } };
            if (!at(q))
            {
              at(q) = 1;
              queue.push_back(q);
            }
          }
        }
      }
      if (thin && piece.size() <= maximumPixels && alone(piece))
      {
        islands.push_back(piece);
      }
    }
  }
  side.Islands = islands.size();
  if (islands.empty())
  {
    return side;
  }
  std::array<long, 2> lo{ { std::numeric_limits<long>::max(), std::numeric_limits<long>::max() } };
  std::array<long, 2> hi{ { std::numeric_limits<long>::min(), std::numeric_limits<long>::min() } };
  for (const auto & island : islands)
  {
    for (const auto & p : island)
    {
      for (int d = 0; d < 2; ++d)
      {
        lo[d] = std::min(lo[d], static_cast<long>(p[d]) - reachPixels);
        hi[d] = std::max(hi[d], static_cast<long>(p[d]) + reachPixels);
      }
    }
  }
  side.Lo = lo;
  side.Width = hi[0] - lo[0] + 1;
  side.Height = hi[1] - lo[1] + 1;
  side.Bits.assign(static_cast<std::size_t>(side.Width * side.Height), 0);
  for (const auto & island : islands)
  {
    for (const auto & p : island)
    {
      const long x0 = static_cast<long>(p[0]) - lo[0], y0 = static_cast<long>(p[1]) - lo[1];
      for (long y = y0 - reachPixels; y <= y0 + reachPixels; ++y)
      {
        for (long x = x0 - reachPixels; x <= x0 + reachPixels; ++x)
        {
          side.Bits[static_cast<std::size_t>(x + y * side.Width)] = 1;
        }
      }
    }
  }
  return side;
}

void
AssignDiscRegions(std::vector<CorrespondingDisc> & discs,
                  const SectionRegions &           regions,
                  const std::array<double, 2> &    spacing)
{
  for (auto & d : discs)
  {
    d.Region = regions.Nearest(d.Disc.Centre[0], d.Disc.Centre[1], spacing);
  }
}

void
SetAlignmentPriors(std::vector<CorrespondingDisc> & discs, const std::vector<RegionMatch> & matches, bool towardsB)
{
  for (auto & d : discs)
  {
    d.Prior = section_math::Vec3{};
    for (const auto & m : matches)
    {
      if ((towardsB ? m.RegionA : m.RegionB) == d.Region && d.Region >= 0)
      {
        d.Prior = towardsB ? m.Translation : (m.Translation * -1.0);
      }
    }
  }
}

namespace
{
/** The matching of MatchRegions, its tests as methods over the state they share: B's regions
 * in A's pixel coordinates (centroids, and pixel sets as offsets from the centroid, made for
 * the regions the tests reach). */
class RegionMatcher
{
public:
  RegionMatcher(const CrossSection &              sectionA,
                const SectionRegions &            regionsA,
                const CrossSection &              sectionB,
                const SectionRegions &            regionsB,
                const RegionAlignmentParameters & parameters)
    : m_SectionA(sectionA)
    , m_RegionsA(regionsA)
    , m_SectionB(sectionB)
    , m_RegionsB(regionsB)
    , m_Parameters(parameters)
    , m_PoseA(sectionA.GetPose())
    , m_Geometry(sectionA.GetPose(), sectionB.GetPose())
    , m_CentroidB(regionsB.Regions.size())
    , m_PixelSetsB(regionsB.Regions.size())
    , m_MadeB(regionsB.Regions.size(), 0)
    , m_Pixel(std::max(m_PoseA.Spacing[0], m_PoseA.Spacing[1]))
  {
    for (std::size_t b = 0; b < m_CentroidB.size(); ++b)
    {
      const auto & r = regionsB.Regions[b];
      m_Geometry.BToA(r.Centroid[0], r.Centroid[1], m_CentroidB[b][0], m_CentroidB[b][1]);
    }
  }

  /** Each region of A with its alike partner in B, unambiguous both ways, that it does not
   * already overlap much, where a translation aligns their distance maps clearly better. */
  std::vector<RegionMatch>
  Match()
  {
    const std::size_t                     nA = m_RegionsA.Regions.size(), nB = m_RegionsB.Regions.size();
    std::vector<std::vector<std::size_t>> nearA(nA), nearB(nB);
    for (std::size_t a = 0; a < nA; ++a)
    {
      nearA[a] = this->Competitors(a, true);
    }
    for (std::size_t b = 0; b < nB; ++b)
    {
      nearB[b] = this->Competitors(b, false);
    }
    // A region's claim: its only competitor, when that one is alike. takenA[b] counts the regions
    // of A that claim region b of B; takenB[a] those of B that claim region a of A.
    std::vector<int> takenA(nB, 0), takenB(nA, 0);
    for (std::size_t a = 0; a < nA; ++a)
    {
      if (nearA[a].size() == 1 && this->Alike(a, nearA[a][0]))
      {
        ++takenA[nearA[a][0]];
      }
    }
    for (std::size_t b = 0; b < nB; ++b)
    {
      if (nearB[b].size() == 1 && this->Alike(nearB[b][0], b))
      {
        ++takenB[nearB[b][0]];
      }
    }
    // One side of a pair holds where the region has no other competitor, or where every other
    // competitor is claimed by another region of its own section and the partner by none (a
    // region with several competitors claims nothing itself): two tubes side by side that move
    // by half their spacing each face both tubes of the other section at the same distance, and
    // the outer one of each section settles the inner one.
    auto holds = [](const std::vector<std::size_t> & near, std::size_t partner, const std::vector<int> & taken) {
      if (near.size() == 1)
      {
        return near[0] == partner;
      }
      return std::find(near.begin(), near.end(), partner) != near.end() && taken[partner] == 0 &&
             std::all_of(near.begin(), near.end(), [&](std::size_t o) { return o == partner || taken[o] > 0; });
    };
    std::vector<RegionMatch> matches;
    for (std::size_t a = 0; a < nA; ++a)
    {
      for (const std::size_t b : nearA[a])
      {
        if (!holds(nearA[a], b, takenA) || !holds(nearB[b], a, takenB) || !this->Alike(a, b))
        {
          continue;
        }
        RegionMatch m;
        if (this->OverlapAsTheyLie(a, b) < m_Parameters.MaximumOverlapForPrior && this->Align(a, b, m))
        {
          matches.push_back(m);
        }
        break; // a region of A has one partner at most
      }
    }
    return matches;
  }

private:
  /** A pixel of a region: its distance, and its projection onto the other section. */
  struct PixelSample
  {
    double Value, I, J;
  };

  const PixelSet &
  PixelsB(std::size_t b)
  {
    if (!m_MadeB[b])
    {
      const auto &                     r = m_RegionsB.Regions[b];
      std::vector<std::array<long, 2>> offsets;
      offsets.reserve(r.Pixels.size());
      for (const auto & p : r.Pixels)
      {
        double ai, aj;
        m_Geometry.BToA(static_cast<double>(p[0]), static_cast<double>(p[1]), ai, aj);
        offsets.push_back({ std::lround(ai - m_CentroidB[b][0]), std::lround(aj - m_CentroidB[b][1]) });
      }
      m_PixelSetsB[b] = PixelSet(offsets);
      m_MadeB[b] = 1;
    }
    return m_PixelSetsB[b];
  }

  /** The distance of the centroids of region a of A and region b of B (mm, in A's plane). */
  double
  Distance(std::size_t a, std::size_t b) const
  {
    const double dx = (m_CentroidB[b][0] - m_RegionsA.Regions[a].Centroid[0]) * m_PoseA.Spacing[0];
    const double dy = (m_CentroidB[b][1] - m_RegionsA.Regions[a].Centroid[1]) * m_PoseA.Spacing[1];
    return std::sqrt(dx * dx + dy * dy);
  }

  /** The overlap of a region of A with a region of B as they lie (B projected onto A), as a
   * fraction of the larger. */
  double
  OverlapAsTheyLie(std::size_t a, std::size_t b)
  {
    const auto &     ra = m_RegionsA.Regions[a];
    const PixelSet & setB = this->PixelsB(b);
    std::size_t      overlap = 0;
    const long       ox = std::lround(m_CentroidB[b][0]), oy = std::lround(m_CentroidB[b][1]);
    const double     fx = m_CentroidB[b][0] - static_cast<double>(ox), fy = m_CentroidB[b][1] - static_cast<double>(oy);
    for (const auto & p : ra.Pixels)
    {
      const std::array<long, 2> key{ std::lround(static_cast<double>(p[0]) - static_cast<double>(ox) - fx),
                                     std::lround(static_cast<double>(p[1]) - static_cast<double>(oy) - fy) };
      overlap += setB.Contains(key);
    }
    return static_cast<double>(overlap) / static_cast<double>(std::max(ra.Pixels.size(), setB.Size()));
  }

  /** Same structure, compatible areas, and the smaller mostly inside the larger once their
   * centroids coincide. */
  bool
  Alike(std::size_t a, std::size_t b)
  {
    const auto & ra = m_RegionsA.Regions[a];
    const auto & rb = m_RegionsB.Regions[b];
    if (ra.StructureLabel && rb.StructureLabel && ra.StructureLabel != rb.StructureLabel)
    {
      return false;
    }
    const double     areaA = static_cast<double>(ra.Pixels.size());
    const PixelSet & setB = this->PixelsB(b);
    const double     areaB = static_cast<double>(setB.Size());
    if (areaA > m_Parameters.MaximumAreaRatio * areaB || areaB > m_Parameters.MaximumAreaRatio * areaA)
    {
      return false;
    }
    std::size_t overlap = 0;
    for (const auto & p : ra.Pixels)
    {
      const std::array<long, 2> key{ std::lround(static_cast<double>(p[0]) - ra.Centroid[0]),
                                     std::lround(static_cast<double>(p[1]) - ra.Centroid[1]) };
      overlap += setB.Contains(key);
    }
    return static_cast<double>(overlap) >= m_Parameters.MinimumAlignedOverlap * std::min(areaA, areaB);
  }

  /** The regions of the other section that compete to be a region's partner (of A if fromA):
   * those nearer than AmbiguityRatio times the nearest's distance plus a pixel, the nearest
   * first. One competitor: the nearest is unambiguous. */
  std::vector<std::size_t>
  Competitors(std::size_t self, bool fromA) const
  {
    const std::size_t        n = fromA ? m_RegionsB.Regions.size() : m_RegionsA.Regions.size();
    std::vector<std::size_t> near;
    if (n == 0)
    {
      return near;
    }
    std::vector<double> d(n);
    std::size_t         best = 0;
    for (std::size_t o = 0; o < n; ++o)
    {
      d[o] = fromA ? this->Distance(self, o) : this->Distance(o, self);
      if (d[o] < d[best])
      {
        best = o;
      }
    }
    near.push_back(best);
    const double reach = m_Parameters.AmbiguityRatio * d[best] + m_Pixel;
    for (std::size_t o = 0; o < n; ++o)
    {
      if (o != best && d[o] < reach)
      {
        near.push_back(o);
      }
    }
    return near;
  }

  /** The translation (pixels of A, from the centroids') that best aligns the distance maps
   * of the pair; false unless it aligns them clearly better than no translation. */
  bool
  Align(std::size_t a, std::size_t b, RegionMatch & match) const
  {
    // Disagreement of the two distance maps over both regions with B moved by (ti, tj) pixels
    // of A: |D_A(p) - D_B(p + t)| on A's pixels, |D_B(q) - D_A(q - t)| on B's. What does not
    // depend on t is computed once: each pixel's own distance, and its projection (affine, so
    // p + t projects to the projection of p plus the projection's steps times t).
    const auto &             ra = m_RegionsA.Regions[a];
    const auto &             rb = m_RegionsB.Regions[b];
    std::vector<PixelSample> onA(ra.Pixels.size()), onB(rb.Pixels.size());
    for (std::size_t k = 0; k < ra.Pixels.size(); ++k)
    {
      const double i = static_cast<double>(ra.Pixels[k][0]), j = static_cast<double>(ra.Pixels[k][1]);
      m_Geometry.AToB(i, j, onA[k].I, onA[k].J);
      onA[k].Value = m_SectionA.Sample(i, j);
    }
    for (std::size_t k = 0; k < rb.Pixels.size(); ++k)
    {
      const double i = static_cast<double>(rb.Pixels[k][0]), j = static_cast<double>(rb.Pixels[k][1]);
      m_Geometry.BToA(i, j, onB[k].I, onB[k].J);
      onB[k].Value = m_SectionB.Sample(i, j);
    }
    const auto   projection = m_Geometry.AToBSteps();
    auto         cost = [&](double ti, double tj) { return this->Cost(onA, onB, projection, ti, tj); };
    const double ti0 = m_CentroidB[b][0] - ra.Centroid[0];
    const double tj0 = m_CentroidB[b][1] - ra.Centroid[1];
    double       ti, tj;
    const double best = SearchTranslation(cost, ti0, tj0, ti, tj);
    if (!(best < m_Parameters.MinimumImprovement * cost(0.0, 0.0)))
    {
      return false;
    }
    match.RegionA = static_cast<int>(a);
    match.RegionB = static_cast<int>(b);
    match.Translation = SectionPairGeometry::ToPhysicalVector(m_PoseA, ti, tj);
    return true;
  }

  /** The mean disagreement on A's pixels plus that on B's, B moved by (ti, tj) pixels of A. */
  template <typename TSteps>
  double
  Cost(const std::vector<PixelSample> & onA,
       const std::vector<PixelSample> & onB,
       const TSteps &                   projection,
       double                           ti,
       double                           tj) const
  {
    const auto & stepI = projection.StepI;
    const auto & stepJ = projection.StepJ;
    const double bi = ti * stepI[0] + tj * stepJ[0], bj = ti * stepI[1] + tj * stepJ[1];
    double       sum = 0.0;
    for (const auto & s : onA)
    {
      sum += std::abs(s.Value - m_SectionB.Sample(s.I + bi, s.J + bj)) / static_cast<double>(onA.size());
    }
    for (const auto & s : onB)
    {
      sum += std::abs(s.Value - m_SectionA.Sample(s.I - ti, s.J - tj)) / static_cast<double>(onB.size());
    }
    return sum;
  }

  /** Local search from (ti0, tj0) on a quarter-pixel lattice, by steps of 1, 1/2 and 1/4
   * pixel, each lattice point's cost computed once: the best translation and its cost. */
  template <typename TCost>
  static double
  SearchTranslation(TCost && cost, double ti0, double tj0, double & ti, double & tj)
  {
    std::map<std::pair<long, long>, double> costs;
    auto                                    costAt = [&](long qi, long qj) {
      const auto it = costs.find({ qi, qj });
      if (it != costs.end())
      {
        return it->second;
      }
      const double c = cost(ti0 + 0.25 * static_cast<double>(qi), tj0 + 0.25 * static_cast<double>(qj));
      costs.emplace(std::make_pair(qi, qj), c);
      return c;
    };
    long   qi = 0, qj = 0;
    double best = costAt(0, 0);
    for (long step = 4; step >= 1; step /= 2)
    {
      for (bool moved = true; moved;)
      {
        moved = false;
        for (const auto & d : { std::array<long, 2>{ 1, 0 },
                                std::array<long, 2>{ -1, 0 },
                                std::array<long, 2>{ 0, 1 },
                                std::array<long, 2>{ 0, -1 } })
        {
          const double c = costAt(qi + step * d[0], qj + step * d[1]);
          if (c < best - 1e-9)
          {
            best = c;
            qi += step * d[0];
            qj += step * d[1];
            moved = true;
          }
        }
      }
    }
    ti = ti0 + 0.25 * static_cast<double>(qi);
    tj = tj0 + 0.25 * static_cast<double>(qj);
    return best;
  }

  const CrossSection &               m_SectionA;
  const SectionRegions &             m_RegionsA;
  const CrossSection &               m_SectionB;
  const SectionRegions &             m_RegionsB;
  const RegionAlignmentParameters &  m_Parameters;
  const SectionPose &                m_PoseA;
  const SectionPairGeometry          m_Geometry;
  std::vector<std::array<double, 2>> m_CentroidB;
  std::vector<PixelSet>              m_PixelSetsB;
  std::vector<char>                  m_MadeB;
  const double                       m_Pixel;
};
} // namespace

std::vector<RegionMatch>
MatchRegions(const CrossSection &              sectionA,
             const SectionRegions &            regionsA,
             const CrossSection &              sectionB,
             const SectionRegions &            regionsB,
             const RegionAlignmentParameters & parameters)
{
  if (regionsA.Regions.empty() || regionsB.Regions.empty())
  {
    return {};
  }
  return RegionMatcher(sectionA, regionsA, sectionB, regionsB, parameters).Match();
}

} // namespace dgi
