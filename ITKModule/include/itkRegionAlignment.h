/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkRegionAlignment_h
#define itkRegionAlignment_h

#include "itkDiscCorrespondence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace itk
{

/** A connected region (8-connected pixels inside the object) of a section. */
struct SectionRegion
{
  std::vector<std::array<std::size_t, 2>> Pixels; // section-grid pixel coordinates
  double                                  Centroid[2]{ 0.0, 0.0 };
  double                                  Lo[2]{ 0.0, 0.0 }; // bounding box, pixel coordinates
  double                                  Hi[2]{ 0.0, 0.0 };
  /** The most frequent label of the region's pixels in a multi-label map (0: unknown). Regions
   * of two different labels are not matched (our choice, as for discs: different structures
   * are not one object moving). */
  unsigned int StructureLabel{ 0 };
};

/** The connected regions of a section (inside: signed distance > 0) and the region label of
 * every pixel of its box (-1 outside). */
struct SectionRegions
{
  std::vector<SectionRegion> Regions;
  std::vector<int>           Label; // over the section's box
  std::array<std::size_t, 2> BoxIndex{ { 0, 0 } };
  std::array<std::size_t, 2> BoxSize{ { 0, 0 } };

  int
  LabelAt(double i, double j) const
  {
    const long x = std::lround(i) - static_cast<long>(BoxIndex[0]);
    const long y = std::lround(j) - static_cast<long>(BoxIndex[1]);
    if (x < 0 || y < 0 || x >= static_cast<long>(BoxSize[0]) || y >= static_cast<long>(BoxSize[1]))
    {
      return -1;
    }
    return Label[static_cast<std::size_t>(x) + static_cast<std::size_t>(y) * BoxSize[0]];
  }

  /** The region nearest to a point (by the distance to its pixels), -1 if there is none. */
  int
  Nearest(double i, double j, const std::array<double, 2> & spacing) const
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
};

inline SectionRegions
FindSectionRegions(const CrossSection & section)
{
  SectionRegions result;
  result.BoxIndex = section.GetBoxIndex();
  result.BoxSize = section.GetBoxSize();
  const auto & size = result.BoxSize;
  result.Label.assign(size[0] * size[1], -1);
  if (section.IsEmpty())
  {
    return result;
  }
  // The stack and each region's pixels are gathered in per-thread buffers, and a region keeps
  // an exactly sized copy (ours, as BandScratch: growing each region's list afresh touched new
  // pages at every doubling).
  // The stack holds box coordinates (no division per pixel).
  thread_local std::vector<std::array<std::size_t, 2>> stack;
  thread_local std::vector<std::array<std::size_t, 2>> pixels;
  const float *                                        data = section.GetBoxData();
  for (std::size_t start = 0; start < result.Label.size(); ++start)
  {
    if (result.Label[start] >= 0 || !(data[start] > 0.0f))
    {
      continue;
    }
    const int     label = static_cast<int>(result.Regions.size());
    SectionRegion region;
    region.Lo[0] = region.Lo[1] = std::numeric_limits<double>::max();
    region.Hi[0] = region.Hi[1] = std::numeric_limits<double>::lowest();
    stack.assign(1, { start % size[0], start / size[0] });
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
          if (result.Label[q] < 0 && data[q] > 0.0f)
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
  return result;
}

/** Parameters of the region matching of the alignment extension (our choice). */
struct RegionAlignmentParameters
{
  /** Two regions can match only if their areas differ by less than this factor... */
  double MaximumAreaRatio{ 20.0 };
  /** ...and, once their centroids coincide, at least this fraction of the smaller one lies in
   * the larger (a tube's thin end still matches the tube). */
  double MinimumAlignedOverlap{ 0.5 };
  /** A match must be unambiguous: the second-nearest region of the other section must lie at
   * least this many times farther (plus one pixel) than the nearest. Branchings, where one
   * region faces two alike at the same distance, keep no prior and rely on the discs. */
  double AmbiguityRatio{ 1.5 };
  /** Regions that already overlap by this fraction of the larger one, as they lie, need no
   * prior: the disc correspondences handle them, and a prior would only add risk where shapes
   * change (branching vessels). The prior is for sections that overlap little or not at all. */
  double MaximumOverlapForPrior{ 0.5 };
  /** The translation is refined to align the two regions' distance maps best (least mean
   * absolute difference over both regions' pixels, from the centroids' translation by a local
   * search down to a quarter pixel), and kept only if it brings that difference below this
   * fraction of the difference without translation. */
  double MinimumImprovement{ 0.5 };
};

/** A set of integer pixel offsets, as a bitmap over their bounding box: the matching's
 * overlap counts look up every pixel of a region in it. */
class PixelSet
{
public:
  PixelSet() = default;
  explicit PixelSet(const std::vector<std::array<long, 2>> & offsets)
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
  /** The number of distinct offsets. */
  std::size_t
  Size() const
  {
    return m_Size;
  }
  bool
  Contains(const std::array<long, 2> & o) const
  {
    const long x = o[0] - m_Lo[0], y = o[1] - m_Lo[1];
    return x >= 0 && y >= 0 && x < m_Width && y < m_Height && m_Bits[static_cast<std::size_t>(x + y * m_Width)] != 0;
  }

private:
  std::array<long, 2>        m_Lo{ { 0, 0 } };
  long                       m_Width{ 0 }, m_Height{ 0 };
  std::vector<unsigned char> m_Bits;
  std::size_t                m_Size{ 0 };
};

/** A matched pair of regions and the translation (physical, A towards B) that aligns them. */
struct RegionMatch
{
  int                RegionA{ -1 };
  int                RegionB{ -1 };
  section_math::Vec3 Translation{ { 0.0, 0.0, 0.0 } };
};

/** Region-level alignment of two neighbouring sections (our extension beyond the paper): each
 * region of A is matched with the region of B that has a compatible area and shape (the smaller
 * mostly inside the larger once their centroids are aligned), is the nearest such region, is unambiguously nearer than
 * any other region of B, and reciprocally, and does not already overlap it much. The translation that best aligns the
 * pair's distance maps (from the centroids' translation) is the prior that the disc correspondences then refine
 * locally; it is dropped unless it aligns them clearly better than no translation. */
inline std::vector<RegionMatch>
MatchRegions(const CrossSection &              sectionA,
             const SectionRegions &            regionsA,
             const CrossSection &              sectionB,
             const SectionRegions &            regionsB,
             const RegionAlignmentParameters & parameters = RegionAlignmentParameters())
{
  std::vector<RegionMatch>  matches;
  const auto &              poseA = sectionA.GetPose();
  const auto &              poseB = sectionB.GetPose();
  const SectionPairGeometry geometry(poseA, poseB);
  const std::size_t         na = regionsA.Regions.size(), nb = regionsB.Regions.size();
  if (na == 0 || nb == 0)
  {
    return matches;
  }
  // B's regions in A's pixel coordinates: centroids, and each pixel (as offsets from the
  // centroid, made for the regions that the tests below reach).
  std::vector<std::array<double, 2>> centroidB(nb);
  for (std::size_t b = 0; b < nb; ++b)
  {
    const auto & r = regionsB.Regions[b];
    geometry.BToA(r.Centroid[0], r.Centroid[1], centroidB[b][0], centroidB[b][1]);
  }
  std::vector<PixelSet> pixelSetsB(nb);
  std::vector<char>     madeB(nb, 0);
  auto                  pixelsB = [&](std::size_t b) -> const PixelSet & {
    if (!madeB[b])
    {
      const auto &                     r = regionsB.Regions[b];
      std::vector<std::array<long, 2>> offsets;
      offsets.reserve(r.Pixels.size());
      for (const auto & p : r.Pixels)
      {
        double ai, aj;
        geometry.BToA(static_cast<double>(p[0]), static_cast<double>(p[1]), ai, aj);
        offsets.push_back({ std::lround(ai - centroidB[b][0]), std::lround(aj - centroidB[b][1]) });
      }
      pixelSetsB[b] = PixelSet(offsets);
      madeB[b] = 1;
    }
    return pixelSetsB[b];
  };
  auto distance = [&](std::size_t a, std::size_t b) {
    const double dx = (centroidB[b][0] - regionsA.Regions[a].Centroid[0]) * poseA.Spacing[0];
    const double dy = (centroidB[b][1] - regionsA.Regions[a].Centroid[1]) * poseA.Spacing[1];
    return std::sqrt(dx * dx + dy * dy);
  };
  // Overlap of a region of A with a region of B as they lie (B projected onto A).
  auto overlapAsTheyLie = [&](std::size_t a, std::size_t b) {
    const auto &     ra = regionsA.Regions[a];
    const PixelSet & setB = pixelsB(b);
    std::size_t      overlap = 0;
    const long       ox = std::lround(centroidB[b][0]), oy = std::lround(centroidB[b][1]);
    const double     fx = centroidB[b][0] - static_cast<double>(ox), fy = centroidB[b][1] - static_cast<double>(oy);
    for (const auto & p : ra.Pixels)
    {
      const std::array<long, 2> key{ std::lround(static_cast<double>(p[0]) - static_cast<double>(ox) - fx),
                                     std::lround(static_cast<double>(p[1]) - static_cast<double>(oy) - fy) };
      overlap += setB.Contains(key);
    }
    return static_cast<double>(overlap) / static_cast<double>(std::max(ra.Pixels.size(), setB.Size()));
  };
  auto alike = [&](std::size_t a, std::size_t b) {
    const auto & ra = regionsA.Regions[a];
    const auto & rb = regionsB.Regions[b];
    if (ra.StructureLabel && rb.StructureLabel && ra.StructureLabel != rb.StructureLabel)
    {
      return false;
    }
    const double     areaA = static_cast<double>(ra.Pixels.size());
    const PixelSet & setB = pixelsB(b);
    const double     areaB = static_cast<double>(setB.Size());
    if (areaA > parameters.MaximumAreaRatio * areaB || areaB > parameters.MaximumAreaRatio * areaA)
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
    return static_cast<double>(overlap) >= parameters.MinimumAlignedOverlap * std::min(areaA, areaB);
  };
  const double pixel = std::max(poseA.Spacing[0], poseA.Spacing[1]);
  // The unambiguous nearest partner of each region, from either side.
  auto partner = [&](std::size_t self, bool fromA) {
    const std::size_t n = fromA ? nb : na;
    int               best = -1;
    double            d1 = std::numeric_limits<double>::max(), d2 = std::numeric_limits<double>::max();
    for (std::size_t o = 0; o < n; ++o)
    {
      const double d = fromA ? distance(self, o) : distance(o, self);
      if (d < d1)
      {
        d2 = d1;
        d1 = d;
        best = static_cast<int>(o);
      }
      else if (d < d2)
      {
        d2 = d;
      }
    }
    if (best < 0 || d2 < parameters.AmbiguityRatio * d1 + pixel)
    {
      return -1;
    }
    const bool ok = fromA ? alike(self, static_cast<std::size_t>(best)) : alike(static_cast<std::size_t>(best), self);
    return ok ? best : -1;
  };
  for (std::size_t a = 0; a < na; ++a)
  {
    const int b = partner(a, true);
    if (b < 0 || partner(static_cast<std::size_t>(b), false) != static_cast<int>(a) ||
        overlapAsTheyLie(a, static_cast<std::size_t>(b)) >= parameters.MaximumOverlapForPrior)
    {
      continue;
    }
    // Disagreement of the two distance maps over both regions with B moved by (ti, tj) pixels
    // of A: |D_A(p) - D_B(p + t)| on A's pixels, |D_B(q) - D_A(q - t)| on B's. What does not
    // depend on t is computed once: each pixel's own distance, and its projection (affine, so
    // p + t projects to the projection of p plus the projection's steps times t).
    const auto & ra = regionsA.Regions[a];
    const auto & rb = regionsB.Regions[static_cast<std::size_t>(b)];
    const auto   projection = geometry.AToBSteps();
    const auto & stepI = projection.StepI;
    const auto & stepJ = projection.StepJ;
    struct PixelSample
    {
      double Value, I, J;
    };
    std::vector<PixelSample> onA(ra.Pixels.size()), onB(rb.Pixels.size());
    for (std::size_t k = 0; k < ra.Pixels.size(); ++k)
    {
      const double i = static_cast<double>(ra.Pixels[k][0]), j = static_cast<double>(ra.Pixels[k][1]);
      geometry.AToB(i, j, onA[k].I, onA[k].J);
      onA[k].Value = sectionA.Sample(i, j);
    }
    for (std::size_t k = 0; k < rb.Pixels.size(); ++k)
    {
      const double i = static_cast<double>(rb.Pixels[k][0]), j = static_cast<double>(rb.Pixels[k][1]);
      geometry.BToA(i, j, onB[k].I, onB[k].J);
      onB[k].Value = sectionB.Sample(i, j);
    }
    auto cost = [&](double ti, double tj) {
      const double bi = ti * stepI[0] + tj * stepJ[0], bj = ti * stepI[1] + tj * stepJ[1];
      double       sum = 0.0;
      for (const auto & s : onA)
      {
        sum += std::abs(s.Value - sectionB.Sample(s.I + bi, s.J + bj)) / static_cast<double>(onA.size());
      }
      for (const auto & s : onB)
      {
        sum += std::abs(s.Value - sectionA.Sample(s.I - ti, s.J - tj)) / static_cast<double>(onB.size());
      }
      return sum;
    };
    // Local search from the centroids' translation on a quarter-pixel lattice, by steps of 1,
    // 1/2 and 1/4 pixel; each lattice point's cost is computed once.
    const double                            ti0 = centroidB[b][0] - ra.Centroid[0];
    const double                            tj0 = centroidB[b][1] - ra.Centroid[1];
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
    const double ti = ti0 + 0.25 * static_cast<double>(qi);
    const double tj = tj0 + 0.25 * static_cast<double>(qj);
    if (!(best < parameters.MinimumImprovement * cost(0.0, 0.0)))
    {
      continue;
    }
    RegionMatch m;
    m.RegionA = static_cast<int>(a);
    m.RegionB = b;
    m.Translation = SectionPairGeometry::ToPhysicalVector(poseA, ti, tj);
    matches.push_back(m);
  }
  return matches;
}

/** The pairs of regions of two neighbouring sections that are one body as they lie (ours, for
 * InterpolationGuidance::KeepIntersection): of like structure (as MatchRegions), and
 * overlapping, A's pixels projected onto B, by at least `minimumOverlap` of the smaller. Two bodies side
 * by side whose sections each move towards the other's overlap a little (a lens); a body that
 * shrinks or grows between the sections overlaps itself mostly. */
class RegionPairs
{
public:
  RegionPairs() = default;
  RegionPairs(const CrossSection &   sectionA,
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
  /** True if region a of A and region b of B are one body. */
  bool
  Contains(int a, int b) const
  {
    return a >= 0 && b >= 0 && static_cast<std::size_t>(b) < m_NB &&
           std::binary_search(
             m_Keys.begin(), m_Keys.end(), Key(static_cast<std::size_t>(a), static_cast<std::size_t>(b), m_NB));
  }
  std::size_t
  Size() const
  {
    return m_Keys.size();
  }

private:
  static std::uint64_t
  Key(std::size_t a, std::size_t b, std::size_t nb)
  {
    return static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(nb) + static_cast<std::uint64_t>(b);
  }
  std::vector<std::uint64_t> m_Keys;
  std::size_t                m_NB{ 0 };
};

/** The region of every disc of a section, once per section (the same for both of its
 * pairs): the region it lies in (internal discs) or is nearest to (external discs). */
inline void
AssignDiscRegions(std::vector<CorrespondingDisc> & discs,
                  const SectionRegions &           regions,
                  const std::array<double, 2> &    spacing)
{
  for (auto & d : discs)
  {
    d.Region = regions.Nearest(d.Disc.Centre[0], d.Disc.Centre[1], spacing);
  }
}

/** Sets the prior of every disc: the translation of the matched region of the disc's region
 * (AssignDiscRegions), towards the other section; zero where that region has no match.
 * `towardsB` is false for B's discs (the prior then points towards A). */
inline void
SetAlignmentPriors(std::vector<CorrespondingDisc> & discs, const std::vector<RegionMatch> & matches, bool towardsB)
{
  for (auto & d : discs)
  {
    d.Prior = { 0.0, 0.0, 0.0 };
    for (const auto & m : matches)
    {
      if ((towardsB ? m.RegionA : m.RegionB) == d.Region && d.Region >= 0)
      {
        d.Prior = towardsB ? m.Translation : section_math::Scale(m.Translation, -1.0);
      }
    }
  }
}

} // namespace itk

#endif
