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
#include <vector>

// Run-time choice of an AVX2 build of the point-correspondence loop (GCC and Clang on x86
// without AVX2 enabled at compile time); elsewhere the one portable build.
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__)) && !defined(__AVX2__)
#  define DGI_DISPATCH_AVX2 1
#else
#  define DGI_DISPATCH_AVX2 0
#endif
#if defined(__GNUC__) || defined(__clang__)
#  define DGI_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#  define DGI_ALWAYS_INLINE inline
#endif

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
    , m_Direction(section_math::Add(a.Normal, b.Normal))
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
    const double c = section_math::Dot(to.Normal, direction);
    const double s = std::abs(c) > 1e-12 ? to.Height(x) / c : 0.0;
    to.ToPixel(section_math::Sub(x, section_math::Scale(direction, s)), ti, tj);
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
    return section_math::Add(section_math::Scale(pose.Axis[0], di * pose.Spacing[0]),
                             section_math::Scale(pose.Axis[1], dj * pose.Spacing[1]));
  }
  /** The in-plane part of a physical vector in pixel coordinates of `pose`. */
  static void
  ToPixelVector(const SectionPose & pose, const Vec3 & v, double & di, double & dj)
  {
    di = section_math::Dot(pose.Axis[0], v) / pose.Spacing[0];
    dj = section_math::Dot(pose.Axis[1], v) / pose.Spacing[1];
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
  section_math::Vec3 Vector{ { 0.0, 0.0, 0.0 } };
  section_math::Vec3 Prior{ { 0.0, 0.0, 0.0 } };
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
inline void
ComputeDiscCorrespondences(const SectionPairGeometry &      geometry,
                           const CrossSection &             sectionA,
                           const CrossSection &             sectionB,
                           std::vector<CorrespondingDisc> & discsA,
                           std::vector<CorrespondingDisc> & discsB)
{
  const SectionPose &    poseA = geometry.GetA();
  const SectionPose &    poseB = geometry.GetB();
  const ChamferMetric<2> metric(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, poseA.Spacing);
  const double           pixel = std::min(poseA.Spacing[0], poseA.Spacing[1]);
  const double           mu = pixel * pixel; // square of the chamfer length of one pixel

  // Centres of B's discs in A's pixel coordinates, and of A's discs in B's.
  std::vector<std::array<double, 2>> bOnA(discsB.size());
  for (std::size_t k = 0; k < discsB.size(); ++k)
  {
    geometry.BToA(discsB[k].Disc.Centre[0], discsB[k].Disc.Centre[1], bOnA[k][0], bOnA[k][1]);
  }
  std::vector<std::array<double, 2>> aOnB(discsA.size());
  for (std::size_t k = 0; k < discsA.size(); ++k)
  {
    geometry.AToB(discsA[k].Disc.Centre[0], discsA[k].Disc.Centre[1], aOnB[k][0], aOnB[k][1]);
  }
  // Where both discs of a pair have no prior, d_b depends on b alone and d_a on a alone: each
  // disc's distance on the other section, sampled once.
  auto                zero = [](const section_math::Vec3 & v) { return v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0; };
  std::vector<double> plainDb(discsB.size());
  for (std::size_t k = 0; k < discsB.size(); ++k)
  {
    plainDb[k] = FieldForKind(sectionA, discsB[k].Disc.Internal, bOnA[k][0], bOnA[k][1]);
  }
  std::vector<double> plainDa(discsA.size());
  for (std::size_t k = 0; k < discsA.size(); ++k)
  {
    plainDa[k] = FieldForKind(sectionB, discsA[k].Disc.Internal, aOnB[k][0], aOnB[k][1]);
  }
  std::vector<section_math::Vec3> sumA(discsA.size(), { 0.0, 0.0, 0.0 });
  std::vector<section_math::Vec3> sumB(discsB.size(), { 0.0, 0.0, 0.0 });
  std::vector<double>             weightA(discsA.size(), 0.0);
  std::vector<double>             weightB(discsB.size(), 0.0);
  // B's internal and external discs apart, each in increasing index (the order of the sums),
  // and which discs have no prior.
  std::array<std::vector<std::size_t>, 2> ofKindB;
  std::vector<char>                       noPriorB(discsB.size());
  for (std::size_t kb = 0; kb < discsB.size(); ++kb)
  {
    ofKindB[discsB[kb].Disc.Internal ? 0 : 1].push_back(kb);
    noPriorB[kb] = zero(discsB[kb].Prior);
  }
  for (std::size_t ka = 0; ka < discsA.size(); ++ka)
  {
    const MaximalDisc & a = discsA[ka].Disc;
    const bool          noPriorA = zero(discsA[ka].Prior);
    for (const std::size_t kb : ofKindB[a.Internal ? 0 : 1])
    {
      const MaximalDisc & b = discsB[kb].Disc;
      if (discsA[ka].Label && discsB[kb].Label && discsA[ka].Label != discsB[kb].Label)
      {
        continue;
      }
      // Mean alignment prior of the pair, A -> B, in A's and B's pixel units.
      const bool noPrior = noPriorA && noPriorB[kb];
      double     sAi = 0.0, sAj = 0.0, sBi = 0.0, sBj = 0.0;
      if (!noPrior)
      {
        const section_math::Vec3 s = section_math::Scale(section_math::Sub(discsA[ka].Prior, discsB[kb].Prior), 0.5);
        SectionPairGeometry::ToPixelVector(poseA, s, sAi, sAj);
        SectionPairGeometry::ToPixelVector(poseB, s, sBi, sBj);
      }
      const double li = bOnA[kb][0] - sAi - a.Centre[0];
      const double lj = bOnA[kb][1] - sAj - a.Centre[1];
      const double length = metric.Length({ li, lj });
      const double db =
        noPrior ? plainDb[kb] : FieldForKind(sectionA, a.Internal, bOnA[kb][0] - sAi, bOnA[kb][1] - sAj);
      const double ea = length - std::abs(a.Radius - db);
      if (!(ea < a.Radius))
      {
        continue;
      }
      const double da =
        noPrior ? plainDa[ka] : FieldForKind(sectionB, b.Internal, aOnB[ka][0] + sBi, aOnB[ka][1] + sBj);
      const double eb = length - std::abs(b.Radius - da);
      if (!(eb < b.Radius))
      {
        continue;
      }
      const double w = 1.0 / (ea * ea + mu) + 1.0 / (eb * eb + mu);
      // The true vectors between the discs: in A's plane from a to b, in B's from b to a.
      const section_math::Vec3 lab =
        SectionPairGeometry::ToPhysicalVector(poseA, bOnA[kb][0] - a.Centre[0], bOnA[kb][1] - a.Centre[1]);
      const section_math::Vec3 lba =
        SectionPairGeometry::ToPhysicalVector(poseB, aOnB[ka][0] - b.Centre[0], aOnB[ka][1] - b.Centre[1]);
      sumA[ka] = section_math::Add(sumA[ka], section_math::Scale(lab, w));
      sumB[kb] = section_math::Add(sumB[kb], section_math::Scale(lba, w));
      weightA[ka] += w;
      weightB[kb] += w;
    }
  }
  auto finish = [](std::vector<CorrespondingDisc> &        discs,
                   const std::vector<section_math::Vec3> & sums,
                   const std::vector<double> &             weights) {
    for (std::size_t k = 0; k < discs.size(); ++k)
    {
      discs[k].WeightSum = weights[k];
      if (weights[k] > 0.0)
      {
        discs[k].Vector = section_math::Scale(sums[k], 1.0 / weights[k]);
        discs[k].Corresponds = true;
      }
      else
      {
        // A disc with a prior still carries it; a disc with neither is ignored.
        discs[k].Vector = discs[k].Prior;
        discs[k].Corresponds = section_math::Dot(discs[k].Prior, discs[k].Prior) > 0.0;
      }
    }
  };
  finish(discsA, sumA, weightA);
  finish(discsB, sumB, weightB);
}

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
    Vec3 v{ 0.0, 0.0, 0.0 };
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
    Vec3 v{ 0.0, 0.0, 0.0 };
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

namespace correspondence_detail
{
/** The end of equations 4-5 at a pixel with distance dp, from the sums over the internal
 * discs (weights, weighted lengths, weighted vectors) and over the external ones. */
inline section_math::Vec3
CombinePointCorrespondence(double             wInt,
                           double             lInt,
                           section_math::Vec3 cInt,
                           double             wExt,
                           double             lExt,
                           section_math::Vec3 cExt,
                           double             dp)
{
  if (wExt == 0.0)
  {
    return wInt > 0.0 ? section_math::Scale(cInt, 1.0 / wInt) : section_math::Vec3{ 0.0, 0.0, 0.0 };
  }
  cExt = section_math::Scale(cExt, 1.0 / wExt);
  lExt /= wExt;
  if (wInt > 0.0)
  {
    cInt = section_math::Scale(cInt, 1.0 / wInt);
    lInt /= wInt;
  }
  double alphaInt;
  if (dp > 0.0)
  {
    alphaInt = (lInt + 2.0 * dp) / (2.0 * (lInt + dp));
  }
  else
  {
    alphaInt = (lExt - dp) > 0.0 ? lExt / (2.0 * (lExt - dp)) : 0.5;
  }
  return section_math::Add(section_math::Scale(cInt, alphaInt), section_math::Scale(cExt, 1.0 - alphaInt));
}
} // namespace correspondence_detail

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
inline section_math::Vec3
PointCorrespondence(const std::vector<CorrespondingDisc> & discs,
                    const ChamferMetric<2> &               metric,
                    double                                 mu,
                    double                                 i,
                    double                                 j,
                    double                                 dp)
{
  double             wInt = 0.0, wExt = 0.0, lInt = 0.0, lExt = 0.0;
  section_math::Vec3 cInt{ 0.0, 0.0, 0.0 }, cExt{ 0.0, 0.0, 0.0 };
  for (const auto & d : discs)
  {
    if (!d.Corresponds)
    {
      continue; // no correspondence: ignored (paper 3.2.4)
    }
    const double l = metric.Length({ i - d.Disc.Centre[0], j - d.Disc.Centre[1] });
    const double field = d.Disc.Internal ? dp : -dp;
    const double e = l - std::abs(d.Disc.Radius - field);
    const double w = 1.0 / (e * e + mu);
    if (d.Disc.Internal)
    {
      wInt += w;
      lInt += w * l;
      cInt = section_math::Add(cInt, section_math::Scale(d.Vector, w));
    }
    else
    {
      wExt += w;
      lExt += w * l;
      cExt = section_math::Add(cExt, section_math::Scale(d.Vector, w));
    }
  }
  return correspondence_detail::CombinePointCorrespondence(wInt, lInt, cInt, wExt, lExt, cExt, dp);
}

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
  PointCorrespondenceRows(const std::vector<CorrespondingDisc> & discs, const ChamferMetric<2> & metric, double mu)
    : m_Discs(discs)
    , m_Metric(metric)
    , m_Mu(mu)
  {
    m_Fast = metric.GetWeights34(m_WeightX, m_WeightY, m_WeightDiagonal);
    for (const auto & d : discs)
    {
      if (!d.Corresponds)
      {
        continue; // no correspondence: ignored (paper 3.2.4)
      }
      Table & t = d.Disc.Internal ? m_Internal : m_External;
      t.I.push_back(static_cast<Real>(d.Disc.Centre[0]));
      t.J.push_back(static_cast<Real>(d.Disc.Centre[1]));
      t.Radius.push_back(static_cast<Real>(d.Disc.Radius));
      for (unsigned int c = 0; c < 3; ++c)
      {
        t.Vector[c].push_back(static_cast<Real>(d.Vector[c]));
      }
    }
    m_Third = m_Internal.HasThirdComponent() || m_External.HasThirdComponent();
  }

  /** The point correspondence at pixels (is[p], j), p < n, whose section distances are dp[p]. */
  void
  Evaluate(const double * is, double j, const double * dp, std::size_t n, section_math::Vec3 * out)
  {
    m_RowJ.assign(n, j);
    // Inside pixels (d > 0) first, as EvaluatePartitioned takes them.
    m_Order.resize(n);
    std::size_t inside = 0;
    for (std::size_t p = 0; p < n; ++p)
    {
      inside += dp[p] > 0.0;
    }
    for (std::size_t p = 0, in = 0, outside = inside; p < n; ++p)
    {
      m_Order[dp[p] > 0.0 ? in++ : outside++] = p;
    }
    m_OrderedI.resize(n);
    m_OrderedD.resize(n);
    m_OrderedOut.resize(n);
    for (std::size_t q = 0; q < n; ++q)
    {
      m_OrderedI[q] = is[m_Order[q]];
      m_OrderedD[q] = dp[m_Order[q]];
    }
    this->EvaluatePartitioned(m_OrderedI.data(), m_RowJ.data(), m_OrderedD.data(), inside, n, m_OrderedOut.data());
    for (std::size_t q = 0; q < n; ++q)
    {
      out[m_Order[q]] = m_OrderedOut[q];
    }
  }

  /** The point correspondence at pixels (is[p], js[p]), p < n, whose first `inside` have
   * d > 0 and the others d <= 0 (as FillBandWithPointCorrespondence gathers them). */
  void
  EvaluatePartitioned(const double *       is,
                      const double *       js,
                      const double *       dp,
                      std::size_t          inside,
                      std::size_t          n,
                      section_math::Vec3 * out)
  {
    if (!m_Fast)
    {
      for (std::size_t p = 0; p < n; ++p)
      {
        out[p] = PointCorrespondence(m_Discs, m_Metric, m_Mu, is[p], js[p], dp[p]);
      }
      return;
    }
    // Equation 4 needs the internal discs' mean length inside (d > 0) and the external discs'
    // outside, so each table sums lengths over one part only.
    m_Is.resize(n);
    m_Js.resize(n);
    m_Field.resize(n);
    m_Negated.resize(n);
    for (std::size_t q = 0; q < n; ++q)
    {
      m_Is[q] = static_cast<Real>(is[q]);
      m_Js[q] = static_cast<Real>(js[q]);
      m_Field[q] = static_cast<Real>(dp[q]);
      m_Negated[q] = -m_Field[q];
    }
    const auto wx = static_cast<Real>(m_WeightX), wy = static_cast<Real>(m_WeightY);
    const auto wd = static_cast<Real>(m_WeightDiagonal), mu = static_cast<Real>(m_Mu);
    m_Internal.Resize(n);
    m_External.Resize(n);
#if DGI_DISPATCH_AVX2
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2)
    {
      AccumulateAllAvx2(inside, n, wx, wy, wd, mu);
    }
    else
#endif
    {
      AccumulateAll(inside, n, wx, wy, wd, mu);
    }
    // The lengths are summed where equation 4 reads them (internal inside, external outside);
    // the third sums only where a vector has a third component.
    const Table & in = m_Internal;
    const Table & ex = m_External;
    for (std::size_t q = 0; q < n; ++q)
    {
      const bool positive = q < inside;
      out[q] = correspondence_detail::CombinePointCorrespondence(
        in.Weight[q],
        positive ? in.Length[q] : Real{ 0 },
        { in.Sum[0][q], in.Sum[1][q], m_Third ? in.Sum[2][q] : Real{ 0 } },
        ex.Weight[q],
        positive ? Real{ 0 } : ex.Length[q],
        { ex.Sum[0][q], ex.Sum[1][q], m_Third ? ex.Sum[2][q] : Real{ 0 } },
        dp[q]);
    }
  }

