/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkDiscCorrespondence.h"

#include <algorithm>
#include <cmath>
#include <utility>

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
namespace
{
using section_math::Vec3;
using Real = correspondence_detail::DiscSums::Real;

// ---- Disc correspondences (equations 1-3) ----

/** The discs of two sections paired for equations 1-3. Construction projects each section's
 * disc centres onto the other and samples there the other section's field (d_b and d_a where a
 * pair has no alignment prior, so each is sampled once); SumPairs adds every admissible pair's
 * weighted vectors; Finish stores each disc's mean vector. */
class DiscPairing
{
public:
  DiscPairing(const SectionPairGeometry &      geometry,
              const CrossSection &             sectionA,
              const CrossSection &             sectionB,
              std::vector<CorrespondingDisc> & discsA,
              std::vector<CorrespondingDisc> & discsB)
    : m_PoseA(geometry.GetA())
    , m_PoseB(geometry.GetB())
    , m_SectionA(sectionA)
    , m_SectionB(sectionB)
    , m_DiscsA(discsA)
    , m_DiscsB(discsB)
    , m_Metric(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, m_PoseA.Spacing)
    , m_Mu(PixelSquared(m_PoseA))
    , m_BOnA(discsB.size())
    , m_AOnB(discsA.size())
    , m_PlainDb(discsB.size())
    , m_PlainDa(discsA.size())
    , m_SumA(discsA.size(), Vec3{})
    , m_SumB(discsB.size(), Vec3{})
    , m_WeightA(discsA.size(), 0.0)
    , m_WeightB(discsB.size(), 0.0)
  {
    for (std::size_t k = 0; k < discsB.size(); ++k)
    {
      geometry.BToA(discsB[k].Disc.Centre[0], discsB[k].Disc.Centre[1], m_BOnA[k][0], m_BOnA[k][1]);
      m_PlainDb[k] = FieldForKind(sectionA, discsB[k].Disc.Internal, m_BOnA[k][0], m_BOnA[k][1]);
    }
    for (std::size_t k = 0; k < discsA.size(); ++k)
    {
      geometry.AToB(discsA[k].Disc.Centre[0], discsA[k].Disc.Centre[1], m_AOnB[k][0], m_AOnB[k][1]);
      m_PlainDa[k] = FieldForKind(sectionB, discsA[k].Disc.Internal, m_AOnB[k][0], m_AOnB[k][1]);
    }
  }

  /** Every pair of discs of one kind whose labels do not differ, in increasing index of A's
   * discs and then of B's (the order of the sums). */
  void
  SumPairs()
  {
    std::array<std::vector<std::size_t>, 2> ofKindB;
    std::vector<char>                       noPriorB(m_DiscsB.size());
    for (std::size_t kb = 0; kb < m_DiscsB.size(); ++kb)
    {
      ofKindB[m_DiscsB[kb].Disc.Internal ? 0 : 1].push_back(kb);
      noPriorB[kb] = IsZero(m_DiscsB[kb].Prior);
    }
    for (std::size_t ka = 0; ka < m_DiscsA.size(); ++ka)
    {
      const bool noPriorA = IsZero(m_DiscsA[ka].Prior);
      for (const std::size_t kb : ofKindB[m_DiscsA[ka].Disc.Internal ? 0 : 1])
      {
        if (m_DiscsA[ka].Label && m_DiscsB[kb].Label && m_DiscsA[ka].Label != m_DiscsB[kb].Label)
        {
          continue;
        }
        this->AddPair(ka, kb, noPriorA && noPriorB[kb]);
      }
    }
  }

  /** Each disc's correspondence: the weighted mean of its pairs' vectors, or its prior where no
   * pair is admissible (a disc with neither is ignored). */
  void
  Finish()
  {
    Finish(m_DiscsA, m_SumA, m_WeightA);
    Finish(m_DiscsB, m_SumB, m_WeightB);
  }

private:
  /** The square of the chamfer length of one pixel of `pose`. */
  static double
  PixelSquared(const SectionPose & pose)
  {
    const double pixel = std::min(pose.Spacing[0], pose.Spacing[1]);
    return pixel * pixel;
  }
  static bool
  IsZero(const Vec3 & v)
  {
    return v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0;
  }

