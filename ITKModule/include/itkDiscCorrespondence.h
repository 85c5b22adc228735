/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscCorrespondence_h
#define itkDiscCorrespondence_h

#include "itkMaximalDiscs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>


namespace dgi
{

/** \class SectionPairGeometry
 * \brief How two neighbouring sections see each other: points of one plane are projected onto
 * the other along the average of the two normals (paper 3.2.4). */
class SectionPairGeometry
{
public:
  using Vec3 = section_math::Vec3;

  SectionPairGeometry(const SectionPose & a, const SectionPose & b)
    : m_A(a)
    , m_B(b)
    , m_Direction(a.Normal + b.Normal)
  {}

  const SectionPose &
  GetA() const
  {
    return m_A;
  }
  const SectionPose &
  GetB() const
  {
    return m_B;
  }

  /** Pixel coordinates on `to` of the projection of pixel (i, j) of `from`. */
  static void
  Project(const SectionPose & from,
          const SectionPose & to,
          const Vec3 &        direction,
          double              i,
          double              j,
          double &            ti,
          double &            tj)
  {
    const Vec3   x = from.ToPhysical(i, j);
    const double c = to.Normal * direction;
    const double s = std::abs(c) > 1e-12 ? to.Height(x) / c : 0.0;
    to.ToPixel(x - (direction * s), ti, tj);
  }
  /** Project is affine in (i, j): its value at pixel (0, 0) and its steps along i and j, for
   * loops over many pixels that step it instead of projecting each. */
  struct AffineProjection
  {
    double Origin[2];
    double StepI[2];
    double StepJ[2];
  };
  static AffineProjection
  ProjectionSteps(const SectionPose & from, const SectionPose & to, const Vec3 & direction)
  {
    AffineProjection a;
    double           alongI[2], alongJ[2];
    Project(from, to, direction, 0.0, 0.0, a.Origin[0], a.Origin[1]);
    Project(from, to, direction, 1.0, 0.0, alongI[0], alongI[1]);
    Project(from, to, direction, 0.0, 1.0, alongJ[0], alongJ[1]);
    for (unsigned int d = 0; d < 2; ++d)
    {
      a.StepI[d] = alongI[d] - a.Origin[d];
      a.StepJ[d] = alongJ[d] - a.Origin[d];
    }
    return a;
  }
  AffineProjection
  AToBSteps() const
  {
    return ProjectionSteps(m_A, m_B, m_Direction);
  }

  void
  AToB(double i, double j, double & bi, double & bj) const
  {
    Project(m_A, m_B, m_Direction, i, j, bi, bj);
  }
  void
  BToA(double i, double j, double & ai, double & aj) const
  {
    Project(m_B, m_A, m_Direction, i, j, ai, aj);
  }