private:
  /** The loop runs in single precision: the division in it costs half as much
   * as in double, the pair's loop twice as fast, and the fields are stored as float anyway. Sums
   * over a few hundred discs differ from the double ones by about 1e-6 of the vectors. */
  using Real = float;

  /** The corresponding discs of one kind (columns) and, per pixel of a row, their sums. */
  struct Table
  {
    std::vector<Real>                I, J, Radius;
    std::array<std::vector<Real>, 3> Vector;
    std::vector<Real>                Weight, Length;
    std::array<std::vector<Real>, 3> Sum;

    /** Room for the sums of n pixels; Accumulate writes them (no zeroing first). */
    void
    Resize(std::size_t n)
    {
      Weight.resize(n);
      Length.resize(n);
      for (auto & c : Sum)
      {
        c.resize(n);
      }
    }

    /** Whether any vector has a third component (none for sections across the third axis,
     * whose third sums are then neither added to nor read). */
    bool
    HasThirdComponent() const
    {
      return std::any_of(Vector[2].begin(), Vector[2].end(), [](Real v) { return v != Real{ 0 }; });
    }

    /** The sums of pixels [begin, end) over the discs: their weighted lengths too if
     * `VLength`, the third components if `VThird`. `VIsotropic`: the chamfer weights of the
     * two axes are equal. */
    template <bool VLength, bool VThird, bool VIsotropic>
    DGI_ALWAYS_INLINE void
    Accumulate(const Real * __restrict is,
               const Real * __restrict js,
               const Real * __restrict field,
               std::size_t begin,
               std::size_t end,
               Real        wx,
               Real        wy,
               Real        wd,
               Real        mu)
    {
      Real * __restrict weight = Weight.data();
      Real * __restrict length = Length.data();
      Real * __restrict sx = Sum[0].data();
      Real * __restrict sy = Sum[1].data();
      Real * __restrict sz = Sum[2].data();
      if (I.empty())
      {
        for (std::size_t p = begin; p < end; ++p)
        {
          weight[p] = sx[p] = sy[p] = Real{ 0 };
          if (VLength)
          {
            length[p] = Real{ 0 };
          }
          if (VThird)
          {
            sz[p] = Real{ 0 };
          }
        }
        return;
      }
      // The first disc starts each sum (0 + its term, as when adding to zeroed sums).
      AccumulateDisc<VLength, VThird, VIsotropic, true>(
        0, is, js, field, begin, end, wx, wy, wd, mu, weight, length, sx, sy, sz);
      for (std::size_t k = 1; k < I.size(); ++k)
      {
        AccumulateDisc<VLength, VThird, VIsotropic, false>(
          k, is, js, field, begin, end, wx, wy, wd, mu, weight, length, sx, sy, sz);
      }
    }

    template <bool VLength, bool VThird, bool VIsotropic, bool VFirst>
    DGI_ALWAYS_INLINE void
    AccumulateDisc(std::size_t k,
                   const Real * __restrict is,
                   const Real * __restrict js,
                   const Real * __restrict field,
                   std::size_t begin,
                   std::size_t end,
                   Real        wx,
                   Real        wy,
                   Real        wd,
                   Real        mu,
                   Real * __restrict weight,
                   Real * __restrict length,
                   Real * __restrict sx,
                   Real * __restrict sy,
                   Real * __restrict sz)
    {
      const Real ci = I[k];
      const Real cj = J[k];
      const Real r = Radius[k];
      const Real vx = Vector[0][k], vy = Vector[1][k], vz = Vector[2][k];
      for (std::size_t p = begin; p < end; ++p)
      {
        // ChamferMetric::Length of (is[p] - ci, js[p] - cj): the longer component's excess at
        // its axis weight plus the shorter at the diagonal weight (the same operations, in the
        // same order, as ChamferMetric's two cases), then equations 6-7. Minimum, maximum and
        // a 0/1 factor (x + 0 * y is x for finite values) instead of branches: the vectoriser
        // takes them.
        const Real ax = std::abs(is[p] - ci);
        const Real ay = std::abs(js[p] - cj);
        const Real shorter = std::min(ax, ay);
        const Real excess = std::max(ax, ay) - shorter;
        Real       axis = wx;
        if (!VIsotropic)
        {
          const Real xLonger = static_cast<Real>(ax >= ay);
          axis = xLonger * wx + (Real{ 1 } - xLonger) * wy;
        }
        const Real l = excess * axis + shorter * wd;
        const Real e = l - std::abs(r - field[p]);
        const Real w = Real{ 1 } / (e * e + mu);
        if (VFirst)
        {
          weight[p] = Real{ 0 } + w;
          if (VLength)
          {
            length[p] = Real{ 0 } + w * l;
          }
          sx[p] = Real{ 0 } + vx * w;
          sy[p] = Real{ 0 } + vy * w;
          if (VThird)
          {
            sz[p] = Real{ 0 } + vz * w;
          }
        }
        else
        {
          weight[p] += w;
          if (VLength)
          {
            length[p] += w * l;
          }
          sx[p] += vx * w;
          sy[p] += vy * w;
          if (VThird)
          {
            sz[p] += vz * w;
          }
        }
      }
    }
  };

  /** The four sums of a row: internal and external discs over the inside and the outside
   * pixels (the lengths where equation 4 needs them). */
  template <bool VThird, bool VIsotropic>
  DGI_ALWAYS_INLINE void
  AccumulateAll(std::size_t inside, std::size_t n, Real wx, Real wy, Real wd, Real mu)
  {
    const Real * is = m_Is.data();
    const Real * js = m_Js.data();
    m_Internal.Accumulate<true, VThird, VIsotropic>(is, js, m_Field.data(), 0, inside, wx, wy, wd, mu);
    m_Internal.Accumulate<false, VThird, VIsotropic>(is, js, m_Field.data(), inside, n, wx, wy, wd, mu);
    m_External.Accumulate<false, VThird, VIsotropic>(is, js, m_Negated.data(), 0, inside, wx, wy, wd, mu);
    m_External.Accumulate<true, VThird, VIsotropic>(is, js, m_Negated.data(), inside, n, wx, wy, wd, mu);
  }
  DGI_ALWAYS_INLINE void
  AccumulateAll(std::size_t inside, std::size_t n, Real wx, Real wy, Real wd, Real mu)
  {
    if (m_Third)
    {
      if (wx == wy)
      {
        AccumulateAll<true, true>(inside, n, wx, wy, wd, mu);
      }
      else
      {
        AccumulateAll<true, false>(inside, n, wx, wy, wd, mu);
      }
    }
    else if (wx == wy)
    {
      AccumulateAll<false, true>(inside, n, wx, wy, wd, mu);
    }
    else
    {
      AccumulateAll<false, false>(inside, n, wx, wy, wd, mu);
    }
  }