  /** Equations 1-3 for discs ka of A and kb of B: the coverage errors, measured after moving B
   * by the pair's mean prior; where both are below the radii, the pair's weight times the
   * true vectors between the discs (in A's plane from a to b, in B's from b to a). */
  void
  AddPair(std::size_t ka, std::size_t kb, bool noPrior)
  {
    const MaximalDisc & a = m_DiscsA[ka].Disc;
    const MaximalDisc & b = m_DiscsB[kb].Disc;
    // Mean alignment prior of the pair, A -> B, in A's and B's pixel units.
    double sAi = 0.0, sAj = 0.0, sBi = 0.0, sBj = 0.0;
    if (!noPrior)
    {
      const Vec3 s = (m_DiscsA[ka].Prior - m_DiscsB[kb].Prior) * 0.5;
      SectionPairGeometry::ToPixelVector(m_PoseA, s, sAi, sAj);
      SectionPairGeometry::ToPixelVector(m_PoseB, s, sBi, sBj);
    }
    const double li = m_BOnA[kb][0] - sAi - a.Centre[0];
    const double lj = m_BOnA[kb][1] - sAj - a.Centre[1];
    const double length = m_Metric.Length({ li, lj });
    const double db =
      noPrior ? m_PlainDb[kb] : FieldForKind(m_SectionA, a.Internal, m_BOnA[kb][0] - sAi, m_BOnA[kb][1] - sAj);
    const double ea = length - std::abs(a.Radius - db);
    if (!(ea < a.Radius))
    {
      return;
    }
    const double da =
      noPrior ? m_PlainDa[ka] : FieldForKind(m_SectionB, b.Internal, m_AOnB[ka][0] + sBi, m_AOnB[ka][1] + sBj);
    const double eb = length - std::abs(b.Radius - da);
    if (!(eb < b.Radius))
    {
      return;
    }
    const double w = 1.0 / (ea * ea + m_Mu) + 1.0 / (eb * eb + m_Mu);
    const Vec3   lab =
      SectionPairGeometry::ToPhysicalVector(m_PoseA, m_BOnA[kb][0] - a.Centre[0], m_BOnA[kb][1] - a.Centre[1]);
    const Vec3 lba =
      SectionPairGeometry::ToPhysicalVector(m_PoseB, m_AOnB[ka][0] - b.Centre[0], m_AOnB[ka][1] - b.Centre[1]);
    m_SumA[ka] = m_SumA[ka] + (lab * w);
    m_SumB[kb] = m_SumB[kb] + (lba * w);
    m_WeightA[ka] += w;
    m_WeightB[kb] += w;
  }

  static void
  Finish(std::vector<CorrespondingDisc> & discs, const std::vector<Vec3> & sums, const std::vector<double> & weights)
  {
    for (std::size_t k = 0; k < discs.size(); ++k)
    {
      discs[k].WeightSum = weights[k];
      if (weights[k] > 0.0)
      {
        discs[k].Vector = sums[k] * (1.0 / weights[k]);
        discs[k].Corresponds = true;
      }
      else
      {
        discs[k].Vector = discs[k].Prior;
        discs[k].Corresponds = (discs[k].Prior * discs[k].Prior) > 0.0;
      }
    }
  }

  const SectionPose &                m_PoseA;
  const SectionPose &                m_PoseB;
  const CrossSection &               m_SectionA;
  const CrossSection &               m_SectionB;
  std::vector<CorrespondingDisc> &   m_DiscsA;
  std::vector<CorrespondingDisc> &   m_DiscsB;
  const ChamferMetric<2>             m_Metric;
  const double                       m_Mu; // square of the chamfer length of one pixel
  std::vector<std::array<double, 2>> m_BOnA, m_AOnB;
  std::vector<double>                m_PlainDb, m_PlainDa;
  std::vector<Vec3>                  m_SumA, m_SumB;
  std::vector<double>                m_WeightA, m_WeightB;
};

// ---- Point correspondence (equations 4-7) ----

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
    return wInt > 0.0 ? (cInt * (1.0 / wInt)) : section_math::Vec3{};
  }
  cExt = cExt * (1.0 / wExt);
  lExt /= wExt;
  if (wInt > 0.0)
  {
    cInt = cInt * (1.0 / wInt);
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
  return (cInt * alphaInt) + (cExt * (1.0 - alphaInt));
}

