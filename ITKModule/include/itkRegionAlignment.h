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

namespace dgi
{

/** A connected region (8-connected pixels inside the object) of a section. */
struct SectionRegion
{
  std::vector<std::array<std::size_t, 2>> Pixels; // section-grid pixel coordinates
  double                                  Centroid[2]{ 0.0, 0.0 };
  double                                  Lo[2]{ 0.0, 0.0 }; // bounding box, pixel coordinates
  double                                  Hi[2]{ 0.0, 0.0 };
  /** The most frequent label of the region's pixels in a multi-label map (0: unknown). Regions
   * of two different labels are not matched (as for discs: different structures
   * are not one object moving). */
  unsigned int StructureLabel{ 0 };
};

/** The connected regions of a section (inside: signed distance > 0) and the region label of
 * every pixel of the object's bounding box (-1 outside; LabelAt is -1 beyond the box too). */
struct SectionRegions
{
  std::vector<SectionRegion> Regions;
  std::vector<int>           Label; // over the object's bounding box, BoxIndex and BoxSize (grid pixels)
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
  Nearest(double i, double j, const std::array<double, 2> & spacing) const;
};

/** The connected regions (8-connected) of a section's object pixels. */
SectionRegions
FindSectionRegions(const CrossSection & section);

/** Parameters of the region matching of the alignment extension. */
struct RegionAlignmentParameters
{
  /** Two regions can match only if their areas differ by less than this factor... */
  double MaximumAreaRatio{ 20.0 };
  /** ...and, once their centroids coincide, at least this fraction of the smaller one lies in
   * the larger (a tube's thin end still matches the tube). */
  double MinimumAlignedOverlap{ 0.5 };
  /** A match must be unambiguous: every other region of the other section nearer than this
   * many times the nearest's distance (plus one pixel) competes, and a region with competitors
   * matches only where each competitor but its partner is claimed by another region of its own
   * section (whose own nearest it is, unambiguously) and its partner by none. Two tubes side by
   * side that move by half their spacing pair up that way; branchings, where one region faces
   * two alike at the same distance, keep no prior and rely on the discs. */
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
  explicit PixelSet(const std::vector<std::array<long, 2>> & offsets);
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
  section_math::Vec3 Translation{};
};

/** Region-level alignment of two neighbouring sections (an extension beyond the paper): each
 * region of A is matched with the region of B that has a compatible area and shape (the smaller
 * mostly inside the larger once their centroids are aligned), is unambiguously its partner both ways (nearer than any
 * other region of B, or than every other that a region of A claims; RegionAlignmentParameters::AmbiguityRatio), and
 * does not already overlap it much. The translation that best aligns the
 * pair's distance maps (from the centroids' translation) is the prior that the disc correspondences then refine
 * locally; it is dropped unless it aligns them clearly better than no translation. */
std::vector<RegionMatch>
MatchRegions(const CrossSection &              sectionA,
             const SectionRegions &            regionsA,
             const CrossSection &              sectionB,
             const SectionRegions &            regionsB,
             const RegionAlignmentParameters & parameters = RegionAlignmentParameters());

/** The pairs of regions of two neighbouring sections that are one body as they lie (for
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
              double                 minimumOverlap);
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

/** The loose islands of a pair of sections and the pixels near them, on both sections. An
 * island is a small piece of one section's object (at most `maximumPixels` pixels), thinner
 * than the maximal discs' minimum radius (no pixel deeper than `thinDepth`, physical), that no
 * region match places (`matches`, the aligned method's; may be empty) and that lies, projected
 * along the plain direction, wholly outside the other section's object: a region of its own,
 * or a bit that hangs from a body by a corner only (its own 4-connected piece of the object;
 * the 3-D result's pieces are face-connected). Neither a disc of its own (a small one at most)
 * nor a match says where such a fragment goes, so the correspondence around it is the field of
 * the bodies nearby, which carries it away from them. In a thin structure cut by the sections
 * (a skull's bone) the island is a bit of the body that the section cuts where the bone bends
 * out of the plane, and the plain interpolation joins it to its neighbours as it lies.
 * InterpolatedLabelFunction takes the plain ray's value where it is larger within
 * `reachPixels` pixels of an island (Near). Not islands (doc/methods.md, "Loose islands"):
 * long thin regions (the section lines of an oblique sheet, 19-101 pixels on the thin oblique
 * sheet phantom, move with the sheet), and pieces that meet the other section's object (a
 * label of a few voxels drawn on one slice of an atlas ends there; the plain ray would carry
 * it through the gap inside the other section's object). */
class LooseIslands
{
public:
  LooseIslands() = default;
  LooseIslands(const CrossSection &             sectionA,
               const SectionRegions &           regionsA,
               const CrossSection &             sectionB,
               const SectionRegions &           regionsB,
               const std::vector<RegionMatch> & matches,
               double                           thinDepth,
               std::size_t                      maximumPixels,
               long                             reachPixels);
  /** True if the plain ray's point (ai, aj) on A or (bi, bj) on B lies near an island of its
   * section. */
  bool
  Near(double ai, double aj, double bi, double bj) const
  {
    return m_Sides[0].Near(ai, aj) || m_Sides[1].Near(bi, bj);
  }
  bool
  IsEmpty() const
  {
    return m_Sides[0].Bits.empty() && m_Sides[1].Bits.empty();
  }
  /** The number of islands on A (side 0) or B (side 1). */
  std::size_t
  Count(int side) const
  {
    return m_Sides[side].Islands;
  }

private:
  struct Side
  {
    std::array<long, 2>        Lo{ { 0, 0 } };
    long                       Width{ 0 }, Height{ 0 };
    std::vector<unsigned char> Bits; // over [Lo, Lo + (Width, Height)), section pixels
    std::size_t                Islands{ 0 };
    bool
    Near(double i, double j) const
    {
      if (Bits.empty())
      {
        return false;
      }
      const long x = std::lround(i) - Lo[0], y = std::lround(j) - Lo[1];
      return x >= 0 && y >= 0 && x < Width && y < Height && Bits[static_cast<std::size_t>(x + y * Width)] != 0;
    }
  };
  static Side
                      Find(const CrossSection &             self,
                           const SectionRegions &           regions,
                           const CrossSection &             other,
                           const SectionRegions &           otherRegions,
                           const std::vector<RegionMatch> & matches,
                           bool                             selfIsA,
                           double                           thinDepth,
                           std::size_t                      maximumPixels,
                           long                             reachPixels);
  std::array<Side, 2> m_Sides;
};

/** The region of every disc of a section, once per section (the same for both of its
 * pairs): the region it lies in (internal discs) or is nearest to (external discs). */
void
AssignDiscRegions(std::vector<CorrespondingDisc> & discs,
                  const SectionRegions &           regions,
                  const std::array<double, 2> &    spacing);

/** Sets the prior of every disc: the translation of the matched region of the disc's region
 * (AssignDiscRegions), towards the other section; zero where that region has no match.
 * `towardsB` is false for B's discs (the prior then points towards A). */
void
SetAlignmentPriors(std::vector<CorrespondingDisc> & discs, const std::vector<RegionMatch> & matches, bool towardsB);

} // namespace dgi

#endif