#if DGI_DISPATCH_AVX2
  /** The same loops compiled for AVX2 (eight floats a step), chosen at run time where the
   * processor has it. Without FMA, which would round differently: both give the same bits. */
  __attribute__((target("avx2"))) void
  AccumulateAllAvx2(std::size_t inside, std::size_t n, Real wx, Real wy, Real wd, Real mu)
  {
    AccumulateAll(inside, n, wx, wy, wd, mu);
  }
#endif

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
inline bool
LocalCentroid(const std::vector<CorrespondingDisc> & discs,
              const SectionPose &                    pose,
              const ChamferMetric<2> &               metric,
              double                                 mu,
              double                                 i,
              double                                 j,
              double                                 dp,
              section_math::Vec3 &                   centroid)
{
  double sum = 0.0;
  double ci = 0.0, cj = 0.0;
  for (const auto & d : discs)
  {
    if (!d.Disc.Internal)
    {
      continue;
    }
    const double l = metric.Length({ i - d.Disc.Centre[0], j - d.Disc.Centre[1] });
    const double e = l - std::abs(d.Disc.Radius - dp);
    const double w = 1.0 / (e * e + mu);
    sum += w;
    ci += w * d.Disc.Centre[0];
    cj += w * d.Disc.Centre[1];
  }
  if (!(sum > 0.0))
  {
    return false;
  }
  centroid = pose.ToPhysical(ci / sum, cj / sum);
  return true;
}

