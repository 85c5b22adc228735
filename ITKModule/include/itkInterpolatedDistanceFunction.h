/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkInterpolatedDistanceFunction_h
#define itkInterpolatedDistanceFunction_h

#include "itkCentroidGuidedInterpolation.h"
#include "itkCrossSection.h"
#include "itkDiscCorrespondence.h"
#include "itkLabelCandidates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace dgi
{

/** \class SectionSequence
 * \brief An ordered sequence of section poses and, for any 3-D point, the interpolation ray
 * through it between its neighbouring pair of sections.
 *
 * Sections come in sweep order with normals pointing from each section towards the next.
 * The neighbour pair of a point x is a consecutive pair (i, i+1) with h_i(x) >= 0 >= h_{i+1}(x)
 * (h: signed height above a plane); where several pairs qualify (fans, crossing planes), the
 * one with the smallest h_i - h_{i+1}, the first on ties. No pair: x is outside the span of the
 * sections. Parallel and non-parallel sections take this one code path; for parallel sections
 * the pair is only found faster (binary search), by the same rule.
 *
 * The ray runs along the average of the two normals (the paper's direction for shape-based
 * interpolation of non-parallel planes; for parallel planes, the normal). It meets plane i at
 * `a` and plane i+1 at `b` (pixel coordinates of each section's grid); x lies at fraction t
 * from a to b.
 * \ingroup DiscGuidedInterpolation
 */
class SectionSequence
{
public:
  using Vec3 = section_math::Vec3;

  struct Ray
  {
    unsigned int Pair{ 0 }; // sections Pair and Pair + 1
    double       T{ 0.0 };  // 0 on section Pair, 1 on section Pair + 1
    double       A[2]{ 0.0, 0.0 };
    double       B[2]{ 0.0, 0.0 };
    double       Gap{ 0.0 }; // mm from a to b along the ray
  };

  SectionSequence() = default;

  explicit SectionSequence(std::vector<SectionPose> poses)
    : m_Poses(std::move(poses))
  {
    double minGap = std::numeric_limits<double>::max();
    m_Parallel = !m_Poses.empty();
    for (std::size_t i = 0; i < m_Poses.size(); ++i)
    {
      const auto & n = m_Poses[i].Normal;
      if (std::abs((n * m_Poses[0].Normal) - 1.0) > 1e-12)
      {
        m_Parallel = false;
      }
      m_Heights.push_back(m_Poses[0].Normal * m_Poses[i].Origin);
      if (i > 0)
      {
        const double gap = std::abs(m_Poses[i - 1].Height(m_Poses[i].Origin));
        if (gap > 0.0)
        {
          minGap = std::min(minGap, gap);
        }
        if (!(m_Heights[i] > m_Heights[i - 1]))
        {
          m_Parallel = false; // not strictly ordered along the normal: use the general search
        }
      }
    }
    m_Tolerance = minGap < std::numeric_limits<double>::max() ? 1e-6 * minGap : 1e-9;
  }

  const std::vector<SectionPose> &
  GetPoses() const
  {
    return m_Poses;
  }
  std::size_t
  GetNumberOfSections() const
  {
    return m_Poses.size();
  }
  bool
  IsParallel() const
  {
    return m_Parallel;
  }

  /** The interpolation ray through x; false where x has no neighbour pair. */
  bool
  ComputeRay(const Vec3 & x, Ray & ray) const
  {
    const std::size_t n = m_Poses.size();
    if (n < 2)
    {
      return false;
    }
    std::size_t first = 0;
    std::size_t last = n - 1; // candidate pairs [first, last)
    if (m_Parallel)
    {
      // The bracketing pair is unique up to points on a plane: test it and its neighbours.
      const double      s = m_Poses[0].Normal * x;
      const auto        it = std::upper_bound(m_Heights.begin(), m_Heights.end(), s);
      const std::size_t k = static_cast<std::size_t>(it - m_Heights.begin());
      first = k >= 2 ? k - 2 : 0;
      last = std::min(n - 1, k + 1);
    }
    double       best = std::numeric_limits<double>::infinity();
    unsigned int bestPair = 0;
    double       bestA = 0.0;
    double       bestB = 0.0;
    for (std::size_t i = first; i < last; ++i)
    {
      const double hA = Snap(m_Poses[i].Height(x));
      if (hA < 0.0)
      {
        continue;
      }
      const double hB = Snap(m_Poses[i + 1].Height(x));
      if (hB > 0.0)
      {
        continue;
      }
      if (hA - hB < best)
      {
        best = hA - hB;
        bestPair = static_cast<unsigned int>(i);
        bestA = hA;
        bestB = hB;
      }
    }
    if (!(best < std::numeric_limits<double>::infinity()))
    {
      return false;
    }
    const SectionPose & pa = m_Poses[bestPair];
    const SectionPose & pb = m_Poses[bestPair + 1];
    const Vec3          d = pa.Normal + pb.Normal;
    const double        ca = pa.Normal * d;
    const double        cb = pb.Normal * d;
    if (!(ca > 0.0) || !(cb > 0.0))
    {
      return false; // the two planes face each other: no consistent direction
    }
    const double sa = bestA / ca; // x - sa d lies on plane A
    const double sb = bestB / cb; // x - sb d lies on plane B (sb <= 0)
    ray.Pair = bestPair;
    ray.T = sa - sb > 0.0 ? sa / (sa - sb) : 0.0;
    ray.Gap = (sa - sb) * std::sqrt(d * d);
    pa.ToPixel(x - (d * sa), ray.A[0], ray.A[1]);
    pb.ToPixel(x - (d * sb), ray.B[0], ray.B[1]);
    QuantizeRay(ray);
    return true;
  }

  /** For a row of points x0 + s dx (s = 0, 1, ...) that runs parallel to every plane of a
   * parallel sequence, the rays share their pair and fraction, and their points move by fixed
   * pixel steps on each plane: fills `row` with the ray of x0 (unquantized) and the steps; false
   * where the row crosses planes (or the sequence is not parallel). RayAt then gives the ray of
   * any point of the row with the same quantization as ComputeRay. */
  bool
  ComputeRowRays(const Vec3 & x0, const Vec3 & dx, Ray & row, double stepA[2], double stepB[2]) const
  {
    if (!m_Parallel || m_Poses.empty())
    {
      return false;
    }
    const double along = m_Poses[0].Normal * dx;
    if (std::abs(along) > 1e-12 * std::sqrt(dx * dx))
    {
      return false;
    }
    if (!this->ComputeRay(x0, row))
    {
      return false;
    }
    // Recompute the unquantized start (ComputeRay quantized it).
    const SectionPose & pa = m_Poses[row.Pair];
    const SectionPose & pb = m_Poses[row.Pair + 1];
    const Vec3          d = pa.Normal + pb.Normal;
    const double        sa = Snap(pa.Height(x0)) / (pa.Normal * d);
    const double        sb = Snap(pb.Height(x0)) / (pb.Normal * d);
    row.T = sa - sb > 0.0 ? sa / (sa - sb) : 0.0;
    row.Gap = (sa - sb) * std::sqrt(d * d);
    pa.ToPixel(x0 - (d * sa), row.A[0], row.A[1]);
    pb.ToPixel(x0 - (d * sb), row.B[0], row.B[1]);
    stepA[0] = (pa.Axis[0] * dx) / pa.Spacing[0];
    stepA[1] = (pa.Axis[1] * dx) / pa.Spacing[1];
    stepB[0] = (pb.Axis[0] * dx) / pb.Spacing[0];
    stepB[1] = (pb.Axis[1] * dx) / pb.Spacing[1];
    return true;
  }

  /** The ray of point s of a row prepared by ComputeRowRays. */
  static Ray
  RayAt(const Ray & row, const double stepA[2], const double stepB[2], double s)
  {
    Ray ray = row;
    ray.A[0] += s * stepA[0];
    ray.A[1] += s * stepA[1];
    ray.B[0] += s * stepB[0];
    ray.B[1] += s * stepB[1];
    QuantizeRay(ray);
    return ray;
  }

  static void
  QuantizeRay(Ray & ray)
  {
    ray.T = Quantize(ray.T);
    for (double * c : { &ray.A[0], &ray.A[1], &ray.B[0], &ray.B[1], &ray.Gap })
    {
      *c = Quantize(*c);
    }
  }

  /** Rounds to a multiple of 2^-24, so that the rounding noise of the physical-space round
   * trip (about 1e-13) cannot decide a tie: a voxel grid that is only rotated or shifted
   * gives the same labels. */
  static double
  Quantize(double v)
  {
    constexpr double scale = 16777216.0; // 2^24
    return std::nearbyint(v * scale) / scale;
  }

private:
  double
  Snap(double h) const
  {
    return std::abs(h) <= m_Tolerance ? 0.0 : h;
  }

  std::vector<SectionPose> m_Poses;
  std::vector<double>      m_Heights;
  bool                     m_Parallel{ false };
  double                   m_Tolerance{ 1e-9 };
};

/** The blend of a ray's two section distances: (1 - t) dA + t dB. */
inline double
BlendAlongRay(const SectionSequence::Ray & ray, double dA, double dB)
{
  return (1.0 - ray.T) * dA + ray.T * dB;
}

/** Interpolated signed distance along a ray: (1 - t) d_A(a) + t d_B(b). The samples are read
 * directly where the ray's points fall on pixels of the sections' boxes (parallel sections on
 * their own grid, unmoved): the same values as bilinear sampling there. */
inline double
InterpolateAlongRay(const SectionSequence::Ray & ray, const CrossSection & a, const CrossSection & b)
{
  return BlendAlongRay(ray, a.SampleOnPixel(ray.A[0], ray.A[1]), b.SampleOnPixel(ray.B[0], ray.B[1]));
}

/** One label's interpolated distance along a ray. Where the label is absent from one of the two
 * sections and present on the other, the absent side counts as the other side's distance less
 * twice the label's largest distance M there: the blend is d - 2 (1 - s) M, s the weight of the
 * present side, so the label erodes across the gap and its deepest point reaches zero at mid-gap,
 * and a label that ends between two annotated sections (or is drawn on one of them only) keeps
 * its part of the gap instead of leaving the competition at once (the far value, -FarValue,
 * ended it within a voxel). Away from the label the absent side stays as negative as the present
 * one: a constant there (-M) would make a small label, whose M is small, nearly present all
 * over the absent section and let it take its neighbours' territory. Elsewhere
 * InterpolateAlongRay. */
inline double
InterpolateLabelAlongRay(const SectionSequence::Ray & ray, const CrossSection & a, const CrossSection & b)
{
  if (a.IsEmpty() != b.IsEmpty())
  {
    const CrossSection & present = a.IsEmpty() ? b : a;
    const double         d = a.IsEmpty() ? b.SampleOnPixel(ray.B[0], ray.B[1]) : a.SampleOnPixel(ray.A[0], ray.A[1]);
    const double         absent = d - 2.0 * static_cast<double>(present.GetMaxDistance());
    return a.IsEmpty() ? BlendAlongRay(ray, absent, d) : BlendAlongRay(ray, d, absent);
  }
  return InterpolateAlongRay(ray, a, b);
}

/** The vector that moves a ray's two sample points along the correspondence of its pair of
 * sections (notes, "Moving along the correspondence"): the two planes' point correspondences at
 * the ray's points are averaged (B's points back to A: its sign flips), c = (c_A - c_B) / 2, and
 * plane A is sampled at a - t c, plane B at b + (1 - t) c (MoveRay), so the shape slides along c
 * as t goes from 0 to 1. With c = 0 the ray is unchanged, bit for bit: plain shape-based
 * interpolation.
 *
 * The moved direction (b - a + c) must not run nearly parallel to the planes (notes,
 * "Non-parallel sections"): where the part of c across the plain direction exceeds
 * `maximumSlope` times the gap between the planes along the ray (for a fan, the gap shrinks
 * towards its axis), c is shortened to that slope (shortened rather than dropped,
 * so the result stays continuous). */
inline section_math::Vec3
MovingVector(const SectionSequence::Ray & ray,
             const PairCorrespondence &   correspondence,
             const SectionPose &          poseA,
             const SectionPose &          poseB,
             double                       maximumSlope = std::numeric_limits<double>::infinity())
{
  const section_math::Vec3 ca = correspondence.OnA.Sample(ray.A[0], ray.A[1]);
  const section_math::Vec3 cb = correspondence.OnB.Sample(ray.B[0], ray.B[1]);
  section_math::Vec3       c = (ca - cb) * 0.5;
  const double             cc = c * c;
  // The part across is at most |c|: a vector no longer than the limit needs no more (and
  // neither does a zero vector, nor any vector without a limit, whose square is infinite, or
  // NaN on a zero gap).
  const double limit = maximumSlope * ray.Gap;
  if (cc > limit * limit)
  {
    const section_math::Vec3 d = poseA.Normal + poseB.Normal;
    const double             along = c * d;
    const double             across = std::max(0.0, cc - along * along / (d * d));
    if (across > limit * limit)
    {
      c = c * (limit / std::sqrt(across));
    }
  }
  return c;
}

/** Moves a ray's sample points by its moving vector c (MovingVector): plane A is sampled at
 * a - t c, plane B at b + (1 - t) c. */
inline void
MoveRay(SectionSequence::Ray & ray, const section_math::Vec3 & c, const SectionPose & poseA, const SectionPose & poseB)
{
  double ai, aj, bi, bj;
  SectionPairGeometry::ToPixelVector(poseA, c, ai, aj);
  SectionPairGeometry::ToPixelVector(poseB, c, bi, bj);
  ray.A[0] -= ray.T * ai;
  ray.A[1] -= ray.T * aj;
  ray.B[0] += (1.0 - ray.T) * bi;
  ray.B[1] += (1.0 - ray.T) * bj;
}

/** What guides the interpolation between each pair of neighbouring sections: nothing
 * (shape-based), a correspondence field (the disc-guided methods), or the centroid-guided
 * contour pairs. One entry per pair of the sequence. */
struct InterpolationGuidance
{
  const std::vector<PairCorrespondence> * Correspondence{ nullptr };
  const std::vector<CentroidGuidedPair> * Centroid{ nullptr };
  /** Largest slope of the correspondence across the plain ray (MovingVector). */
  double MaximumSlope{ std::numeric_limits<double>::infinity() };
  /** With a correspondence: a point inside both sections along the plain ray is inside.
   * A convex body that moves keeps the intersection of any two of its positions in every
   * position between them; the correspondence, which moves each plane's samples apart by t c
   * and (1 - t) c, could push such a point out where the sections change shape (a vertebra that
   * shrinks by half between two sections; test/data/vb-seg_crop_z61-63.nii.gz), which plain
   * shape-based interpolation never does. The interpolated distance is max(moved, min(d_A, d_B)).
   * Only where the point's regions on A and B are one body (Bodies): two bodies side by side
   * whose sections move towards each other overlap across the gap, and filling that lens would
   * join them. Needs Regions and Bodies. */
  bool KeepIntersection{ true };
  /** The connected regions of each section, and per pair of sections the region pairs that are
   * one body (RegionPairs). */
  const std::vector<SectionRegions> * Regions{ nullptr };
  const std::vector<RegionPairs> *    Bodies{ nullptr };
  /** With a correspondence: per pair of sections, its loose islands (LooseIslands); near one,
   * the interpolated distance is max(moved, plain), the plain ray's where it is larger (and
   * the labels are then read along the plain ray). None: the moved value everywhere. */
  const std::vector<LooseIslands> * Islands{ nullptr };
  /** Several labels: each section's index of the labels near its points, so that the largest
   * label distance is found without sampling every label (LabelCandidates); one per section,
   * or none (every label is sampled). */
  const std::vector<LabelCandidates> * Candidates{ nullptr };
  /** With a correspondence: the largest curvature term (CurvatureTerm) as a fraction of the
   * gap between the two sections along the ray; 0 blends the two sections linearly, as the
   * paper does. The term is at most t (1 - t) Curvature Gap at parameter t, a shape the bounds
   * of the band (BuildPairCorrespondence) and of SurelyOutside share with the correspondence's
   * own slack. */
  double Curvature{ 0.0 };
  /** The curvature term's amplitude is at most CurvatureDepth times the deeper section's largest
   * distance, and is shrunk towards 0 by CurvatureNoise pixels (CurvatureTerm). */
  double CurvatureDepth{ 0.5 };
  double CurvatureNoise{ 0.5 };
  /** Several labels with a correspondence: per pair of sections, whether the labels are
   * compared along the plain ray (1) instead of the ray the union's correspondence moved (0).
   * The union's correspondence comes from the union's discs, fitted to its outline: where the
   * labels tile a body that barely moves (a brain atlas), it moves the boundaries between labels
   * by its noise; where the labels are the bodies that move (tracts, organs), they must follow it.
   * SectionInterpolator sets it from the sections' own labels (ChooseLabelRays); none: the moved ray
   * on every pair. */
  const std::vector<char> * LabelsAlongPlainRays{ nullptr };
};

/** \class InterpolatedLabelFunction
 * \brief The interpolated label at any 3-D point of a multi-label set of sections.
 *
 * Holds the sections of the union of the labels (one per pose of the sequence) and, for more
 * than one label, each label's sections on the same poses. Inside the union (interpolated
 * union distance >= 0) a point takes the label with the largest interpolated distance (the
 * first on ties); elsewhere background. Labels that touch or tile a region therefore leave no
 * gaps and no overlaps (the union is interpolated first, and labels are assigned inside it),
 * and a label missing from one section fades out towards the middle of the gap. The labels
 * follow the union's correspondence (the same moved ray), except on the pairs where it does not
 * bring their labels into better agreement than none (InterpolationGuidance::LabelsAlongPlainRays)
 * and with the centroid-guided method, whose pairs move contours separately: there they are
 * assigned along the plain ray (LabelRay).
 *
 * A point exactly on the zero level is inside. With the zero level half a pixel from the
 * pixels on either side, such ties are frequent where t is a binary fraction: a boundary that
 * moves by one pixel between two sections passes through the middle voxels of an even gap, and
 * counting those outside shrinks every method and breaks thin structures into pieces
 * (doc/methods.md, "Distance conventions"). A section's own pixels are reproduced either way
 * (their distances are at least half a pixel from 0).
 * \ingroup DiscGuidedInterpolation
 */
template <typename TLabel>
class InterpolatedLabelFunction
{
public:
  using Vec3 = section_math::Vec3;

  InterpolatedLabelFunction(const SectionSequence *                        sequence,
                            const std::vector<CrossSection> *              unionSections,
                            const std::vector<TLabel> &                    labels,
                            const std::vector<std::vector<CrossSection>> * labelSections,
                            InterpolationGuidance                          guidance = InterpolationGuidance())
    : m_Sequence(sequence)
    , m_Union(unionSections)
    , m_Labels(labels)
    , m_LabelSections(labelSections)
    , m_Guidance(guidance)
  {}

  /** The interpolated signed distance of the union at x (-infinity outside the span of the
   * sections), and the ray it was sampled along. */
  double
  UnionDistance(const Vec3 & x, SectionSequence::Ray & ray) const
  {
    if (!m_Sequence->ComputeRay(x, ray))
    {
      return -std::numeric_limits<double>::infinity();
    }
    return this->UnionDistanceOnRay(ray, true);
  }

  /** The interpolated label at x (0 outside); `unionDistance` receives the union's distance
   * (-infinity outside the span of the sections). */
  TLabel
  Evaluate(const Vec3 & x, double & unionDistance) const
  {
    SectionSequence::Ray ray;
    if (!m_Sequence->ComputeRay(x, ray))
    {
      unionDistance = -std::numeric_limits<double>::infinity();
      return TLabel{};
    }
    return this->EvaluateOnRay(ray, unionDistance);
  }

  /** Signed distance whose zero level is the surface of label `labelIndex` (an index into the
   * labels; any index for a single label): inside the union and nearer to this label than to
   * any other, min(D_union, D_label - max of the other labels' D). Beyond the outermost
   * sections the end section is extruded by `cap` mm and closed there:
   * min(D_end(projection), cap - distance beyond the end plane). */
  double
  SurfaceDistance(const Vec3 & x, std::size_t labelIndex, double cap) const
  {
    SectionSequence::Ray ray;
    if (m_Sequence->ComputeRay(x, ray))
    {
      return this->SurfaceDistanceOnRay(ray, labelIndex);
    }
    SectionSequence::Ray flat;
    double               limit;
    if (!this->EndRay(x, cap, flat, limit))
    {
      return -std::numeric_limits<double>::infinity();
    }
    double d = InterpolateAlongRay(flat, (*m_Union)[flat.Pair], (*m_Union)[flat.Pair + 1]);
    if (m_Labels.size() > 1)
    {
      d = std::min(d, this->LabelMargin(flat, labelIndex, d));
    }
    return std::min(d, limit);
  }

  /** The field all labels' surfaces are made from at once (MultiMaterialMarchingTetrahedra):
   * returns the union's surface distance at x (SurfaceDistance of the union alone, with its
   * extrusion beyond the end sections), and gives in `labelIndex` the label of largest distance
   * along the same ray (the first on ties) where that is >= 0, NoLabel elsewhere. So
   * labelIndex is l exactly where SurfaceDistance(x, l) >= 0 (the first such l on ties). */
  double
  SurfaceLabel(const Vec3 & x, double cap, std::size_t & labelIndex) const
  {
    SectionSequence::Ray ray;
    if (m_Sequence->ComputeRay(x, ray))
    {
      return this->SurfaceLabelOnRay(ray, labelIndex);
    }
    labelIndex = NoLabel;
    SectionSequence::Ray flat;
    double               limit;
    if (!this->EndRay(x, cap, flat, limit))
    {
      return -std::numeric_limits<double>::infinity();
    }
    const double d = std::min(InterpolateAlongRay(flat, (*m_Union)[flat.Pair], (*m_Union)[flat.Pair + 1]), limit);
    if (d >= 0.0)
    {
      labelIndex = m_Labels.size() == 1 ? 0 : this->BestLabelIndex(flat);
    }
    return d;
  }

  /** SurfaceLabel along a row of points x0 + s dx, s = 0 .. n-1 (the rays of SurfaceDistanceRow):
   * the union's distance in `distance`, and in `material` the label index + 1 where it is >= 0,
   * 0 elsewhere. */
  void
  SurfaceLabelRow(const Vec3 &    x0,
                  const Vec3 &    dx,
                  std::size_t     n,
                  double          cap,
                  float *         distance,
                  std::uint16_t * material) const
  {
    SectionSequence::Ray row;
    double               stepA[2], stepB[2];
    const bool           rows = m_Sequence->ComputeRowRays(x0, dx, row, stepA, stepB);
    for (std::size_t s = 0; s < n; ++s)
    {
      std::size_t label;
      double      d;
      if (rows)
      {
        SectionSequence::Ray ray = SectionSequence::RayAt(row, stepA, stepB, static_cast<double>(s));
        d = this->SurfaceLabelOnRay(ray, label);
      }
      else
      {
        d = this->SurfaceLabel(x0 + (dx * (static_cast<double>(s))), cap, label);
      }
      distance[s] = static_cast<float>(d);
      material[s] = label == NoLabel ? std::uint16_t{ 0 } : static_cast<std::uint16_t>(label + 1);
    }
  }

  /** D_a - D_b at x along the ray SurfaceLabel samples there: where it changes sign, labels a and
   * b meet (the interfaces of MultiMaterialMarchingTetrahedra). */
  double
  SurfaceLabelDifference(const Vec3 & x, double cap, std::size_t a, std::size_t b) const
  {
    SectionSequence::Ray ray;
    if (m_Sequence->ComputeRay(x, ray))
    {
      const SectionSequence::Ray plain = ray;
      this->UnionDistanceOnRay(ray, true);
      const SectionSequence::Ray & r = this->LabelRay(plain, ray);
      return this->LabelDistance(r, a) - this->LabelDistance(r, b);
    }
    SectionSequence::Ray flat;
    double               limit;
    if (!this->EndRay(x, cap, flat, limit))
    {
      return 0.0;
    }
    return this->LabelDistance(flat, a) - this->LabelDistance(flat, b);
  }

  /** The union's surface distance at x: SurfaceDistance with the labels' margins left out. */
  double
  SurfaceUnionDistance(const Vec3 & x, double cap) const
  {
    SectionSequence::Ray ray;
    if (m_Sequence->ComputeRay(x, ray))
    {
      return this->UnionDistanceOnRay(ray, true);
    }
    SectionSequence::Ray flat;
    double               limit;
    if (!this->EndRay(x, cap, flat, limit))
    {
      return -std::numeric_limits<double>::infinity();
    }
    return std::min(InterpolateAlongRay(flat, (*m_Union)[flat.Pair], (*m_Union)[flat.Pair + 1]), limit);
  }

  static constexpr std::size_t NoLabel = std::numeric_limits<std::size_t>::max();

  /** SurfaceDistance along a row of points x0 + s dx, s = 0 .. n-1; rows parallel to the
   * planes of a parallel sequence reuse one pair of sections (as EvaluateRow). */
  void
  SurfaceDistanceRow(const Vec3 & x0, const Vec3 & dx, std::size_t n, std::size_t labelIndex, double cap, float * out)
    const
  {
    SectionSequence::Ray row;
    double               stepA[2], stepB[2];
    if (m_Sequence->ComputeRowRays(x0, dx, row, stepA, stepB))
    {
      for (std::size_t s = 0; s < n; ++s)
      {
        SectionSequence::Ray ray = SectionSequence::RayAt(row, stepA, stepB, static_cast<double>(s));
        out[s] = static_cast<float>(this->SurfaceDistanceOnRay(ray, labelIndex));
      }
      return;
    }
    for (std::size_t s = 0; s < n; ++s)
    {
      out[s] = static_cast<float>(this->SurfaceDistance(x0 + (dx * (static_cast<double>(s))), labelIndex, cap));
    }
  }

  std::size_t
  GetNumberOfLabels() const
  {
    return m_Labels.size();
  }

  /** What is already known along a ray: the two sections' distances at its plain points
   * (Valid), and its moving vector (HasMoving; MovingVector). */
  struct PlainSamples
  {
    double             A{ 0.0 };
    double             B{ 0.0 };
    bool               Valid{ false };
    bool               HasMoving{ false };
    section_math::Vec3 Moving = section_math::MakeVec3(0.0, 0.0, 0.0);
  };

  /** The ray the labels are compared along, from a point's plain ray and the ray the union's
   * distance moved: the plain one with the centroid-guided method (its pairs move contours
   * separately) and on the pairs where the union's correspondence does not bring the labels of
   * the two sections into better agreement than none (InterpolationGuidance::LabelsAlongPlainRays),
   * the moved one elsewhere. */
  const SectionSequence::Ray &
  LabelRay(const SectionSequence::Ray & plain, const SectionSequence::Ray & moved) const
  {
    const bool alongPlain =
      m_Guidance.Centroid || (m_Guidance.LabelsAlongPlainRays && (*m_Guidance.LabelsAlongPlainRays)[plain.Pair] != 0);
    return alongPlain ? plain : moved;
  }

  /** The label at x and the union distance, from a ray already computed for x (`samples`: its
   * plain distances, if read). */
  TLabel
  EvaluateOnRay(SectionSequence::Ray & ray, double & unionDistance, const PlainSamples & samples = PlainSamples()) const
  {
    const SectionSequence::Ray plain = ray;
    unionDistance = this->UnionDistanceOnRay(ray, false, samples);
    if (!(unionDistance >= 0.0))
    {
      return TLabel{};
    }
    if (m_Labels.size() == 1)
    {
      return m_Labels[0];
    }
    return this->BestLabel(this->LabelRay(plain, ray));
  }

  /** The labels of a row of points x0 + s dx, s = 0 .. n-1, written to `out` where `keep` is
   * false; rows parallel to the planes of a parallel sequence share the ray's pair and move its
   * points by fixed steps (the same rays, quantized alike, as point by point). */
  template <typename TKeep>
  void
  EvaluateRow(const Vec3 & x0, const Vec3 & dx, std::size_t n, TLabel * out, TKeep keep) const
  {
    SectionSequence::Ray row;
    double               stepA[2], stepB[2];
    if (m_Sequence->ComputeRowRays(x0, dx, row, stepA, stepB))
    {
      // Along the row the plain blend changes by at most bound.PerPoint a point (the sections'
      // Lipschitz bounds times the points' steps): a point outside by a margin m leaves the
      // next m / PerPoint points outside too, by the same test, and they need no samples (the
      // same labels; most points of a large grid are far outside).
      const RowBound bound = m_Guidance.Centroid ? RowBound{ 0.0, 0.0 } : this->RowChangeBound(row, stepA, stepB);
      for (std::size_t s = 0; s < n; ++s)
      {
        if (keep(s))
        {
          continue;
        }
        SectionSequence::Ray ray = SectionSequence::RayAt(row, stepA, stepB, static_cast<double>(s));
        PlainSamples         samples;
        double               margin = 0.0;
        if (this->SurelyOutside(ray, samples, &margin))
        {
          out[s] = TLabel{};
        }
        else
        {
          double unionDistance;
          out[s] = this->EvaluateOnRay(ray, unionDistance, samples);
          if (m_Guidance.Correspondence || m_Guidance.Centroid || !(unionDistance < 0.0))
          {
            continue;
          }
          margin = -unionDistance; // shape-based: the plain blend itself
        }
        margin -= bound.Slack;
        if (bound.PerPoint > 0.0 && margin > bound.PerPoint)
        {
          const auto skip = std::min<double>(std::floor(margin / bound.PerPoint), static_cast<double>(n - 1 - s));
          for (const std::size_t last = s + static_cast<std::size_t>(skip); s < last;)
          {
            ++s;
            if (!keep(s))
            {
              out[s] = TLabel{};
            }
          }
        }
      }
      return;
    }
    for (std::size_t s = 0; s < n; ++s)
    {
      if (keep(s))
      {
        continue;
      }
      const Vec3           x = x0 + (dx * (static_cast<double>(s)));
      SectionSequence::Ray ray;
      PlainSamples         samples;
      if (!m_Sequence->ComputeRay(x, ray) || this->SurelyOutside(ray, samples))
      {
        out[s] = TLabel{};
        continue;
      }
      double unionDistance;
      out[s] = this->EvaluateOnRay(ray, unionDistance, samples);
    }
  }

  /** SurfaceDistance from the ray of a point within the span of the sections. */
  double
  SurfaceDistanceOnRay(SectionSequence::Ray & ray, std::size_t labelIndex) const
  {
    const SectionSequence::Ray plain = ray;
    const double               u = this->UnionDistanceOnRay(ray, true);
    return m_Labels.size() == 1 ? u : std::min(u, this->LabelMargin(this->LabelRay(plain, ray), labelIndex, u));
  }

  /** SurfaceLabel from the ray of a point within the span of the sections. */
  double
  SurfaceLabelOnRay(SectionSequence::Ray & ray, std::size_t & labelIndex) const
  {
    const SectionSequence::Ray plain = ray;
    const double               u = this->UnionDistanceOnRay(ray, true);
    labelIndex = !(u >= 0.0) ? NoLabel : m_Labels.size() == 1 ? 0 : this->BestLabelIndex(this->LabelRay(plain, ray));
    return u;
  }

private:
  /** Beyond the span of the sections: the ray onto the nearer end section (its point
   * projected there) and `limit`, cap - the distance beyond its plane, where the extrusion
   * closes; false without sections. */
  bool
  EndRay(const Vec3 & x, double cap, SectionSequence::Ray & flat, double & limit) const
  {
    const auto & poses = m_Sequence->GetPoses();
    if (poses.empty())
    {
      return false;
    }
    const double      before = -poses.front().Height(x);
    const double      after = poses.back().Height(x);
    const std::size_t end = (before > 0.0 && (after <= 0.0 || before <= after)) ? 0 : poses.size() - 1;
    const double      beyond = std::max(0.0, end == 0 ? before : after);
    flat.Pair = static_cast<unsigned int>(end == 0 ? 0 : end - 1);
    flat.T = end == 0 ? 0.0 : 1.0;
    poses[end].ToPixel(x, end == 0 ? flat.A[0] : flat.B[0], end == 0 ? flat.A[1] : flat.B[1]);
    if (end == 0)
    {
      flat.B[0] = flat.A[0];
      flat.B[1] = flat.A[1];
    }
    else
    {
      flat.A[0] = flat.B[0];
      flat.A[1] = flat.B[1];
    }
    SectionSequence::QuantizeRay(flat);
    limit = cap - beyond;
    return true;
  }

  /** How far a row's points can be passed over (EvaluateRow): PerPoint, the most the plain
   * blend (1 - t) d_A + t d_B can change from one point to the next (each section's Lipschitz
   * bound times its point's step in mm, with a relative margin for the rounding of the terms);
   * Slack, what the quantization of the points (QuantizeRay: 2^-24 pixel; two roundings of
   * 2^-25 per coordinate) can add at two points beyond that, plus the rounding of the blend. */
  struct RowBound
  {
    double PerPoint;
    double Slack;
  };

  RowBound
  RowChangeBound(const SectionSequence::Ray & row, const double stepA[2], const double stepB[2]) const
  {
    const auto & poses = m_Sequence->GetPoses();
    const auto & pa = poses[row.Pair];
    const auto & pb = poses[row.Pair + 1];
    const double t = SectionSequence::Quantize(row.T); // every point's t (RayAt)
    // (1 - t) L_A a + t L_B b: a change of a mm on A and b mm on B.
    auto blend = [&](double a, double b) {
      return (1.0 - t) * (*m_Union)[row.Pair].GetLipschitzBound() * a +
             t * (*m_Union)[row.Pair + 1].GetLipschitzBound() * b;
    };
    constexpr double quantum = 1.0 / 8388608.0; // 2^-23 pixel
    return { blend(std::hypot(stepA[0] * pa.Spacing[0], stepA[1] * pa.Spacing[1]),
                   std::hypot(stepB[0] * pb.Spacing[0], stepB[1] * pb.Spacing[1])) *
               (1.0 + 1e-6),
             blend(std::hypot(pa.Spacing[0], pa.Spacing[1]), std::hypot(pb.Spacing[0], pb.Spacing[1])) * quantum +
               1e-6 };
  }

  /** True where the ray's point is outside whatever the correspondence moves its samples to, so
   * that the label (background) needs no moved samples (for speed; the same labels). The
   * samples move by at most t |c| on A and (1 - t) |c| on B, and a section's distance changes by
   * at most its Lipschitz bound L per mm, so the moved value is at most the plain one plus
   * t (1 - t) |c| (L_A + L_B), and the curvature term adds at most t (1 - t) Curvature Gap
   * (CurvatureTerm). Tried first with the pair's reach for |c| (no field read), then,
   * for a point between the sections, with the ray's own c (two field reads, kept in `samples`
   * for the moved ray). `margin`, where the first test holds: how far below its threshold. */
  bool
  SurelyOutside(const SectionSequence::Ray & ray, PlainSamples & samples, double * margin = nullptr) const
  {
    if (!m_Guidance.Correspondence || m_Guidance.Centroid)
    {
      return false;
    }
    const auto & correspondence = (*m_Guidance.Correspondence)[ray.Pair];
    const auto & a = (*m_Union)[ray.Pair];
    const auto & b = (*m_Union)[ray.Pair + 1];
    const double lipschitz = ray.T * (1.0 - ray.T) * (a.GetLipschitzBound() + b.GetLipschitzBound());
    const double curvature = this->CurvatureBound(ray);
    samples = { a.SampleOnPixel(ray.A[0], ray.A[1]), b.SampleOnPixel(ray.B[0], ray.B[1]), true };
    const double plain = BlendAlongRay(ray, samples.A, samples.B);
    // The margin covers the rounding of the bound's terms.
    // How far below the threshold the moved value's bound is (outside where positive; exact in
    // floating point: x - y > 0 exactly when x > y).
    auto below = [&](double reach) { return -1e-6 - (plain + (lipschitz * reach + curvature) * (1.0 + 1e-6)); };
    auto outside = [&](double reach) { return below(reach) > 0.0; };
    if (outside(correspondence.Reach))
    {
      if (margin)
      {
        *margin = below(correspondence.Reach);
      }
      return true;
    }
    if (plain >= 0.0 || ray.T == 0.0 || ray.T == 1.0)
    {
      return false;
    }
    const auto & poses = m_Sequence->GetPoses();
    samples.Moving = MovingVector(ray, correspondence, poses[ray.Pair], poses[ray.Pair + 1], m_Guidance.MaximumSlope);
    samples.HasMoving = true;
    return outside(std::sqrt(samples.Moving * samples.Moving));
  }

  double
  UnionDistanceOnRay(SectionSequence::Ray & ray, bool exact, const PlainSamples & samples = PlainSamples()) const
  {
    const auto & poses = m_Sequence->GetPoses();
    if (m_Guidance.Centroid)
    {
      return (*m_Guidance.Centroid)[ray.Pair].Evaluate(poses[ray.Pair], poses[ray.Pair + 1], ray.A, ray.B, ray.T);
    }
    const auto & a = (*m_Union)[ray.Pair];
    const auto & b = (*m_Union)[ray.Pair + 1];
    if (!m_Guidance.Correspondence)
    {
      return InterpolateAlongRay(ray, a, b);
    }
    // On a section (t = 0 or 1) the other section weighs zero, so the moved ray gives the plain
    // value (up to the sign of a zero): no correspondence to read.
    if (ray.T == 0.0 || ray.T == 1.0)
    {
      return samples.Valid ? BlendAlongRay(ray, samples.A, samples.B) : InterpolateAlongRay(ray, a, b);
    }
    const SectionSequence::Ray plain = ray;
    MoveRay(
      ray,
      samples.HasMoving
        ? samples.Moving
        : MovingVector(
            ray, (*m_Guidance.Correspondence)[ray.Pair], poses[ray.Pair], poses[ray.Pair + 1], m_Guidance.MaximumSlope),
      poses[ray.Pair],
      poses[ray.Pair + 1]);
    const double movedA = a.SampleOnPixel(ray.A[0], ray.A[1]);
    const double movedB = b.SampleOnPixel(ray.B[0], ray.B[1]);
    double       moved = BlendAlongRay(ray, movedA, movedB);
    // The curvature term changes the value by at most CurvatureBound: where the linear value is
    // farther from 0 than that and only its sign is asked for, it cannot matter.
    if (m_Guidance.Curvature > 0.0 && (exact || std::abs(moved) <= this->CurvatureBound(ray) * (1.0 + 1e-6)))
    {
      moved += this->CurvatureTerm(ray, *m_Union, movedA, movedB);
    }
    // Near a loose island (InterpolationGuidance::Islands) the plain ray's value where it is
    // larger; it is at least min(d_A, d_B) on the plain ray, so the intersection adds nothing
    // then.
    if (m_Guidance.Islands && (exact || moved < 0.0) &&
        (*m_Guidance.Islands)[ray.Pair].Near(plain.A[0], plain.A[1], plain.B[0], plain.B[1]))
    {
      const double plainValue =
        samples.Valid ? BlendAlongRay(plain, samples.A, samples.B) : InterpolateAlongRay(plain, a, b);
      if (plainValue > moved)
      {
        ray = plain;
        return plainValue;
      }
    }
    // The sections' intersection (see InterpolationGuidance::KeepIntersection): the value is
    // max(moved, min(d_A, d_B) on the plain ray), and where the intersection decides, the
    // labels are read along the plain ray. Labels need only the sign: a point already inside,
    // or outside A, needs nothing more.
    if (!m_Guidance.KeepIntersection || !m_Guidance.Bodies || (moved >= 0.0 && !exact) ||
        (ray.A[0] == plain.A[0] && ray.A[1] == plain.A[1] && ray.B[0] == plain.B[0] && ray.B[1] == plain.B[1]))
    {
      return moved;
    }
    const double da = samples.Valid ? samples.A : a.Sample(plain.A[0], plain.A[1]);
    if (!(da > moved) || (!exact && da < 0.0))
    {
      return moved;
    }
    const double both = std::min(da, samples.Valid ? samples.B : b.Sample(plain.B[0], plain.B[1]));
    if (both > moved &&
        (*m_Guidance.Bodies)[ray.Pair].Contains((*m_Guidance.Regions)[ray.Pair].LabelAt(plain.A[0], plain.A[1]),
                                                (*m_Guidance.Regions)[ray.Pair + 1].LabelAt(plain.B[0], plain.B[1])))
    {
      ray = plain;
      return both;
    }
    return moved;
  }

  /** The distance of `sections` (the union's, or one label's) on the section before the ray's
   * pair (side -1) or after it (side +1) at the point that corresponds to the ray's moved point
   * on its nearer section, and the gap to it along that pair's direction (mm); false where there
   * is no such section, it is empty (the object ends there), or the two planes face each other.
   * The point is the near point moved by the near section's field (the union's correspondence)
   * towards the far one and projected onto the far plane along that pair's direction. */
  bool
  NeighbourSample(const SectionSequence::Ray &      moved,
                  int                               side,
                  const std::vector<CrossSection> & sections,
                  double &                          distance,
                  double &                          gap) const
  {
    const auto &      poses = m_Sequence->GetPoses();
    const std::size_t nearIndex = side < 0 ? moved.Pair : moved.Pair + 1;
    if ((side < 0 && nearIndex == 0) || (side > 0 && nearIndex + 1 >= poses.size()))
    {
      return false;
    }
    const std::size_t farIndex = side < 0 ? nearIndex - 1 : nearIndex + 1;
    const auto &      farSection = sections[farIndex];
    if (farSection.IsEmpty())
    {
      return false;
    }
    const SectionPose & nearPose = poses[nearIndex];
    const SectionPose & farPose = poses[farIndex];
    const Vec3          d = nearPose.Normal + farPose.Normal;
    const double        along = farPose.Normal * d;
    if (!(along > 0.0))
    {
      return false;
    }
    const double ni = side < 0 ? moved.A[0] : moved.B[0];
    const double nj = side < 0 ? moved.A[1] : moved.B[1];
    const Vec3   x = nearPose.ToPhysical(ni, nj);
    gap = std::abs(farPose.Height(x)) / along * std::sqrt(d * d);
    if (!(gap > 0.0))
    {
      return false;
    }
    // The pair (far, near) or (near, far): its field on the near section points to the far one.
    const PairCorrespondence & pair = (*m_Guidance.Correspondence)[std::min(nearIndex, farIndex)];
    const Vec3                 target = x + (side < 0 ? pair.OnB.Sample(ni, nj) : pair.OnA.Sample(ni, nj));
    double                     i, j;
    farPose.ToPixel(target - (d * (farPose.Height(target) / along)), i, j);
    distance = farSection.Sample(i, j);
    return true;
  }

  /** The curvature term of a moved ray whose two sections of `sections` (the union's, or one
   * label's) have the distances dA and dB (doc/methods.md, "Curvature between sections"). Along
   * the path that the correspondences give through four sections (NeighbourSample), the second
   * differences at A (the section before, A and B) and at B (A, B and the section after)
   * estimate how the distance bends, k (mm^-1); the term -k Gap^2 t (1 - t) / 2 makes the blend the quadratic through
   * the two samples with that curvature. With both estimates, k is the smaller where they have the same sign and 0
   * where they differ (minmod: a bend both sides agree on, not one a branching or a body's end suggests); at the first
   * and last pair, the one estimate there is. The amplitude -k Gap^2 / 2 is then
   * - shrunk towards 0 by CurvatureNoise pixels, what the sections' pixelated distances alone
   *   give a second difference (without it, the middle slices of gaps of 2, full of exact ties,
   *   moved by noise: two leaning tubes 0.987 -> 0.976);
   * - limited to CurvatureDepth times the deeper section's largest distance: a body a few
   *   pixels thick cannot bulge by more than a part of its thickness, and on thin bodies whose
   *   correspondence lands beside them on the neighbouring sections the estimate is wrong
   *   (a thin tilted tube at 64^3 every 8th slice lost 0.10 of Dice without the limit);
   * - limited to Curvature Gap, the bound the band and SurelyOutside assume. */
  double
  CurvatureTerm(const SectionSequence::Ray &      ray,
                const std::vector<CrossSection> & sections,
                double                            dA,
                double                            dB) const
  {
    const double h = ray.Gap;
    if (!(h > 0.0))
    {
      return 0.0;
    }
    const double slope = (dB - dA) / h;
    double       before, hBefore, after, hAfter;
    const bool   hasBefore = this->NeighbourSample(ray, -1, sections, before, hBefore);
    const bool   hasAfter = this->NeighbourSample(ray, +1, sections, after, hAfter);
    if (!hasBefore && !hasAfter)
    {
      return 0.0;
    }
    const double kA = hasBefore ? 2.0 * (slope - (dA - before) / hBefore) / (hBefore + h) : 0.0;
    const double kB = hasAfter ? 2.0 * ((after - dB) / hAfter - slope) / (h + hAfter) : 0.0;
    double       k = hasBefore ? kA : kB;
    if (hasBefore && hasAfter)
    {
      k = (kA > 0.0) != (kB > 0.0) ? 0.0 : (std::abs(kA) < std::abs(kB) ? kA : kB);
    }
    const CrossSection & a = sections[ray.Pair];
    const CrossSection & b = sections[ray.Pair + 1];
    const double         pixel =
      std::min({ a.GetPose().Spacing[0], a.GetPose().Spacing[1], b.GetPose().Spacing[0], b.GetPose().Spacing[1] });
    const double limit = this->CurvatureLimit(a, b, h);
    const double noise = m_Guidance.CurvatureNoise * pixel;
    const double amplitude = -0.5 * k * h * h;
    const double shrunk = amplitude > 0.0 ? std::max(0.0, amplitude - noise) : std::min(0.0, amplitude + noise);
    return std::min(limit, std::max(-limit, shrunk)) * ray.T * (1.0 - ray.T);
  }

  /** The largest amplitude of CurvatureTerm between sections a and b, `h` mm apart: Curvature
   * times the gap, or CurvatureDepth times the deeper section's largest distance, the smaller. */
  double
  CurvatureLimit(const CrossSection & a, const CrossSection & b, double h) const
  {
    const double depth = std::max({ a.IsEmpty() ? 0.0 : static_cast<double>(a.GetMaxDistance()),
                                    b.IsEmpty() ? 0.0 : static_cast<double>(b.GetMaxDistance()),
                                    0.0 });
    return std::min(m_Guidance.Curvature * h, m_Guidance.CurvatureDepth * depth);
  }

  /** One label's linear blend along a ray, and its two samples where the curvature term
   * applies to it (LabelDistance). */
  struct LabelSample
  {
    double Linear;
    double A;
    double B;
    /** The most the term can move this label's value (0: no term). */
    double Slack;
    bool   Curved;
  };

  LabelSample
  SampleLabel(const SectionSequence::Ray & ray, std::size_t l) const
  {
    const auto &         s = (*m_LabelSections)[l];
    const CrossSection & a = s[ray.Pair];
    const CrossSection & b = s[ray.Pair + 1];
    if (m_Guidance.Curvature > 0.0 && m_Guidance.Correspondence && !a.IsEmpty() && !b.IsEmpty())
    {
      const double dA = a.SampleOnPixel(ray.A[0], ray.A[1]);
      const double dB = b.SampleOnPixel(ray.B[0], ray.B[1]);
      const double slack = ray.T * (1.0 - ray.T) * this->CurvatureLimit(a, b, ray.Gap);
      return { BlendAlongRay(ray, dA, dB), dA, dB, slack, true };
    }
    return { InterpolateLabelAlongRay(ray, a, b), 0.0, 0.0, 0.0, false };
  }

  /** LabelDistance from the label's sample. */
  double
  CurvedLabel(const SectionSequence::Ray & ray, std::size_t l, const LabelSample & sample) const
  {
    return sample.Curved ? sample.Linear + this->CurvatureTerm(ray, (*m_LabelSections)[l], sample.A, sample.B)
                         : sample.Linear;
  }

  /** One label's interpolated distance along a ray. With a correspondence and the curvature
   * term on, a label present on both sections bends as the union does (CurvatureTerm on the
   * label's own sections, along the union's path): where the neighbouring sections agree, the
   * chords of a label are no longer cut short where it meets another label, which the union's
   * term does not reach. A label absent from one of the two sections fades out as before
   * (InterpolateLabelAlongRay). The term moves the value by at most the sample's Slack (no more
   * than CurvatureBound): where the linear blend plus that is below `floor`, the linear
   * blend is returned (below `floor`, as the full value is), since the callers only compare such
   * a value with `floor`. */
  double
  LabelDistance(const SectionSequence::Ray & ray,
                std::size_t                  l,
                double                       floor = -std::numeric_limits<double>::infinity()) const
  {
    const LabelSample sample = this->SampleLabel(ray, l);
    return sample.Linear + sample.Slack < floor ? sample.Linear : this->CurvedLabel(ray, l, sample);
  }

  /** The most the curvature term can change a distance along the ray, the union's or a
   * label's (CurvatureTerm's bound, t (1 - t) Curvature Gap; 0 without the term): the outside
   * test's allowance, and the slack of the label candidates' bounds. */
  double
  CurvatureBound(const SectionSequence::Ray & ray) const
  {
    return m_Guidance.Curvature > 0.0 && m_Guidance.Correspondence
             ? ray.T * (1.0 - ray.T) * m_Guidance.Curvature * ray.Gap
             : 0.0;
  }

  /** A label near the ray (listed on either section's tile) and an upper bound of its
   * distance along the ray. */
  struct Candidate
  {
    std::uint32_t Label;
    double        Bound;
  };
  static constexpr std::size_t MaximumCandidates = 64;

  /** The labels listed at the ray's points on its two sections, in label order, with the
   * bounds of their distances along the ray (an unlisted side counts as -Reach, or as the
   * listed side's bound if the label is absent there, which is no more); false without an
   * index, or with more than MaximumCandidates (then every label is sampled). A label listed
   * on neither side has a distance below -Reach. */
  bool
  Candidates(const SectionSequence::Ray & ray, Candidate * out, std::size_t & n, double & reach) const
  {
    if (!m_Guidance.Candidates)
    {
      return false;
    }
    const LabelCandidates &       onA = (*m_Guidance.Candidates)[ray.Pair];
    const LabelCandidates &       onB = (*m_Guidance.Candidates)[ray.Pair + 1];
    const LabelCandidates::Entry *a, *aEnd, *b, *bEnd;
    onA.At(ray.A[0], ray.A[1], a, aEnd);
    onB.At(ray.B[0], ray.B[1], b, bEnd);
    reach = std::min(onA.GetReach(), onB.GetReach());
    const double t = ray.T;
    n = 0;
    while (a != aEnd || b != bEnd)
    {
      if (n == MaximumCandidates)
      {
        return false;
      }
      double        bA, bB;
      std::uint32_t label;
      if (b == bEnd || (a != aEnd && a->Label < b->Label))
      {
        label = a->Label;
        bA = a->Bound;
        bB = std::max(bA, -reach);
        ++a;
      }
      else if (a == aEnd || b->Label < a->Label)
      {
        label = b->Label;
        bB = b->Bound;
        bA = std::max(bB, -reach);
        ++b;
      }
      else
      {
        label = a->Label;
        bA = a->Bound;
        bB = b->Bound;
        ++a;
        ++b;
      }
      out[n++] = { label, (1.0 - t) * bA + t * bB };
    }
    return true;
  }

  /** Slack on the candidates' bounds for the rounding of the samples (mm). */
  static constexpr double BoundSlack = 1e-6;

  /** The largest distance along the ray over the candidates other than label `excluded`
   * (NoLabel: none), and in `which` the first label in label order that reaches it;
   * -infinity (and NoLabel) without such candidates. The linear blends come first: the
   * candidate of largest bound, then only the candidates whose bound reaches within twice the
   * curvature term's slack of the largest blend found (a label skipped lies below it, so it is
   * neither the largest nor tied with it), and the term is added only to the blends within that
   * margin of the largest, the only labels that can reach it. Where one label is left and its
   * blend less the slack exceeds `exactAbove`, that blend is returned without its term: the
   * value is exact, or it and the exact value both exceed `exactAbove` (all a caller asking for
   * the label needs). */
  double
  LargestCandidate(const SectionSequence::Ray & ray,
                   const Candidate *            candidates,
                   std::size_t                  n,
                   std::size_t                  excluded,
                   std::size_t &                which,
                   double                       exactAbove = std::numeric_limits<double>::infinity()) const
  {
    std::size_t seed = n;
    for (std::size_t c = 0; c < n; ++c)
    {
      if (candidates[c].Label != excluded && (seed == n || candidates[c].Bound > candidates[seed].Bound))
      {
        seed = c;
      }
    }
    which = NoLabel;
    if (seed == n)
    {
      return -std::numeric_limits<double>::infinity();
    }
    const double margin = 2.0 * this->CurvatureBound(ray);
    LabelSample  samples[MaximumCandidates];
    bool         read[MaximumCandidates] = {};
    samples[seed] = this->SampleLabel(ray, candidates[seed].Label);
    read[seed] = true;
    double top = samples[seed].Linear;
    for (std::size_t c = 0; c < n; ++c)
    {
      if (c == seed || candidates[c].Label == excluded || candidates[c].Bound < top - margin - BoundSlack)
      {
        continue;
      }
      samples[c] = this->SampleLabel(ray, candidates[c].Label);
      read[c] = true;
      top = std::max(top, samples[c].Linear);
    }
    // The largest value is at least the largest blend less its label's slack; a label whose blend
    // plus its own slack stays below that cannot reach it.
    double least = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n; ++c)
    {
      if (read[c])
      {
        least = std::max(least, samples[c].Linear - samples[c].Slack);
      }
    }
    std::size_t left = 0, last = n;
    for (std::size_t c = 0; c < n; ++c)
    {
      read[c] = read[c] && !(samples[c].Linear + samples[c].Slack < least);
      if (read[c])
      {
        ++left;
        last = c;
      }
    }
    if (left == 1 && samples[last].Linear - samples[last].Slack > exactAbove)
    {
      which = candidates[last].Label;
      return samples[last].Linear;
    }
    double largest = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < n; ++c)
    {
      if (!read[c])
      {
        continue;
      }
      const double v = this->CurvedLabel(ray, candidates[c].Label, samples[c]);
      if (v > largest)
      {
        largest = v;
        which = candidates[c].Label;
      }
    }
    return largest;
  }

  /** D_label - max over the other labels of D along a ray, or any value no smaller than
   * `limit` where that margin is at least `limit` (the caller takes the minimum with it). With
   * the candidates' index, only the labels whose bounds reach the largest distance found are
   * sampled (LargestCandidate): the result is the same. */
  double
  LabelMargin(const SectionSequence::Ray & ray, std::size_t labelIndex, double limit) const
  {
    const double own = this->LabelDistance(ray, labelIndex);
    Candidate    candidates[MaximumCandidates];
    std::size_t  n = 0;
    double       reach = 0.0;
    if (this->Candidates(ray, candidates, n, reach))
    {
      std::size_t  which;
      const double other = this->LargestCandidate(ray, candidates, n, labelIndex, which);
      // The unlisted labels lie below -reach (plus the curvature term's slack).
      const double unlisted = -reach + this->CurvatureBound(ray);
      if (other > unlisted + BoundSlack)
      {
        return own - other;
      }
      if (own - std::max(other, unlisted) >= limit + BoundSlack)
      {
        return limit;
      }
    }
    double other = -std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < m_Labels.size(); ++l)
    {
      if (l != labelIndex)
      {
        other = std::max(other, this->LabelDistance(ray, l, other));
      }
    }
    return own - other;
  }

  /** The label of largest distance along the ray (the first on ties); with the candidates'
   * index, only the labels whose bounds reach the largest distance found are sampled
   * (LargestCandidate): the same label. */
  TLabel
  BestLabel(const SectionSequence::Ray & ray) const
  {
    return m_Labels[this->BestLabelIndex(ray)];
  }

  /** The index of BestLabel. */
  std::size_t
  BestLabelIndex(const SectionSequence::Ray & ray) const
  {
    Candidate   candidates[MaximumCandidates];
    std::size_t n = 0;
    double      reach = 0.0;
    if (this->Candidates(ray, candidates, n, reach))
    {
      std::size_t best;
      // The unlisted labels lie below -reach (plus the curvature term's slack).
      const double unlisted = -reach + this->CurvatureBound(ray) + BoundSlack;
      if (this->LargestCandidate(ray, candidates, n, NoLabel, best, unlisted) > unlisted)
      {
        return best;
      }
    }
    std::size_t best = 0;
    double      bestValue = -std::numeric_limits<double>::infinity();
    for (std::size_t l = 0; l < m_Labels.size(); ++l)
    {
      const double v = this->LabelDistance(ray, l, bestValue);
      if (v > bestValue)
      {
        bestValue = v;
        best = l;
      }
    }
    return best;
  }

  const SectionSequence *                        m_Sequence;
  const std::vector<CrossSection> *              m_Union;
  std::vector<TLabel>                            m_Labels;
  const std::vector<std::vector<CrossSection>> * m_LabelSections;
  InterpolationGuidance                          m_Guidance;
};

} // namespace dgi

#endif