/** The sums of pixels [begin, end) over the discs of `table`: their weighted lengths too if
 * `VLength`, the third components if `VThird`. `VIsotropic`: the chamfer weights of the two
 * axes are equal. */
template <bool VLength, bool VThird, bool VIsotropic, bool VFirst>
DGI_ALWAYS_INLINE void
AccumulateDisc(const correspondence_detail::DiscSums & table,
               std::size_t                             k,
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
  const Real ci = table.I[k];
  const Real cj = table.J[k];
  const Real r = table.Radius[k];
  const Real vx = table.Vector[0][k], vy = table.Vector[1][k], vz = table.Vector[2][k];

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

template <bool VLength, bool VThird, bool VIsotropic>
DGI_ALWAYS_INLINE void
Accumulate(correspondence_detail::DiscSums & table,
           const Real * __restrict is,
           const Real * __restrict js,
           const Real * __restrict field,
           std::size_t begin,
           std::size_t end,
           Real        wx,
           Real        wy,
           Real        wd,
           Real        mu)
{
  Real * __restrict weight = table.Weight.data();
  Real * __restrict length = table.Length.data();
  Real * __restrict sx = table.Sum[0].data();
  Real * __restrict sy = table.Sum[1].data();
  Real * __restrict sz = table.Sum[2].data();
  if (table.I.empty())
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
    table, 0, is, js, field, begin, end, wx, wy, wd, mu, weight, length, sx, sy, sz);
  for (std::size_t k = 1; k < table.I.size(); ++k)
  {
    AccumulateDisc<VLength, VThird, VIsotropic, false>(
      table, k, is, js, field, begin, end, wx, wy, wd, mu, weight, length, sx, sy, sz);
  }
}

/** What the accumulation of a run reads: the pixels (single precision), the section's field
 * and its negation, and which of the first `Inside` of `N` pixels are inside. */
struct PixelRun
{
  const Real * I;
  const Real * J;
  const Real * Field;
  const Real * Negated;
  std::size_t  Inside;
  std::size_t  N;
};

/** The four sums of a run: internal and external discs over the inside and the outside
 * pixels (the lengths where equation 4 needs them). */
template <bool VThird, bool VIsotropic>
DGI_ALWAYS_INLINE void
AccumulateAll(correspondence_detail::DiscSums & internal,
              correspondence_detail::DiscSums & external,
              const PixelRun &                  run,
              Real                              wx,
              Real                              wy,
              Real                              wd,
              Real                              mu)
{
  const std::size_t inside = run.Inside, n = run.N;
  Accumulate<true, VThird, VIsotropic>(internal, run.I, run.J, run.Field, 0, inside, wx, wy, wd, mu);
  Accumulate<false, VThird, VIsotropic>(internal, run.I, run.J, run.Field, inside, n, wx, wy, wd, mu);
  Accumulate<false, VThird, VIsotropic>(external, run.I, run.J, run.Negated, 0, inside, wx, wy, wd, mu);
  Accumulate<true, VThird, VIsotropic>(external, run.I, run.J, run.Negated, inside, n, wx, wy, wd, mu);
}
DGI_ALWAYS_INLINE void
AccumulateAll(correspondence_detail::DiscSums & internal,
              correspondence_detail::DiscSums & external,
              const PixelRun &                  run,
              bool                              third,
              Real                              wx,
              Real                              wy,
              Real                              wd,
              Real                              mu)
{
  if (third)
  {
    if (wx == wy)
    {
      AccumulateAll<true, true>(internal, external, run, wx, wy, wd, mu);
    }
    else
    {
      AccumulateAll<true, false>(internal, external, run, wx, wy, wd, mu);
    }
  }
  else if (wx == wy)
  {
    AccumulateAll<false, true>(internal, external, run, wx, wy, wd, mu);
  }
  else
  {
    AccumulateAll<false, false>(internal, external, run, wx, wy, wd, mu);
  }
}
#if DGI_DISPATCH_AVX2
/** The same loops compiled for AVX2 (eight floats a step), chosen at run time where the
 * processor has it. Without FMA, which would round differently: both give the same bits. */