  /** A pixel-coordinate vector in the plane of `pose` as a physical vector. */
  static Vec3
  ToPhysicalVector(const SectionPose & pose, double di, double dj)
  {
    return (pose.Axis[0] * (di * pose.Spacing[0])) + (pose.Axis[1] * (dj * pose.Spacing[1]));
  }
  /** The in-plane part of a physical vector in pixel coordinates of `pose`. */
  static void
  ToPixelVector(const SectionPose & pose, const Vec3 & v, double & di, double & dj)
  {
    di = (pose.Axis[0] * v) / pose.Spacing[0];
    dj = (pose.Axis[1] * v) / pose.Spacing[1];
  }

private:
  SectionPose m_A;
  SectionPose m_B;
  Vec3        m_Direction;
};

/** A disc and its correspondence with the neighbouring section (paper equation 1): a physical
 * in-plane vector, and the sum of the weights behind it (0: no correspondence; the disc is
 * then ignored, as the paper says). `Prior` is the region-alignment translation at the disc
 * (zero for the paper's methods). */
struct CorrespondingDisc
{
  MaximalDisc        Disc;
  section_math::Vec3 Vector{};
  section_math::Vec3 Prior{};
  double             WeightSum{ 0.0 };
  bool               Corresponds{ false }; // has a correspondence (or, with alignment, a prior)
  /** The label at the disc's centre for internal discs of a multi-label map (0: unknown, or an
   * external disc). Internal discs of two different labels do not correspond (two
   * structures that touch, or follow each other along the stack like vertebrae, are not one
   * object moving). */
  unsigned int Label{ 0 };
  /** The section region of the disc (AssignDiscRegions; -1: none or not assigned). */
  int Region{ -1 };
};

/** Value of a section's field for a disc's kind: the signed distance for internal discs, its
 * negation for external ones (notes: use the negated field consistently). */
inline double
FieldForKind(const CrossSection & section, bool internal, double i, double j)
{
  const double v = section.Sample(i, j);
  return internal ? v : -v;
}

/** Disc correspondences between sections A and B (paper equations 1-3), for the discs of A
 * (vectors towards B) and of B (vectors towards A). Internal discs correspond with internal
 * discs only and external with external. All lengths are measured in plane A, B's discs
 * projected onto it along the average normal.
 *
 * With alignment priors (an extension of the paper, `priorA` per disc of A towards B, `priorB` per disc of B
 * towards A; empty for the paper's method) the coverage errors of a pair are measured after
 * moving B by the pair's mean prior s: l = (b - s) - a, d_b = D_A(b - s), d_a = D_B(a + s); the
 * vector of equation 1 stays the true l_ab = b - a. Far but aligned regions then correspond,
 * and a disc whose errors still cut every pair off keeps its prior as its correspondence. */
void
ComputeDiscCorrespondences(const SectionPairGeometry &      geometry,
                           const CrossSection &             sectionA,
                           const CrossSection &             sectionB,
                           std::vector<CorrespondingDisc> & discsA,
                           std::vector<CorrespondingDisc> & discsB);

/** \class CorrespondenceField
 * \brief A 2-D field of physical in-plane vectors on (a box of) a section grid: the point
 * correspondence towards the neighbouring section. Zero outside the band where it was
 * computed. Where every vector has one physical component zero (parallel sections across an
 * image axis), that component is not stored (`zeroComponent`, -1: none): a third less memory,
 * the same values. */
class CorrespondenceField
{
public:
  using Vec3 = section_math::Vec3;

  CorrespondenceField() = default;
  CorrespondenceField(const std::array<std::size_t, 2> & index,
                      const std::array<std::size_t, 2> & size,
                      int                                zeroComponent = -1)
    : m_Index(index)
    , m_Size(size)
    , m_Stride(zeroComponent >= 0 && zeroComponent < 3 ? 2 : 3)
    , m_Data(m_Stride * size[0] * size[1], 0.0f)
  {
    for (unsigned int c = 0, k = 0; c < 3; ++c)
    {
      if (m_Stride == 3 || static_cast<int>(c) != zeroComponent)
      {
        m_Stored[k++] = c;
      }
    }
  }

  bool
  IsEmpty() const
  {
    return m_Data.empty();
  }
  /** The length of the longest vector of the field. */
  double
  GetMaximumLength() const
  {
    double longest = 0.0;
    for (std::size_t k = 0; k + m_Stride - 1 < m_Data.size(); k += m_Stride)
    {
      double squared = 0.0;
      for (std::size_t c = 0; c < m_Stride; ++c)
      {
        squared += static_cast<double>(m_Data[k + c]) * m_Data[k + c];
      }
      longest = std::max(longest, squared);
    }
    return std::sqrt(longest);
  }
  const std::array<std::size_t, 2> &
  GetIndex() const
  {
    return m_Index;
  }
  const std::array<std::size_t, 2> &
  GetSize() const
  {
    return m_Size;
  }

  /** Stores v at pixel (i, j) of the box; its unstored component, if any, must be zero. */
  void
  Set(std::size_t i, std::size_t j, const Vec3 & v)
  {
    float * p = &m_Data[m_Stride * ((i - m_Index[0]) + (j - m_Index[1]) * m_Size[0])];
    for (std::size_t c = 0; c < m_Stride; ++c)
    {
      p[c] = static_cast<float>(v[m_Stored[c]]);
    }
  }
  Vec3
  Get(std::size_t i, std::size_t j) const
  {
    return this->At(m_Stride * ((i - m_Index[0]) + (j - m_Index[1]) * m_Size[0]));
  }

