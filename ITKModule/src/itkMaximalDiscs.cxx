/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkMaximalDiscs.h"

#include <algorithm>
#include <cmath>

namespace dgi
{
namespace
{
/** Whether box pixel (i, j), whose radius in the field of its kind is r, is a ridge of that
 * field: no neighbour of the chamfer mask reaches r plus the kept share of the step. Beyond
 * the box the far-point rule holds: the neighbour is one step farther from the boundary on the
 * outside, one step nearer on the inside. */
bool
IsRidge(const CrossSection &     section,
        const ChamferMetric<2> & metric,
        std::size_t              i,
        std::size_t              j,
        double                   r,
        bool                     internal,
        double                   keep)
{
  const auto & size = section.GetBoxSize();
  for (const auto & step : metric.GetSteps())
  {
    const long ni = static_cast<long>(i) + step.offset[0];
    const long nj = static_cast<long>(j) + step.offset[1];
    double     q;
    if (ni < 0 || nj < 0 || ni >= static_cast<long>(size[0]) || nj >= static_cast<long>(size[1]))
    {
      q = r + (internal ? -step.weight : step.weight);
    }
    else
    {
      const double nv = section.GetBoxValue(static_cast<std::size_t>(ni), static_cast<std::size_t>(nj));
      q = internal ? nv : -nv;
    }
    if (q >= r + keep * step.weight - 1e-6 * step.weight)
    {
      return false;
    }
  }
  return true;
}

/** The ridge pixels of the section's box as candidate discs, internal ones in `candidates[0]`
 * and external ones (within the object's bounding box) in `candidates[1]`, in raster order. */
void
FindCandidates(const CrossSection &                      section,
               const MaximalDiscParameters &             parameters,
               const ChamferMetric<2> &                  metric,
               std::array<std::vector<MaximalDisc>, 2> & candidates)
{
  const auto & size = section.GetBoxSize();
  const auto & index = section.GetBoxIndex();
  // The object's bounding box (box coordinates), where external discs are gathered.
  std::array<std::size_t, 2> lo, hi;
  section.GetObjectBox(lo, hi);
  const double keep = 1.0 - parameters.RidgeTolerance;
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
      if (IsRidge(section, metric, i, j, r, internal, keep))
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
}

/** Drops the external candidates larger than MaximumExternalRadiusRatio times the largest
 * internal one (no limit where the ratio is not positive). */
void
LimitExternalRadius(const MaximalDiscParameters & parameters, std::array<std::vector<MaximalDisc>, 2> & candidates)
{
  if (!(parameters.MaximumExternalRadiusRatio > 0.0))
  {
    return;
  }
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

/** Appends to `discs` the candidates of one kind, in decreasing radius, whose centre no disc
 * of that kind kept before covers. Discs below the minimum radius are kept only where no kept
 * disc is near (within its coverage plus twice the minimum radius): a region too small for any
 * larger disc, such as a tube's thin end, still gets one disc and so can correspond. */
void
SelectUncovered(std::vector<MaximalDisc> &    list,
                const MaximalDiscParameters & parameters,
                const std::array<double, 2> & spacing,
                double                        minimumRadius,
                std::vector<MaximalDisc> &    discs)
{
  std::stable_sort(
    list.begin(), list.end(), [](const MaximalDisc & a, const MaximalDisc & b) { return a.Radius > b.Radius; });
  const std::size_t first = discs.size();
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
} // namespace

std::vector<MaximalDisc>
ExtractMaximalDiscs(const CrossSection & section, const MaximalDiscParameters & parameters)
{
  std::vector<MaximalDisc> discs;
  if (section.IsEmpty())
  {
    return discs;
  }
  const auto &           spacing = section.GetPose().Spacing;
  const ChamferMetric<2> metric(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, spacing);
  const double           minimumRadius = parameters.MinimumRadiusPixels * std::min(spacing[0], spacing[1]);
  // Candidates per kind, kept per thread from one section to the next (as the band pixels of
  // the correspondence: fewer first touches of new pages).
  thread_local std::array<std::vector<MaximalDisc>, 2> candidates;
  FindCandidates(section, parameters, metric, candidates);
  LimitExternalRadius(parameters, candidates);
  for (auto & list : candidates)
  {
    SelectUncovered(list, parameters, spacing, minimumRadius, discs);
  }
  return discs;
}

} // namespace dgi