__attribute__((target("avx2"))) void
AccumulateAllAvx2(correspondence_detail::DiscSums & internal,
                  correspondence_detail::DiscSums & external,
                  const PixelRun &                  run,
                  bool                              third,
                  Real                              wx,
                  Real                              wy,
                  Real                              wd,
                  Real                              mu)
{
  AccumulateAll(internal, external, run, third, wx, wy, wd, mu);
}
#endif

// ---- Bands ----

/** Collects the pixels of a band (FindBand) as a scan offers them, row by row in increasing
 * i: inside ones (D > 0) straight into the band's lists, outside ones apart, and the box of
 * the rows' first and last band pixels. The lists are written through plain pointers. */
class BandCollector
{
public:
  BandCollector(correspondence_detail::BandPixels & band, const std::array<std::size_t, 2> & size)
    : m_Band(band)
    , m_Size(size)
    , m_Lo{ size[0], size[1] }
  {
    m_RowFirst = size[0];
    this->RoomForARow();
  }

  void
  Take(std::size_t i, std::size_t j, double v)
  {
    m_RowFirst = std::min(m_RowFirst, i);
    m_RowLast = i;
    if (v > 0.0)
    {
      m_BandI[m_Inside] = static_cast<double>(i);
      m_BandJ[m_Inside] = static_cast<double>(j);
      m_BandD[m_Inside++] = v;
    }
    else
    {
      m_OutsideI[m_Outside] = static_cast<double>(i);
      m_OutsideJ[m_Outside] = static_cast<double>(j);
      m_OutsideD[m_Outside++] = v;
    }
  }
  void
  EndRow(std::size_t j)
  {
    if (m_RowFirst <= m_RowLast)
    {
      m_Lo = { std::min(m_Lo[0], m_RowFirst), std::min(m_Lo[1], j) };
      m_Hi = { std::max(m_Hi[0], m_RowLast + 1), std::max(m_Hi[1], j + 1) };
    }
    m_RowFirst = m_Size[0];
    m_RowLast = 0;
    this->RoomForARow();
  }

  /** Appends the outside pixels after the inside ones and returns the field over the band's
   * box (empty where the band is), not storing `zeroComponent` (-1: store all three). */
  CorrespondenceField
  Finish(int zeroComponent)
  {
    std::copy(m_OutsideI, m_OutsideI + m_Outside, m_BandI + m_Inside);
    std::copy(m_OutsideJ, m_OutsideJ + m_Outside, m_BandJ + m_Inside);
    std::copy(m_OutsideD, m_OutsideD + m_Outside, m_BandD + m_Inside);
    m_Band.Inside = m_Inside;
    m_Band.Count = m_Inside + m_Outside;
    if (m_Hi[0] <= m_Lo[0])
    {
      return CorrespondenceField();
    }
    return CorrespondenceField(m_Lo, { m_Hi[0] - m_Lo[0], m_Hi[1] - m_Lo[1] }, zeroComponent);
  }

private:
  /** The lists (per thread, reused) grow to the largest band seen, not to the grid: a small
   * object's band on a 512 x 512 grid is a few thousand pixels, and room for every pixel took
   * 12.6 MB per thread. Before each row there is room for a whole row more, so that Take needs
   * no test; the inside lists also hold the outside pixels at the end (Finish). */
  void
  RoomForARow()
  {
    auto grow = [](std::vector<double> & list, std::size_t needed) {
      if (list.size() < needed)
      {
        list.resize(std::max(needed, 2 * list.size()));
      }
    };
    const std::size_t all = m_Inside + m_Outside + m_Size[0];
    grow(m_Band.I, all);
    grow(m_Band.J, all);
    grow(m_Band.D, all);
    grow(m_Band.OutsideI, m_Outside + m_Size[0]);
    grow(m_Band.OutsideJ, m_Outside + m_Size[0]);
    grow(m_Band.OutsideD, m_Outside + m_Size[0]);
    m_BandI = m_Band.I.data();
    m_BandJ = m_Band.J.data();
    m_BandD = m_Band.D.data();
    m_OutsideI = m_Band.OutsideI.data();
    m_OutsideJ = m_Band.OutsideJ.data();
    m_OutsideD = m_Band.OutsideD.data();
  }