  /** Bilinear at continuous pixel coordinates of the section grid; zero outside the box. */
  Vec3
  Sample(double i, double j) const
  {
    Vec3 v{};
    if (m_Data.empty())
    {
      return v;
    }
    const double x = i - static_cast<double>(m_Index[0]);
    const double y = j - static_cast<double>(m_Index[1]);
    if (x < 0.0 || y < 0.0 || x > static_cast<double>(m_Size[0] - 1) || y > static_cast<double>(m_Size[1] - 1))
    {
      return v;
    }
    std::size_t i0 = static_cast<std::size_t>(x);
    std::size_t j0 = static_cast<std::size_t>(y);
    i0 = std::min(i0, m_Size[0] > 1 ? m_Size[0] - 2 : 0);
    j0 = std::min(j0, m_Size[1] > 1 ? m_Size[1] - 2 : 0);
    const double      fx = x - static_cast<double>(i0);
    const double      fy = y - static_cast<double>(j0);
    const std::size_t i1 = m_Size[0] > 1 ? i0 + 1 : i0;
    const std::size_t j1 = m_Size[1] > 1 ? j0 + 1 : j0;
    const std::size_t w = m_Size[0];
    if (fx == 0.0 && fy == 0.0)
    {
      return this->At(m_Stride * (i0 + j0 * w)); // on a pixel: the same value
    }
    const float * d00 = &m_Data[m_Stride * (i0 + j0 * w)];
    const float * d10 = &m_Data[m_Stride * (i1 + j0 * w)];
    const float * d01 = &m_Data[m_Stride * (i0 + j1 * w)];
    const float * d11 = &m_Data[m_Stride * (i1 + j1 * w)];
    for (std::size_t c = 0; c < m_Stride; ++c)
    {
      v[m_Stored[c]] = (1.0 - fy) * ((1.0 - fx) * d00[c] + fx * d10[c]) + fy * ((1.0 - fx) * d01[c] + fx * d11[c]);
    }
    return v;
  }

private:
  Vec3
  At(std::size_t offset) const
  {
    Vec3 v{};
    for (std::size_t c = 0; c < m_Stride; ++c)
    {
      v[m_Stored[c]] = m_Data[offset + c];
    }
    return v;
  }

  std::array<std::size_t, 2>  m_Index{ { 0, 0 } };
  std::array<std::size_t, 2>  m_Size{ { 0, 0 } };
  std::size_t                 m_Stride{ 3 };
  std::array<unsigned int, 3> m_Stored{ { 0, 1, 2 } };
  std::vector<float>          m_Data;
};

/** Point correspondence at pixel p of a section (paper equations 4-7) from the section's discs
 * with correspondence.
 *
 * Equations 6-7: each disc a weighs w_a = 1 / (e_a^2 + mu), e_a = chamfer(l_ap) - |r_a - d_p|, d_p
 * the section's distance at p (negated for external discs). Equation 4, as we read it (see the
 * notes; the seed is a transcription): with no external disc in correspondence, the normalised
 * mean C_int of the internal discs' vectors. Otherwise a blend of C_int and the external mean
 * C_ext: inside (d_p > 0) with weights (l_int + 2 d_p) / (2 (l_int + d_p)) and l_int / (2 (l_int +
 * d_p)); outside with l_ext / (2 (l_ext - d_p)) for C_int and (l_ext - 2 d_p) / (2 (l_ext - d_p))
 * for C_ext (the transcription swaps these two coefficients; the prose says the external weight
 * rises towards an external disc). l_int, l_ext: the weighted mean chamfer lengths from p to
 * the discs' centres (equation 5). On the contour both weigh 1/2. Where only external discs
 * correspond, C_int is taken as zero. */
section_math::Vec3
PointCorrespondence(const std::vector<CorrespondingDisc> & discs,
                    const ChamferMetric<2> &               metric,
                    double                                 mu,
                    double                                 i,
                    double                                 j,
                    double                                 dp);

namespace correspondence_detail
{
/** The corresponding discs of one kind (columns) and, per pixel of a run, their sums: the
 * table that PointCorrespondenceRows fills and sums over. */
struct DiscSums
{
  /** The loop runs in single precision: the division in it costs half as much as in double,
   * the pair's loop twice as fast, and the fields are stored as float anyway. Sums over a few
   * hundred discs differ from the double ones by about 1e-6 of the vectors. */
  using Real = float;

  std::vector<Real>                I, J, Radius;
  std::array<std::vector<Real>, 3> Vector;
  std::vector<Real>                Weight, Length;
  std::array<std::vector<Real>, 3> Sum;

