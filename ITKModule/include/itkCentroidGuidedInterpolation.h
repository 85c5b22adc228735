/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCentroidGuidedInterpolation_h
#define itkCentroidGuidedInterpolation_h

#include "itkRegionAlignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dgi
{

/** \class CentroidGuidedPair
 * \brief The centroid-guided baseline (paper section 4, after Herman et al. and Moseley et
 * al.) for one pair of neighbouring sections.
 *
 * Contours (8-connected regions) of the two sections are put in correspondence by overlap
 * (every overlapping pair corresponds, so a branching contour pairs with each branch); a
 * contour that overlaps none pairs with the nearest such contour of the other section when
 * that choice is reciprocal. The paper set correspondences by hand; here they are automatic, so
 * that the baseline runs on any map without a user. Each pair is interpolated on its own: the two contours' centroids
 * are aligned and their bounding boxes scaled to a common size (independently along each in-plane axis), the contours'
 * own signed distances are interpolated in that moving frame, and the results of all pairs are OR-ed (the maximum of
 * their distances). A contour without a partner is interpolated against an empty section. */
class CentroidGuidedPair
{
public:
  using Vec3 = section_math::Vec3;

  CentroidGuidedPair() = default;

  CentroidGuidedPair(const CrossSection &                             sectionA,
                     const CrossSection &                             sectionB,
                     itk::SignedChamferDistanceImageFilterEnums::Mask mask,
                     unsigned int                                     marginPixels = 2);

  std::size_t
  GetNumberOfPairs() const
  {
    return m_Pairs.size();
  }

  /** The interpolated distance at the point of a ray (A and B its points on the two planes,
   * T its fraction from A to B). */
  double
  Evaluate(const SectionPose & poseA, const SectionPose & poseB, const double A[2], const double B[2], double t) const
  {
    double best = -static_cast<double>(m_FarValue);
    for (const auto & p : m_Pairs)
    {
      // The moving frame: centroid and extent go linearly from A's contour to B's.
      const Vec3 qa = poseA.ToPhysical(A[0], A[1]);
      const Vec3 qb = poseB.ToPhysical(B[0], B[1]);
      const Vec3 centre = (p.A.Centroid * (1.0 - t)) + (p.B.Centroid * t);
      double     uA[2], uB[2];
      // Offsets of the point from the moving centroid, in each plane's own axes.
      const Vec3 ra = qa - ProjectOnto(poseA, centre);
      const Vec3 rb = qb - ProjectOnto(poseB, centre);
      for (unsigned int d = 0; d < 2; ++d)
      {
        const double extent = (1.0 - t) * p.A.Extent[d] + t * p.B.Extent[d];
        uA[d] = (poseA.Axis[d] * ra) / extent;
        uB[d] = (poseB.Axis[d] * rb) / extent;
      }
      double ai, aj, bi, bj;
      poseA.ToPixel(
        p.A.Centroid + ((poseA.Axis[0] * (uA[0] * p.A.Extent[0])) + (poseA.Axis[1] * (uA[1] * p.A.Extent[1]))), ai, aj);
      poseB.ToPixel(
        p.B.Centroid + ((poseB.Axis[0] * (uB[0] * p.B.Extent[0])) + (poseB.Axis[1] * (uB[1] * p.B.Extent[1]))), bi, bj);
      best = std::max(best, (1.0 - t) * p.A.Field.Sample(ai, aj) + t * p.B.Field.Sample(bi, bj));
    }
    for (const auto & c : m_AloneA)
    {
      best = std::max(best, (1.0 - t) * c.Field.Sample(A[0], A[1]) - t * m_FarValue);
    }
    for (const auto & c : m_AloneB)
    {
      best = std::max(best, -(1.0 - t) * m_FarValue + t * c.Field.Sample(B[0], B[1]));
    }
    return best;
  }

private:
  struct Contour
  {
    CrossSection Field;                 // the contour's own signed distance
    Vec3         Centroid;              // physical
    double       Extent[2]{ 0.0, 0.0 }; // bounding box, mm along the plane's axes
  };
  struct Pair
  {
    Contour A;
    Contour B;
  };

  /** The contours of a section: each region's own signed distance on its bounding box
   * grown by `marginPixels`, its centroid and its extent. */
  static std::vector<Contour>
  MakeContours(const CrossSection &                             section,
               const SectionRegions &                           regions,
               itk::SignedChamferDistanceImageFilterEnums::Mask mask,
               unsigned int                                     marginPixels);
  /** Every pair of contours that overlap (B's projected onto A), A's in increasing order and
   * then B's; marks the paired contours. */
  void
  PairOverlapping(const std::vector<Contour> &           ca,
                  const std::vector<Contour> &           cb,
                  const std::vector<std::vector<char>> & overlap,
                  std::vector<char> &                    pairedA,
                  std::vector<char> &                    pairedB);
  /** An unpaired contour of A with the nearest unpaired contour of B (centroid distance),
   * where that choice is reciprocal. */
  void
  PairNearestReciprocal(const std::vector<Contour> & ca,
                        const std::vector<Contour> & cb,
                        std::vector<char> &          pairedA,
                        std::vector<char> &          pairedB);

  static Vec3
  ProjectOnto(const SectionPose & pose, const Vec3 & x)
  {
    return x - (pose.Normal * pose.Height(x));
  }

  std::vector<Pair>    m_Pairs;
  std::vector<Contour> m_AloneA;
  std::vector<Contour> m_AloneB;
  float                m_FarValue{ 0.0f };
};

} // namespace dgi

#endif