/** The point-correspondence fields of a pair of neighbouring sections: on A towards B and on
 * B towards A, computed once per pair on the band where the interpolated result can be inside,
 * and the discs behind them. */
struct PairCorrespondence
{
  CorrespondenceField OnA;
  CorrespondenceField OnB;
  /** A bound on the length of the moving vector of any ray of the pair, (c_A - c_B) / 2: the
   * mean of the two fields' longest vectors. */
  double                         Reach{ 0.0 };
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
inline CorrespondenceField
FindBand(const SectionPose &        self,
         const SectionPose &        other,
         const section_math::Vec3 & direction,
         const CrossSection &       selfSection,
         const CrossSection &       otherSection,
         const BandBound &          bound,
         BandPixels &               band,
         bool                       inPlaneValues)
{
  const auto &               size = self.Size;
  std::array<std::size_t, 2> lo{ size[0], size[1] }, hi{ 0, 0 };
  // Room for every pixel (the lists are per thread and reused), written through plain
  // pointers.
  const std::size_t pixels = size[0] * size[1];
  for (auto * list : { &band.I, &band.J, &band.D, &band.OutsideI, &band.OutsideJ, &band.OutsideD })
  {
    list->resize(pixels);
  }
  double *    bandI = band.I.data();
  double *    bandJ = band.J.data();
  double *    bandD = band.D.data();
  double *    outsideI = band.OutsideI.data();
  double *    outsideJ = band.OutsideJ.data();
  double *    outsideD = band.OutsideD.data();
  std::size_t inside = 0, outside = 0;
  const auto  projection = SectionPairGeometry::ProjectionSteps(self, other, direction);
  // Parallel sections of one grid project pixel onto pixel: read the neighbour directly.
  const bool onPixels = projection.StepI[0] == 1.0 && projection.StepI[1] == 0.0 && projection.StepJ[0] == 0.0 &&
                        projection.StepJ[1] == 1.0 && projection.Origin[0] == 0.0 && projection.Origin[1] == 0.0 &&
                        other.Size == size;
  // The row's first and last band pixel (pixels are taken in increasing i).
  std::size_t rowFirst = size[0], rowLast = 0;
  auto        take = [&](std::size_t i, std::size_t j, double v) {
    rowFirst = std::min(rowFirst, i);
    rowLast = i;
    if (v > 0.0)
    {
      bandI[inside] = static_cast<double>(i);
      bandJ[inside] = static_cast<double>(j);
      bandD[inside++] = v;
    }
    else
    {
      outsideI[outside] = static_cast<double>(i);
      outsideJ[outside] = static_cast<double>(j);
      outsideD[outside++] = v;
    }
  };
  auto endRow = [&](std::size_t j) {
    if (rowFirst <= rowLast)
    {
      lo = { std::min(lo[0], rowFirst), std::min(lo[1], j) };
      hi = { std::max(hi[0], rowLast + 1), std::max(hi[1], j + 1) };
    }
    rowFirst = size[0];
    rowLast = 0;
  };
  // ... and where both sections' boxes are the whole grid, straight from their boxes.
  auto wholeGrid = [&size](const CrossSection & c) {
    return !c.IsEmpty() && c.GetBoxIndex()[0] == 0 && c.GetBoxIndex()[1] == 0 && c.GetBoxSize() == size;
  };
  if (onPixels && wholeGrid(selfSection) && wholeGrid(otherSection))
  {
    const float * selfData = selfSection.GetBoxData();
    const float * otherData = otherSection.GetBoxData();
    for (std::size_t j = 0, p = 0; j < size[1]; ++j)
    {
      for (std::size_t i = 0; i < size[0]; ++i, ++p)
      {
        const double v = selfData[p];
        if (v + bound.Margin >= 0.0 || bound.CanBeInside(v, otherData[p]))
        {
          take(i, j, v);
        }
      }
      endRow(j);
    }
  }
  else
  {
    for (std::size_t j = 0; j < size[1]; ++j)
    {
      const double rowI = projection.Origin[0] + static_cast<double>(j) * projection.StepJ[0];
      const double rowJ = projection.Origin[1] + static_cast<double>(j) * projection.StepJ[1];
      for (std::size_t i = 0; i < size[0]; ++i)
      {
        const double v = selfSection.SampleAtPixel(i, j);
        // The neighbour is read only where the section alone does not decide.
        if (v + bound.Margin >= 0.0 ||
            bound.CanBeInside(v,
                              onPixels ? otherSection.SampleAtPixel(i, j)
                                       : otherSection.Sample(rowI + static_cast<double>(i) * projection.StepI[0],
                                                             rowJ + static_cast<double>(i) * projection.StepI[1])))
        {
          take(i, j, v);
        }
      }
      endRow(j);
    }
  }
  std::copy(outsideI, outsideI + outside, bandI + inside);
  std::copy(outsideJ, outsideJ + outside, bandJ + inside);
  std::copy(outsideD, outsideD + outside, bandD + inside);
  band.Inside = inside;
  band.Count = inside + outside;
  if (hi[0] <= lo[0])
  {
    return CorrespondenceField();
  }
  // With `inPlaneValues` (sums of vectors along the two planes' axes), a physical axis across
  // both planes is one along which every value is zero.
  int zero = -1;
  for (unsigned int c = 0; c < 3 && inPlaneValues && zero < 0; ++c)
  {
    if (self.Axis[0][c] == 0.0 && self.Axis[1][c] == 0.0 && other.Axis[0][c] == 0.0 && other.Axis[1][c] == 0.0)
    {
      zero = static_cast<int>(c);
    }
  }
  return CorrespondenceField(lo, { hi[0] - lo[0], hi[1] - lo[1] }, zero);
}

/** The band pixels of FindBand, kept per thread from one field to the next (for speed):
 * made afresh for each of a run's fields they kept landing on new pages, and a first run in a
 * fresh process pays a page fault for each new page (some microseconds on a virtual
 * machine). */
inline BandPixels &
BandScratchOfThisThread()
{
  thread_local BandPixels scratch;
  return scratch;
}

/** The field of `self` on its band, value(i, j) at each band pixel. */
template <typename TValue>
CorrespondenceField
FillBand(const SectionPose &        self,
         const SectionPose &        other,
         const section_math::Vec3 & direction,
         const CrossSection &       selfSection,
         const CrossSection &       otherSection,
         const BandBound &          bound,
         TValue                     value)
{
  BandPixels &        band = BandScratchOfThisThread();
  CorrespondenceField field = FindBand(self, other, direction, selfSection, otherSection, bound, band, false);
  for (std::size_t q = 0; q < band.Count; ++q)
  {
    const auto i = static_cast<std::size_t>(band.I[q]);
    const auto j = static_cast<std::size_t>(band.J[q]);
    field.Set(i, j, value(i, j));
  }
  return field;
}

/** The point correspondence of `self` (equations 4-7 from its discs) on its band, in runs of
 * 256 band pixels (for speed: long enough for the vectorised loop, which on a
 * small section's short rows spent much of its time in its scalar remainder, and short enough for
 * its sums to stay in the first-level cache). */
inline CorrespondenceField
FillBandWithPointCorrespondence(const SectionPose &                    self,
                                const SectionPose &                    other,
                                const section_math::Vec3 &             direction,
                                const CrossSection &                   selfSection,
                                const CrossSection &                   otherSection,
                                const BandBound &                      bound,
                                const std::vector<CorrespondingDisc> & discs,
                                const ChamferMetric<2> &               metric,
                                double                                 mu)
{
  constexpr std::size_t   chunkPixels = 256;
  BandPixels &            band = BandScratchOfThisThread();
  CorrespondenceField     field = FindBand(self, other, direction, selfSection, otherSection, bound, band, true);
  PointCorrespondenceRows rows(discs, metric, mu);
  std::vector<section_math::Vec3> values;
  for (std::size_t start = 0; start < band.Count; start += chunkPixels)
  {
    const std::size_t n = std::min(chunkPixels, band.Count - start);
    const std::size_t inside = band.Inside > start ? std::min(n, band.Inside - start) : 0;
    values.resize(n);
    rows.EvaluatePartitioned(
      band.I.data() + start, band.J.data() + start, band.D.data() + start, inside, n, values.data());
    for (std::size_t q = 0; q < n; ++q)
    {
      field.Set(static_cast<std::size_t>(band.I[start + q]), static_cast<std::size_t>(band.J[start + q]), values[q]);
    }
  }
  return field;
}
/** One section of a pair as the earlier method's local centroids read it: its pose, distances,
 * discs, chamfer metric and mu. */
struct PairSide
{
  const SectionPose &                    Pose;
  const CrossSection &                   Section;
  const std::vector<CorrespondingDisc> & Discs;
  const ChamferMetric<2> &               Metric;
  double                                 Mu;
};

/** The earlier method's correspondence at pixel (i, j) of `self`: c(p) = LC_other(p_other) -
 * LC_self(p), its in-plane part; zero where either local centroid is undefined. */
inline section_math::Vec3
LocalCentroidVector(const PairSide &           self,
                    const PairSide &           other,
                    const section_math::Vec3 & direction,
                    double                     i,
                    double                     j)
{
  double oi, oj;
  SectionPairGeometry::Project(self.Pose, other.Pose, direction, i, j, oi, oj);
  section_math::Vec3 own, theirs;
  if (!LocalCentroid(self.Discs, self.Pose, self.Metric, self.Mu, i, j, self.Section.Sample(i, j), own) ||
      !LocalCentroid(other.Discs, other.Pose, other.Metric, other.Mu, oi, oj, other.Section.Sample(oi, oj), theirs))
  {
    return section_math::Vec3{ 0.0, 0.0, 0.0 };
  }
  const section_math::Vec3 d = section_math::Sub(theirs, own);
  return section_math::Sub(d, section_math::Scale(self.Pose.Normal, section_math::Dot(d, self.Pose.Normal)));
}
} // namespace correspondence_detail