  /** Room for the sums of n pixels; the accumulation writes them (no zeroing first). */
  void
  Resize(std::size_t n);
  /** Whether any vector has a third component (none for sections across the third axis,
   * whose third sums are then neither added to nor read). */
  bool
  HasThirdComponent() const;
};
} // namespace correspondence_detail

/** \class PointCorrespondenceRows
 * \brief Equations 4-7 for many pixels at once: the sums of PointCorrespondence, in the same
 * order, but looping over the pixels inside the loop over the discs, which the compiler
 * vectorises. A pair's field costs pixels x discs; on a real map with hundreds of discs per
 * section this loop was most of the disc-guided method's time. The pixels may come from several
 * rows (each has its own j): a band's rows on a small section hold a few tens of pixels, and a
 * loop that short spends much of its time in its scalar remainder. */
class PointCorrespondenceRows
{
public:
  PointCorrespondenceRows(const std::vector<CorrespondingDisc> & discs, const ChamferMetric<2> & metric, double mu);

  /** The point correspondence at pixels (is[p], j), p < n, whose section distances are dp[p]. */
  void
  Evaluate(const double * is, double j, const double * dp, std::size_t n, section_math::Vec3 * out);

  /** The point correspondence at pixels (is[p], js[p]), p < n, whose first `inside` have
   * d > 0 and the others d <= 0 (as FillBandWithPointCorrespondence gathers them). */
  void
  EvaluatePartitioned(const double *       is,
                      const double *       js,
                      const double *       dp,
                      std::size_t          inside,
                      std::size_t          n,
                      section_math::Vec3 * out);

private:
  using Table = correspondence_detail::DiscSums;
  using Real = Table::Real;

  const std::vector<CorrespondingDisc> & m_Discs;
  const ChamferMetric<2> &               m_Metric;
  double                                 m_Mu;
  bool                                   m_Fast{ false };
  bool                                   m_Third{ true };
  double                                 m_WeightX{ 1.0 }, m_WeightY{ 1.0 }, m_WeightDiagonal{ 1.0 };
  Table                                  m_Internal, m_External;
  std::vector<Real>                      m_Is, m_Js, m_Field, m_Negated;
  std::vector<std::size_t>               m_Order;
  std::vector<double>                    m_RowJ, m_OrderedI, m_OrderedD;
  std::vector<section_math::Vec3>        m_OrderedOut;
};

/** Local centroid of a section's internal discs at pixel p (reading the earlier
 * disc-guided method, paper figure 4a): the mean of the disc centres (physical) with the
 * weights of equations 6-7. False where the section has no internal disc. */
bool
LocalCentroid(const std::vector<CorrespondingDisc> & discs,
              const SectionPose &                    pose,
              const ChamferMetric<2> &               metric,
              double                                 mu,
              double                                 i,
              double                                 j,
              double                                 dp,
              section_math::Vec3 &                   centroid);

/** The point-correspondence fields of a pair of neighbouring sections: on A towards B and on
 * B towards A, computed once per pair on the band where the interpolated result can be inside,
 * and the discs behind them. */
struct PairCorrespondence
{
  CorrespondenceField OnA;
  CorrespondenceField OnB;
  /** A bound on the length of the moving vector of any ray of the pair, (c_A - c_B) / 2: the
   * mean of the two fields' longest vectors. */
  double Reach{ 0.0 };
  /** With the curvature term: the largest gap between the two planes over the sections' grids
   * (LargestGap), which bounds the term; 0 without it. */
  double                         LargestGap{ 0.0 };
  std::vector<CorrespondingDisc> DiscsA;
  std::vector<CorrespondingDisc> DiscsB;
};

/** How the field of a pair is made from its discs. */
enum class CorrespondenceFieldKind : uint8_t
{
  /** Paper 3.2.5: point correspondence (equations 4-7) from the disc correspondences. */
  PointCorrespondence = 0,
  /** Earlier method (paper figure 4a): the vector between the two sections' local centroids. */
  LocalCentroids = 1
};

namespace correspondence_detail
{
/** How far a pair's correspondence can raise a ray's value (see FindBand): by at most
 * t (1 - t) Slack at parameter t, Slack = reach (L_A + L_B), where a ray's moved samples are
 * a - t c and b + (1 - t) c with |c| <= reach and L the sections' Lipschitz bounds; Margin, added
 * to both plain distances, covers the field's bilinear cells at the band's edge (a point within
 * a pixel's cell is within sqrt(2) pixels of it). */
struct BandBound
{
  double Slack{ 0.0 };
  double Margin{ 0.0 };