  correspondence_detail::BandPixels & m_Band;
  std::array<std::size_t, 2>          m_Size;
  std::array<std::size_t, 2>          m_Lo;
  std::array<std::size_t, 2>          m_Hi{ { 0, 0 } };
  std::size_t                         m_RowFirst;
  std::size_t                         m_RowLast{ 0 };
  std::size_t                         m_Inside{ 0 };
  std::size_t                         m_Outside{ 0 };
  double *                            m_BandI;
  double *                            m_BandJ;
  double *                            m_BandD;
  double *                            m_OutsideI;
  double *                            m_OutsideJ;
  double *                            m_OutsideD;
};

/** Whether two non-empty sections of one grid hold their fields over the same box, and no
 * pixel beyond it can be in the band: the box covers the grid, or every value beyond it is
 * below the largest on the box's border (the far-point rule subtracts the distance to the
 * box), and two such values cannot be inside (CanBeInside rises with both). */
bool
BandLiesInTheSameBox(const CrossSection &                     selfSection,
                     const CrossSection &                     otherSection,
                     const std::array<std::size_t, 2> &       size,
                     const correspondence_detail::BandBound & bound)
{
  if (selfSection.IsEmpty() || otherSection.IsEmpty() || selfSection.GetBoxIndex() != otherSection.GetBoxIndex() ||
      selfSection.GetBoxSize() != otherSection.GetBoxSize())
  {
    return false;
  }
  const auto & index = selfSection.GetBoxIndex();
  const auto & box = selfSection.GetBoxSize();
  if (index[0] == 0 && index[1] == 0 && box == size)
  {
    return true;
  }
  auto border = [&](const CrossSection & section) {
    float largest = std::numeric_limits<float>::lowest();
    for (std::size_t i = 0; i < box[0]; ++i)
    {
      largest = std::max({ largest, section.GetBoxValue(i, 0), section.GetBoxValue(i, box[1] - 1) });
    }
    for (std::size_t j = 0; j < box[1]; ++j)
    {
      largest = std::max({ largest, section.GetBoxValue(0, j), section.GetBoxValue(box[0] - 1, j) });
    }
    return static_cast<double>(largest);
  };
  return !bound.CanBeInside(border(selfSection), border(otherSection));
}

/** The band scan where both sections lie on one grid pixel onto pixel and the band lies in
 * their common box (BandLiesInTheSameBox): straight from their boxes. */
void
ScanSameBox(const CrossSection &                     selfSection,
            const CrossSection &                     otherSection,
            const correspondence_detail::BandBound & bound,
            BandCollector &                          collector)
{
  const float * selfData = selfSection.GetBoxData();
  const float * otherData = otherSection.GetBoxData();
  const auto &  index = selfSection.GetBoxIndex();
  const auto &  box = selfSection.GetBoxSize();
  for (std::size_t j = 0, p = 0; j < box[1]; ++j)
  {
    for (std::size_t i = 0; i < box[0]; ++i, ++p)
    {
      const double v = selfData[p];
      if (v + bound.Margin >= 0.0 || bound.CanBeInside(v, otherData[p]))
      {
        collector.Take(i + index[0], j + index[1], v);
      }
    }
    collector.EndRow(j + index[1]);
  }
}

/** The band scan in general: each pixel's projection onto the neighbour stepped along the
 * row, the neighbour read only where the section alone does not decide. */