/** Builds the fields of a pair from the discs (with their priors, if any, already set):
 * disc correspondences (equations 1-3) first, then the point correspondence on each
 * section's band (equations 4-7), or the local-centroid vectors of the earlier method. */
inline PairCorrespondence
BuildPairCorrespondence(const CrossSection &           sectionA,
                        const CrossSection &           sectionB,
                        std::vector<CorrespondingDisc> discsA,
                        std::vector<CorrespondingDisc> discsB,
                        CorrespondenceFieldKind        kind,
                        double                         bandMarginPixels = 2.0)
{
  PairCorrespondence        result;
  const SectionPose &       poseA = sectionA.GetPose();
  const SectionPose &       poseB = sectionB.GetPose();
  const SectionPairGeometry geometry(poseA, poseB);
  const section_math::Vec3  direction = section_math::Add(poseA.Normal, poseB.Normal);
  const ChamferMetric<2>    metricA(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, poseA.Spacing);
  const ChamferMetric<2>    metricB(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, poseB.Spacing);
  const double              muA = std::pow(std::min(poseA.Spacing[0], poseA.Spacing[1]), 2);
  const double              muB = std::pow(std::min(poseB.Spacing[0], poseB.Spacing[1]), 2);
  const double              margin =
    bandMarginPixels * std::max({ poseA.Spacing[0], poseA.Spacing[1], poseB.Spacing[0], poseB.Spacing[1] });

  const double lipschitz = sectionA.GetLipschitzBound() + sectionB.GetLipschitzBound();
  auto         bandBound = [&](double reach) {
    // The relative margin covers the rounding of the bound's terms.
    return correspondence_detail::BandBound{ reach * lipschitz * (1.0 + 1e-6), margin };
  };

  if (kind == CorrespondenceFieldKind::PointCorrespondence)
  {
    ComputeDiscCorrespondences(geometry, sectionA, sectionB, discsA, discsB);
    double reach = 0.0;
    for (const auto * list : { &discsA, &discsB })
    {
      for (const auto & d : *list)
      {
        if (d.Corresponds)
        {
          reach = std::max(reach, std::sqrt(section_math::Dot(d.Vector, d.Vector)));
        }
      }
    }
    if (reach > 0.0)
    {
      const auto band = bandBound(reach);
      result.OnA = correspondence_detail::FillBandWithPointCorrespondence(
        poseA, poseB, direction, sectionA, sectionB, band, discsA, metricA, muA);
      result.OnB = correspondence_detail::FillBandWithPointCorrespondence(
        poseB, poseA, direction, sectionB, sectionA, band, discsB, metricB, muB);
    }
  }
  else
  {
    const correspondence_detail::PairSide a{ poseA, sectionA, discsA, metricA, muA };
    const correspondence_detail::PairSide b{ poseB, sectionB, discsB, metricB, muB };
    double                                reach = 0.0;
    for (const auto & d : discsA)
    {
      const auto v = correspondence_detail::LocalCentroidVector(a, b, direction, d.Disc.Centre[0], d.Disc.Centre[1]);
      reach = std::max(reach, std::sqrt(section_math::Dot(v, v)) + d.Disc.Radius);
    }
    for (const auto & d : discsB)
    {
      const auto v = correspondence_detail::LocalCentroidVector(b, a, direction, d.Disc.Centre[0], d.Disc.Centre[1]);
      reach = std::max(reach, std::sqrt(section_math::Dot(v, v)) + d.Disc.Radius);
    }
    if (reach > 0.0)
    {
      result.OnA = correspondence_detail::FillBand(
        poseA, poseB, direction, sectionA, sectionB, bandBound(reach), [&](std::size_t i, std::size_t j) {
          return correspondence_detail::LocalCentroidVector(
            a, b, direction, static_cast<double>(i), static_cast<double>(j));
        });
      result.OnB = correspondence_detail::FillBand(
        poseB, poseA, direction, sectionB, sectionA, bandBound(reach), [&](std::size_t i, std::size_t j) {
          return correspondence_detail::LocalCentroidVector(
            b, a, direction, static_cast<double>(i), static_cast<double>(j));
        });
    }
  }
  result.Reach = 0.5 * (result.OnA.GetMaximumLength() + result.OnB.GetMaximumLength());
  result.DiscsA = std::move(discsA);
  result.DiscsB = std::move(discsB);
  return result;
}

} // namespace dgi

#undef DGI_DISPATCH_AVX2
#undef DGI_ALWAYS_INLINE

#endif
