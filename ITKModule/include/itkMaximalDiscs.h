/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMaximalDiscs_h
#define itkMaximalDiscs_h

#include "itkCrossSection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace dgi
{

/** A maximal disc of a cross-section (paper 3.2.3): its centre in pixel coordinates of the
 * section grid, its radius in mm (the signed distance at the centre for an internal disc, its
 * negation for an external one). */
struct MaximalDisc
{
  double Centre[2]{ 0.0, 0.0 };
  double Radius{ 0.0 };
  bool   Internal{ true };
};

/** Parameters of the disc selection rule. The paper uses "a sub-set of the peaks and ridges"
 * of the distance transform and defers the rule to another paper; this rule keeps large,
 * well-spread discs and drops those that pixelation and far gaps create (doc/methods.md). */
struct MaximalDiscParameters
{
  /** Candidates with a radius below this many pixels (of the finer spacing) are dropped: the
   * half-pixel discs of a pixelated boundary dilute the correspondence. */
  double MinimumRadiusPixels{ 1.0 };
  /** A candidate is kept only if its centre lies outside CoverageFactor x radius of every disc
   * kept so far (candidates taken in decreasing radius). */
  double CoverageFactor{ 1.0 };
  /** Extract external discs (troughs and valleys of the distance: gaps, holes, concavities). */
  bool External{ true };
  /** Ridge test: a candidate must stay below every neighbour's disc by this fraction of the
   * step between them, DT(q) < DT(p) + (1 - RidgeTolerance) w(p, q). 0 is the plain maximal-disc
   * test; the default 0.5 drops the spurious ridges that the chamfer metric draws between the
   * seeds of a pixelated boundary (radial lines of ever larger external discs). */
  double RidgeTolerance{ 0.5 };
  /** External discs larger than this multiple of the section's largest internal disc are
   * dropped: a wide gap between far-apart objects says nothing about how they correspond, and
   * its huge discs, which move a lot between sections, would drag the contours' correspondence
   * (equation 4 gives external discs half the weight on the contour). Gaps, holes and
   * concavities of the objects' own scale are kept. 0 keeps all. The default 1.5 drops the
   * disc of a bay between two processes of a bone, which is about that much larger than the
   * bone's own discs and would drag the whole bone (doc/methods.md, "Maximal discs"). */
  double MaximumExternalRadiusRatio{ 1.5 };
};

/** Maximal discs of a section's signed distance field.
 *
 * Candidates: centres of maximal discs of the chamfer transform, pixels p with no neighbour q
 * such that DT(q) >= DT(p) + w(p, q) (the disc at q would contain the disc at p), with the ridge
 * tolerance of MaximalDiscParameters. Internal discs come from the positive part, external
 * discs from the negated negative part. External discs are gathered within the bounding box of
 * the section's object (reading "limited by the size of the distance transformed
 * area": gaps, holes and concavities lie inside it). Pixels outside the section's box take the
 * far-point rule, under which no border pixel is ever a candidate: the corners do not become
 * huge external discs (notes, lesson 6).
 * Selection: candidates in decreasing radius, each kept when its centre is not covered by a
 * disc already kept (MaximalDiscParameters). Internal and external discs are selected
 * separately. An empty section has no discs. */
inline std::vector<MaximalDisc>
ExtractMaximalDiscs(const CrossSection & section, const MaximalDiscParameters & parameters = MaximalDiscParameters())
{
  std::vector<MaximalDisc> discs;
  if (section.IsEmpty())
  {
    return discs;
  }
  const auto &           size = section.GetBoxSize();
  const auto &           index = section.GetBoxIndex();
  const auto &           spacing = section.GetPose().Spacing;
  const ChamferMetric<2> metric(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, spacing);
  const double           minimumRadius = parameters.MinimumRadiusPixels * std::min(spacing[0], spacing[1]);

  // The object's bounding box (box coordinates), where external discs are gathered.
  std::array<std::size_t, 2> lo, hi;
  section.GetObjectBox(lo, hi);
  const double keep = 1.0 - parameters.RidgeTolerance;
  // Candidates per kind, kept per thread from one section to the next (as BandScratch:
  // fewer first touches of new pages).
  thread_local std::array<std::vector<MaximalDisc>, 2> candidates;
  candidates[0].clear();
  candidates[1].clear();
  for (std::size_t j = 0; j < size[1]; ++j)
  {
    for (std::size_t i = 0; i < size[0]; ++i)
    {
      const double v = section.GetBoxValue(i, j);
      const bool   internal = v > 0.0;
      if (!internal && (!parameters.External || i < lo[0] || j < lo[1] || i >= hi[0] || j >= hi[1]))
      {
        continue;
      }
      const double r = internal ? v : -v; // radius in the field of this disc's kind
      bool         maximal = true;
      for (const auto & step : metric.GetSteps())
      {
        const long ni = static_cast<long>(i) + step.offset[0];
        const long nj = static_cast<long>(j) + step.offset[1];
        double     q;
        if (ni < 0 || nj < 0 || ni >= static_cast<long>(size[0]) || nj >= static_cast<long>(size[1]))
        {
          // Far-point rule: the neighbour beyond the box is one step farther from the boundary
          // on the outside, one step nearer on the inside.
          q = r + (internal ? -step.weight : step.weight);
        }
        else
        {
          const double nv = section.GetBoxValue(static_cast<std::size_t>(ni), static_cast<std::size_t>(nj));
          q = internal ? nv : -nv;
        }
        if (q >= r + keep * step.weight - 1e-6 * step.weight)
        {
          maximal = false;
          break;
        }
      }
      if (maximal)
      {
        MaximalDisc d;
        d.Centre[0] = static_cast<double>(i + index[0]);
        d.Centre[1] = static_cast<double>(j + index[1]);
        d.Radius = r;
        d.Internal = internal;
        candidates[internal ? 0 : 1].push_back(d);
      }
    }
  }
  if (parameters.MaximumExternalRadiusRatio > 0.0)
  {
    double largest = 0.0;
    for (const auto & c : candidates[0])
    {
      largest = std::max(largest, c.Radius);
    }
    const double limit = parameters.MaximumExternalRadiusRatio * largest;
    auto &       external = candidates[1];
    external.erase(
      std::remove_if(external.begin(), external.end(), [limit](const MaximalDisc & d) { return d.Radius > limit; }),
      external.end());
  }
  for (auto & list : candidates)
  {
    std::stable_sort(
      list.begin(), list.end(), [](const MaximalDisc & a, const MaximalDisc & b) { return a.Radius > b.Radius; });
    const std::size_t first = discs.size();
    // Discs below the minimum radius are kept only where no kept disc is near (within its
    // coverage plus twice the minimum radius): a region too small for any larger disc, such as
    // a tube's thin end, still gets one disc and so can correspond.
    for (const auto & c : list)
    {
      const bool small = c.Radius < minimumRadius;
      bool       covered = false;
      for (std::size_t k = first; k < discs.size() && !covered; ++k)
      {
        const double dx = (c.Centre[0] - discs[k].Centre[0]) * spacing[0];
        const double dy = (c.Centre[1] - discs[k].Centre[1]) * spacing[1];
        const double reach = parameters.CoverageFactor * discs[k].Radius + (small ? 2.0 * minimumRadius : 0.0);
        // The square root only near the edge of the reach (the test is sqrt < reach; for
        // speed: most candidates are far from most discs).
        const double squared = dx * dx + dy * dy;
        const double reach2 = reach * reach;
        covered = squared > reach2 * (1.0 + 1e-9)   ? false
                  : squared < reach2 * (1.0 - 1e-9) ? reach > 0.0
                                                    : std::sqrt(squared) < reach;
      }
      if (!covered)
      {
        discs.push_back(c);
      }
    }
  }
  return discs;
}

} // namespace dgi

#endif