void
ScanProjected(const CrossSection &                          selfSection,
              const CrossSection &                          otherSection,
              const SectionPairGeometry::AffineProjection & projection,
              bool                                          onPixels,
              const std::array<std::size_t, 2> &            size,
              const correspondence_detail::BandBound &      bound,
              BandCollector &                               collector)
{
  for (std::size_t j = 0; j < size[1]; ++j)
  {
    const double rowI = projection.Origin[0] + static_cast<double>(j) * projection.StepJ[0];
    const double rowJ = projection.Origin[1] + static_cast<double>(j) * projection.StepJ[1];
    for (std::size_t i = 0; i < size[0]; ++i)
    {
      const double v = selfSection.SampleAtPixel(i, j);
      if (v + bound.Margin >= 0.0 ||
          bound.CanBeInside(v,
                            onPixels ? otherSection.SampleAtPixel(i, j)
                                     : otherSection.Sample(rowI + static_cast<double>(i) * projection.StepI[0],
                                                           rowJ + static_cast<double>(i) * projection.StepI[1])))
      {
        collector.Take(i, j, v);
      }
    }
    collector.EndRow(j);
  }
}

/** The physical axis across both planes (-1: none), along which sums of vectors along the
 * planes' axes are zero (CorrespondenceField does not store it). */
int
AxisAcrossBothPlanes(const SectionPose & self, const SectionPose & other)
{
  for (unsigned int c = 0; c < 3; ++c)
  {
    if (self.Axis[0][c] == 0.0 && self.Axis[1][c] == 0.0 && other.Axis[0][c] == 0.0 && other.Axis[1][c] == 0.0)
    {
      return static_cast<int>(c);
    }
  }
  return -1;
}

/** The band pixels of FindBand, kept per thread from one field to the next (for speed):
 * made afresh for each of a run's fields they kept landing on new pages, and a first run in a
 * fresh process pays a page fault for each new page (some microseconds on a virtual
 * machine). */
correspondence_detail::BandPixels &
BandScratchOfThisThread()
{
  thread_local correspondence_detail::BandPixels scratch;
  return scratch;
}

/** The field of `self` on its band, value(i, j) at each band pixel. */
template <typename TValue>
CorrespondenceField
FillBand(const SectionPose &                      self,
         const SectionPose &                      other,
         const section_math::Vec3 &               direction,
         const CrossSection &                     selfSection,
         const CrossSection &                     otherSection,
         const correspondence_detail::BandBound & bound,
         TValue                                   value)
{
  correspondence_detail::BandPixels & band = BandScratchOfThisThread();
  CorrespondenceField                 field =
    correspondence_detail::FindBand(self, other, direction, selfSection, otherSection, bound, band, false);
  for (std::size_t q = 0; q < band.Count; ++q)
  {
    const auto i = static_cast<std::size_t>(band.I[q]);
    const auto j = static_cast<std::size_t>(band.J[q]);
    field.Set(i, j, value(i, j));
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
section_math::Vec3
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
    return section_math::Vec3{};
  }
  const section_math::Vec3 d = theirs - own;
  return d - (self.Pose.Normal * (d * self.Pose.Normal));
}
} // namespace

void
ComputeDiscCorrespondences(const SectionPairGeometry &      geometry,
                           const CrossSection &             sectionA,
                           const CrossSection &             sectionB,
                           std::vector<CorrespondingDisc> & discsA,
                           std::vector<CorrespondingDisc> & discsB)
{
  DiscPairing pairing(geometry, sectionA, sectionB, discsA, discsB);
  pairing.SumPairs();
  pairing.Finish();
}

section_math::Vec3
PointCorrespondence(const std::vector<CorrespondingDisc> & discs,
                    const ChamferMetric<2> &               metric,
                    double                                 mu,
                    double                                 i,
                    double                                 j,
                    double                                 dp)
{
  double             wInt = 0.0, wExt = 0.0, lInt = 0.0, lExt = 0.0;
  section_math::Vec3 cInt{}, cExt{};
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
      cInt = cInt + (d.Vector * w);
    }
    else
    {
      wExt += w;
      lExt += w * l;
      cExt = cExt + (d.Vector * w);
    }
  }
  return CombinePointCorrespondence(wInt, lInt, cInt, wExt, lExt, cExt, dp);
}

