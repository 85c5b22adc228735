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
std::vector<MaximalDisc>
ExtractMaximalDiscs(const CrossSection & section, const MaximalDiscParameters & parameters = MaximalDiscParameters());

} // namespace dgi

#endif