  /** Whether a ray whose plain distances are dSelf at t = 0 and dOther at t = 1 (each raised
   * by the margin) can be inside for some t in [0, 1]: the maximum of the concave (1 - t) dSelf
   * + t dOther + t (1 - t) Slack. */
  bool
  CanBeInside(double dSelf, double dOther) const
  {
    const double a = dSelf + Margin;
    const double b = dOther + Margin;
    if (a >= 0.0 || b >= 0.0)
    {
      return true;
    }
    if (!(Slack > 0.0))
    {
      return false;
    }
    // The maximum is at most max(a, b) + Slack / 4 (t (1 - t) <= 1/4): well below zero, the
    // exact test, which divides, is not needed (for speed; the margin is far above the
    // rounding of the exact test, so both answer alike).
    if (std::max(a, b) + 0.25 * Slack < 1e-9 * (a + b - Slack))
    {
      return false;
    }
    const double t = std::min(1.0, std::max(0.0, 0.5 + (b - a) / (2.0 * Slack)));
    return (1.0 - t) * a + t * b + t * (1.0 - t) * Slack >= 0.0;
  }
};

/** The pixels of a band: entries 0 to Count - 1 of I, J (pixel indices) and D (the section's
 * distance there), those inside the section (D > 0) first, Inside of them, then the others,
 * each part in row order. The lists have room for every pixel of the section. */
struct BandPixels
{
  std::size_t         Count{ 0 };
  std::size_t         Inside{ 0 };
  std::vector<double> I;
  std::vector<double> J;
  std::vector<double> D;
  // The pixels outside the section, appended after the inside ones at the end.
  std::vector<double> OutsideI;
  std::vector<double> OutsideJ;
  std::vector<double> OutsideD;
};

/** The band of `self` (towards `other`): the pixels whose ray to the projected neighbour can
 * be inside at some t (BandBound::CanBeInside), listed in `band`, and the field over its
 * bounding box (empty where the band is). Beyond the band the interpolated distance is
 * negative whatever the correspondence. `inPlaneValues`: the field will hold sums of vectors
 * along the two planes' axes, so a physical component that both planes lack is not stored
 * (CorrespondenceField). */
CorrespondenceField
FindBand(const SectionPose &        self,
         const SectionPose &        other,
         const section_math::Vec3 & direction,
         const CrossSection &       selfSection,
         const CrossSection &       otherSection,
         const BandBound &          bound,
         BandPixels &               band,
         bool                       inPlaneValues);

/** The point correspondence of `self` (equations 4-7 from its discs) on its band, in runs of
 * 256 band pixels (for speed: long enough for the vectorised loop, which on a
 * small section's short rows spent much of its time in its scalar remainder, and short enough for
 * its sums to stay in the first-level cache). */
CorrespondenceField
FillBandWithPointCorrespondence(const SectionPose &                    self,
                                const SectionPose &                    other,
                                const section_math::Vec3 &             direction,
                                const CrossSection &                   selfSection,
                                const CrossSection &                   otherSection,
                                const BandBound &                      bound,
                                const std::vector<CorrespondingDisc> & discs,
                                const ChamferMetric<2> &               metric,
                                double                                 mu);
} // namespace correspondence_detail

/** Builds the fields of a pair from the discs (with their priors, if any, already set):
 * disc correspondences (equations 1-3) first, then the point correspondence on each
 * section's band (equations 4-7), or the local-centroid vectors of the earlier method. The
 * band also holds the rays that only the curvature term, at most `curvature` times the gap
 * times t (1 - t) (InterpolationGuidance::Curvature), can bring inside. */
PairCorrespondence
BuildPairCorrespondence(const CrossSection &           sectionA,
                        const CrossSection &           sectionB,
                        std::vector<CorrespondingDisc> discsA,
                        std::vector<CorrespondingDisc> discsB,
                        CorrespondenceFieldKind        kind,
                        double                         bandMarginPixels = 2.0,
                        double                         curvature = 0.0);

/** The largest gap (mm) between two sections' planes along their average normal, over the
 * grids of both sections (0 where both are empty): the gap at a point of one plane is affine
 * in the point, so the largest is at a corner of a grid. */
double
LargestGap(const CrossSection & sectionA, const CrossSection & sectionB);

} // namespace dgi

#endif