namespace correspondence_detail
{
void
DiscSums::Resize(std::size_t n)
{
  Weight.resize(n);
  Length.resize(n);
  for (auto & c : Sum)
  {
    c.resize(n);
  }
}

bool
DiscSums::HasThirdComponent() const
{
  return std::any_of(Vector[2].begin(), Vector[2].end(), [](Real v) { return v != Real{ 0 }; });
}
} // namespace correspondence_detail

PointCorrespondenceRows::PointCorrespondenceRows(const std::vector<CorrespondingDisc> & discs,
                                                 const ChamferMetric<2> &               metric,
                                                 double                                 mu)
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

void
PointCorrespondenceRows::Evaluate(const double *       is,
                                  double               j,
                                  const double *       dp,
                                  std::size_t          n,
                                  section_math::Vec3 * out)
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

void
PointCorrespondenceRows::EvaluatePartitioned(const double *       is,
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
  const PixelRun run{ m_Is.data(), m_Js.data(), m_Field.data(), m_Negated.data(), inside, n };
#if DGI_DISPATCH_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2)
  {
    AccumulateAllAvx2(m_Internal, m_External, run, m_Third, wx, wy, wd, mu);
  }
  else
#endif
  {
    AccumulateAll(m_Internal, m_External, run, m_Third, wx, wy, wd, mu);
  }
  // The lengths are summed where equation 4 reads them (internal inside, external outside);
  // the third sums only where a vector has a third component.
  const Table & in = m_Internal;
  const Table & ex = m_External;
  for (std::size_t q = 0; q < n; ++q)
  {
    const bool positive = q < inside;
    out[q] =
      CombinePointCorrespondence(in.Weight[q],
                                 positive ? in.Length[q] : Real{ 0 },
                                 section_math::MakeVec3(in.Sum[0][q], in.Sum[1][q], m_Third ? in.Sum[2][q] : Real{ 0 }),
                                 ex.Weight[q],
                                 positive ? Real{ 0 } : ex.Length[q],
                                 section_math::MakeVec3(ex.Sum[0][q], ex.Sum[1][q], m_Third ? ex.Sum[2][q] : Real{ 0 }),
                                 dp[q]);
  }
}

bool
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

namespace correspondence_detail
{
CorrespondenceField
FindBand(const SectionPose &        self,
         const SectionPose &        other,
         const section_math::Vec3 & direction,
         const CrossSection &       selfSection,
         const CrossSection &       otherSection,
         const BandBound &          bound,
         BandPixels &               band,
         bool                       inPlaneValues)
{
  const auto &  size = self.Size;
  BandCollector collector(band, size);
  const auto    projection = SectionPairGeometry::ProjectionSteps(self, other, direction);
  // Parallel sections of one grid project pixel onto pixel: read the neighbour directly.
  const bool onPixels = projection.StepI[0] == 1.0 && projection.StepI[1] == 0.0 && projection.StepJ[0] == 0.0 &&
                        projection.StepJ[1] == 1.0 && projection.Origin[0] == 0.0 && projection.Origin[1] == 0.0 &&
                        other.Size == size;
  if (onPixels && BandLiesInTheSameBox(selfSection, otherSection, size, bound))
  {
    ScanSameBox(selfSection, otherSection, bound, collector);
  }
  else
  {
    ScanProjected(selfSection, otherSection, projection, onPixels, size, bound, collector);
  }
  return collector.Finish(inPlaneValues ? AxisAcrossBothPlanes(self, other) : -1);
}

CorrespondenceField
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
} // namespace correspondence_detail

double
LargestGap(const CrossSection & sectionA, const CrossSection & sectionB)
{
  const SectionPose &      poseA = sectionA.GetPose();
  const SectionPose &      poseB = sectionB.GetPose();
  const section_math::Vec3 d = poseA.Normal + poseB.Normal;
  const double             length = std::sqrt(d * d);
  double                   gap = 0.0;
  // From a point x of one plane along d to the other plane: |h_other(x)| / (n_other . d) |d|.
  auto corners = [&](const CrossSection & self, const SectionPose & other) {
    const double along = other.Normal * d;
    if (self.IsEmpty() || !(along > 0.0))
    {
      return;
    }
    // Over the whole grid, not the field's box: rays beyond the box can be in the band.
    const auto & size = self.GetPose().Size;
    for (const std::size_t i : { std::size_t{ 0 }, size[0] })
    {
      for (const std::size_t j : { std::size_t{ 0 }, size[1] })
      {
        const section_math::Vec3 x = self.GetPose().ToPhysical(static_cast<double>(i), static_cast<double>(j));
        gap = std::max(gap, std::abs(other.Height(x)) / along * length);
      }
    }
  };
  corners(sectionA, poseB);
  corners(sectionB, poseA);
  return gap;
}

PairCorrespondence
BuildPairCorrespondence(const CrossSection &           sectionA,
                        const CrossSection &           sectionB,
                        std::vector<CorrespondingDisc> discsA,
                        std::vector<CorrespondingDisc> discsB,
                        CorrespondenceFieldKind        kind,
                        double                         bandMarginPixels,
                        double                         curvature)
{
  PairCorrespondence        result;
  const SectionPose &       poseA = sectionA.GetPose();
  const SectionPose &       poseB = sectionB.GetPose();
  const SectionPairGeometry geometry(poseA, poseB);
  const section_math::Vec3  direction = poseA.Normal + poseB.Normal;
  const ChamferMetric<2>    metricA(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, poseA.Spacing);
  const ChamferMetric<2>    metricB(itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34, poseB.Spacing);
  const double              muA = std::pow(std::min(poseA.Spacing[0], poseA.Spacing[1]), 2);
  const double              muB = std::pow(std::min(poseB.Spacing[0], poseB.Spacing[1]), 2);
  const double              margin =
    bandMarginPixels * std::max({ poseA.Spacing[0], poseA.Spacing[1], poseB.Spacing[0], poseB.Spacing[1] });

  const double lipschitz = sectionA.GetLipschitzBound() + sectionB.GetLipschitzBound();
  result.LargestGap = curvature > 0.0 ? LargestGap(sectionA, sectionB) : 0.0;
  const double curved = curvature * result.LargestGap;
  auto         bandBound = [&](double reach) {
    // The relative margin covers the rounding of the bound's terms.
    return correspondence_detail::BandBound{ (reach * lipschitz + curved) * (1.0 + 1e-6), margin };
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
          reach = std::max(reach, std::sqrt(d.Vector * d.Vector));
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
    const PairSide a{ poseA, sectionA, discsA, metricA, muA };
    const PairSide b{ poseB, sectionB, discsB, metricB, muB };
    double         reach = 0.0;
    for (const auto & d : discsA)
    {
      const auto v = LocalCentroidVector(a, b, direction, d.Disc.Centre[0], d.Disc.Centre[1]);
      reach = std::max(reach, std::sqrt(v * v) + d.Disc.Radius);
    }
    for (const auto & d : discsB)
    {
      const auto v = LocalCentroidVector(b, a, direction, d.Disc.Centre[0], d.Disc.Centre[1]);
      reach = std::max(reach, std::sqrt(v * v) + d.Disc.Radius);
    }
    if (reach > 0.0)
    {
      result.OnA =
        FillBand(poseA, poseB, direction, sectionA, sectionB, bandBound(reach), [&](std::size_t i, std::size_t j) {
          return LocalCentroidVector(a, b, direction, static_cast<double>(i), static_cast<double>(j));
        });
      result.OnB =
        FillBand(poseB, poseA, direction, sectionB, sectionA, bandBound(reach), [&](std::size_t i, std::size_t j) {
          return LocalCentroidVector(b, a, direction, static_cast<double>(i), static_cast<double>(j));
        });
    }
  }
  result.Reach = 0.5 * (result.OnA.GetMaximumLength() + result.OnB.GetMaximumLength());
  result.DiscsA = std::move(discsA);
  result.DiscsB = std::move(discsB);
  return result;
}

} // namespace dgi
