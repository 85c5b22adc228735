/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCrossSection_h
#define itkCrossSection_h

#include "itkLargeArray.h"
#include "itkSignedChamferDistanceImageFilter.h"
#include "itkVector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace dgi
{

/** Physical points and vectors (mm, LPS) of the section and distance-function code: ITK's
 * vector, whose + and - add and subtract, and whose * scales by a number or, between two
 * vectors, is the dot product. */
namespace section_math
{
using Vec3 = itk::Vector<double, 3>;
/** The vector (x, y, z) (ITK 5.2's Vector has no list initialisation). */
inline Vec3
MakeVec3(double x, double y, double z)
{
  Vec3 v;
  v[0] = x;
  v[1] = y;
  v[2] = z;
  return v;
}
} // namespace section_math

/** \class SectionPose
 * \brief Where a planar cross-section lies in physical space (ITK's LPS millimetres).
 *
 * Pixel (i, j) of the section's grid sits at Origin + i*Spacing[0]*Axis[0] + j*Spacing[1]*Axis[1].
 * Normal is the unit normal, oriented along the sweep (from this section towards the next).
 * The in-plane axes are unit vectors orthogonal to the normal.
 * \ingroup DiscGuidedInterpolation
 */
struct SectionPose
{
  using Vec3 = section_math::Vec3;

  Vec3                       Origin{};
  std::array<Vec3, 2>        Axis{ { section_math::MakeVec3(1.0, 0.0, 0.0), section_math::MakeVec3(0.0, 1.0, 0.0) } };
  Vec3                       Normal{ section_math::MakeVec3(0.0, 0.0, 1.0) };
  std::array<double, 2>      Spacing{ { 1.0, 1.0 } };
  std::array<std::size_t, 2> Size{ { 0, 0 } };

  /** Signed distance of x from the plane along the normal (mm). */
  double
  Height(const Vec3 & x) const
  {
    return Normal * (x - Origin);
  }

  /** Continuous pixel coordinates of the orthogonal projection of x onto the plane. */
  void
  ToPixel(const Vec3 & x, double & i, double & j) const
  {
    const Vec3 r = x - Origin;
    i = (Axis[0] * r) / Spacing[0];
    j = (Axis[1] * r) / Spacing[1];
  }

  /** Physical point of continuous pixel coordinates (i, j). */
  Vec3
  ToPhysical(double i, double j) const
  {
    return Origin + ((Axis[0] * (i * Spacing[0])) + (Axis[1] * (j * Spacing[1])));
  }
};

/** Pose of slice `slice` orthogonal to image axis `axis` of a 3-D image: the in-plane axes are
 * the two other image axes in increasing order, the normal points along increasing `axis`. */
template <typename TImage>
SectionPose
MakeSlicePose(const TImage * image, unsigned int axis, itk::IndexValueType slice)
{
  static_assert(TImage::ImageDimension == 3, "slices are taken from 3-D images");
  const auto &               region = image->GetLargestPossibleRegion();
  const auto &               direction = image->GetDirection();
  const auto &               spacing = image->GetSpacing();
  typename TImage::IndexType index = region.GetIndex();
  index[axis] = slice;
  typename TImage::PointType origin;
  image->TransformIndexToPhysicalPoint(index, origin);
  SectionPose  pose;
  unsigned int in[2];
  for (unsigned int d = 0, k = 0; d < 3; ++d)
  {
    if (d != axis)
    {
      in[k++] = d;
    }
  }
  for (unsigned int r = 0; r < 3; ++r)
  {
    pose.Origin[r] = origin[r];
    pose.Axis[0][r] = direction[r][in[0]];
    pose.Axis[1][r] = direction[r][in[1]];
    pose.Normal[r] = direction[r][axis];
  }
  for (unsigned int k = 0; k < 2; ++k)
  {
    pose.Spacing[k] = spacing[in[k]];
    pose.Size[k] = region.GetSize()[in[k]];
  }
  return pose;
}

/** The values of slice `slice` (orthogonal to `axis`) of a 3-D image on the section grid of
 * MakeSlicePose (first in-plane index fastest), each mapped by `map`. */
template <typename TImage, typename TMap>
auto
ExtractSlice(const TImage * image, unsigned int axis, itk::IndexValueType slice, TMap map)
  -> std::vector<decltype(map(typename TImage::PixelType{}))>
{
  const auto & region = image->GetBufferedRegion();
  const auto & size = region.GetSize();
  unsigned int in[2];
  for (unsigned int d = 0, k = 0; d < 3; ++d)
  {
    if (d != axis)
    {
      in[k++] = d;
    }
  }
  const std::size_t stride[3] = { 1, size[0], size[0] * size[1] };
  const auto *      buffer = image->GetBufferPointer();
  const std::size_t base = static_cast<std::size_t>(slice - region.GetIndex()[axis]) * stride[axis];
  std::vector<decltype(map(typename TImage::PixelType{}))> values(size[in[0]] * size[in[1]]);
  for (std::size_t j = 0; j < size[in[1]]; ++j)
  {
    for (std::size_t i = 0; i < size[in[0]]; ++i)
    {
      values[i + j * size[in[0]]] = map(buffer[base + i * stride[in[0]] + j * stride[in[1]]]);
    }
  }
  return values;
}

/** The pixels of slice `slice` (orthogonal to `axis`) of a 3-D image for which `inside(value)`
 * holds, as a mask on the section grid of MakeSlicePose (first in-plane index fastest). */
template <typename TImage, typename TPredicate>
std::vector<unsigned char>
ExtractSliceMask(const TImage * image, unsigned int axis, itk::IndexValueType slice, TPredicate inside)
{
  return ExtractSlice(
    image, axis, slice, [&inside](typename TImage::PixelType v) -> unsigned char { return inside(v) ? 1 : 0; });
}

/** \class CrossSection
 * \brief A planar cross-section: its pose and its signed distance field (mm, positive inside).
 *
 * The distance field covers a box of the section grid (the whole grid, or a crop that holds
 * every object pixel plus a margin). Outside the box the far-point rule applies (the paper
 * defers this to an earlier paper; the rule keeps the field monotone away from the object): the value at the nearest
 * point of the box minus the in-plane distance to that point. An empty section is far outside everywhere (-FarValue).
 * \ingroup DiscGuidedInterpolation
 */
class CrossSection
{
public:
  using MaskEnum = itk::SignedChamferDistanceImageFilterEnums::Mask;

  CrossSection() = default;

  /** A mask value: a pixel outside the object that another object occupies (on a label's
   * section of a map with several labels). It is outside, as 0 is, but no corner contact of the
   * object passes through it (see the constructor). */
  static constexpr unsigned char Occupied = 2;

  /** Where two inside pixels touch only at a corner (an 8-connected step of a thin
   * structure), the free outside pixels of that 2x2 block get this distance, in pixels of the
   * finer spacing, instead of the chamfer transform's -1/2 (see the constructor). */
  static constexpr double CornerContactPixels = 0.1;

  /** Signed chamfer distance of `mask` (the section grid of `pose`) on the box
   * [boxIndex, boxIndex + boxSize). A mask pixel is inside where it is neither 0 nor Occupied.
   *
   * Corner contacts: two inside pixels that touch only at a corner are one region (regions are
   * 8-connected), but the pixel squares of the chamfer convention (zero level half a pixel
   * outside) meet there in a point, and the interpolated slices next to the section, which
   * follow its field, split the step into face-disconnected pieces (a thin skull cut across
   * gave tens of one-pixel fragments). The two outside pixels of such a 2x2 block, where no
   * other object occupies them, are given a distance just below zero (CornerContactPixels): the
   * section itself stays as drawn, and a nearby interpolated slice joins the step wherever the
   * other section's field supports it. */
  CrossSection(const SectionPose &                pose,
               const std::vector<unsigned char> & mask,
               const std::array<std::size_t, 2> & boxIndex,
               const std::array<std::size_t, 2> & boxSize,
               MaskEnum                           chamferMask,
               float                              farValue)
    : m_Pose(pose)
    , m_BoxIndex(boxIndex)
    , m_BoxSize(boxSize)
    , m_FarValue(farValue)
  {
    std::vector<unsigned char> box(boxSize[0] * boxSize[1]);
    for (std::size_t j = 0; j < boxSize[1]; ++j)
    {
      std::copy_n(mask.begin() + static_cast<std::ptrdiff_t>(boxIndex[0] + (j + boxIndex[1]) * pose.Size[0]),
                  boxSize[0],
                  box.begin() + static_cast<std::ptrdiff_t>(j * boxSize[0]));
    }
    this->Transform(box, chamferMask);
  }

  /** The same section from the mask of its box alone (`box`: boxSize[0] x boxSize[1], first
   * index fastest), for callers that never hold the whole grid's mask. */
  static CrossSection
  OfBox(const SectionPose &                pose,
        const std::vector<unsigned char> & box,
        const std::array<std::size_t, 2> & boxIndex,
        const std::array<std::size_t, 2> & boxSize,
        MaskEnum                           chamferMask,
        float                              farValue)
  {
    CrossSection s;
    s.m_Pose = pose;
    s.m_BoxIndex = boxIndex;
    s.m_BoxSize = boxSize;
    s.m_FarValue = farValue;
    s.Transform(box, chamferMask);
    return s;
  }

  /** An empty section (the object is absent on it). */
  static CrossSection
  Empty(const SectionPose & pose, float farValue)
  {
    CrossSection s;
    s.m_Pose = pose;
    s.m_FarValue = farValue;
    s.m_Empty = true;
    return s;
  }

  const SectionPose &
  GetPose() const
  {
    return m_Pose;
  }
  bool
  IsEmpty() const
  {
    return m_Empty;
  }
  float
  GetFarValue() const
  {
    return m_FarValue;
  }
  /** The largest distance on the section (its deepest object pixel; -FarValue when empty). */
  float
  GetMaxDistance() const
  {
    return m_Empty ? -m_FarValue : m_MaxDistance;
  }
  const std::array<std::size_t, 2> &
  GetBoxIndex() const
  {
    return m_BoxIndex;
  }
  const std::array<std::size_t, 2> &
  GetBoxSize() const
  {
    return m_BoxSize;
  }
  /** A bound on how fast Sample changes: |Sample(p) - Sample(q)| <= L |p - q| (mm per mm) for
   * any two points of the plane (from the largest differences between neighbouring pixels). */
  double
  GetLipschitzBound() const
  {
    return m_Lipschitz;
  }

  /** The distances over the box, first box index fastest (empty for an empty section). */
  const float *
  GetBoxData() const
  {
    return m_Distance.data();
  }
  /** The bounding box of the object's pixels (distance > 0), in box coordinates, `hi`
   * exclusive; false, with lo = the box's size and hi = 0, where the section has none. Each row
   * from its first and its last object pixel (no test per pixel between them). */
  bool
  GetObjectBox(std::array<std::size_t, 2> & lo, std::array<std::size_t, 2> & hi) const
  {
    lo = m_BoxSize;
    hi = { 0, 0 };
    if (m_Empty)
    {
      return false;
    }
    for (std::size_t j = 0; j < m_BoxSize[1]; ++j)
    {
      const float * row = m_Distance.data() + j * m_BoxSize[0];
      std::size_t   first = 0, last = m_BoxSize[0];
      while (first < m_BoxSize[0] && !(row[first] > 0.0f))
      {
        ++first;
      }
      if (first == m_BoxSize[0])
      {
        continue;
      }
      while (!(row[last - 1] > 0.0f))
      {
        --last;
      }
      lo = { std::min(lo[0], first), std::min(lo[1], j) };
      hi = { std::max(hi[0], last), j + 1 };
    }
    return hi[0] > lo[0];
  }
  /** Distance at a pixel of the box (box coordinates). */
  float
  GetBoxValue(std::size_t i, std::size_t j) const
  {
    return m_Empty ? -m_FarValue : m_Distance[i + j * m_BoxSize[0]];
  }

  /** Signed distance at pixel (i, j) of the section grid: Sample(i, j), read directly inside
   * the box. */
  double
  SampleAtPixel(std::size_t i, std::size_t j) const
  {
    // Unsigned differences: a pixel before the box wraps to a large value.
    const std::size_t x = i - m_BoxIndex[0];
    const std::size_t y = j - m_BoxIndex[1];
    if (!m_Empty && x < m_BoxSize[0] && y < m_BoxSize[1])
    {
      return m_Distance[x + y * m_BoxSize[0]];
    }
    return Sample(static_cast<double>(i), static_cast<double>(j));
  }

  /** Sample(i, j), read directly where (i, j) is a pixel of the box (the value Sample gives
   * there, whose bilinear weights are then 0 and 1), and by Sample elsewhere. For the rays of
   * parallel sections on their own grid, which fall on pixels. */
#if defined(__GNUC__) || defined(__clang__)
  __attribute__((always_inline))
#endif
  double
  SampleOnPixel(double i, double j) const
  {
    const double x = i - static_cast<double>(m_BoxIndex[0]);
    const double y = j - static_cast<double>(m_BoxIndex[1]);
    if (!m_Empty && x >= 0.0 && y >= 0.0 && x < static_cast<double>(m_BoxSize[0]) &&
        y < static_cast<double>(m_BoxSize[1]))
    {
      const auto xi = static_cast<std::size_t>(x);
      const auto yi = static_cast<std::size_t>(y);
      if (static_cast<double>(xi) == x && static_cast<double>(yi) == y)
      {
        return m_Distance[xi + yi * m_BoxSize[0]];
      }
    }
    return Sample(i, j);
  }

  /** Signed distance at continuous pixel coordinates (i, j) of the section grid: bilinear
   * between pixel centres, far-point rule outside the box. */
  double
  Sample(double i, double j) const
  {
    if (m_Empty)
    {
      return -m_FarValue;
    }
    const double x = i - static_cast<double>(m_BoxIndex[0]);
    const double y = j - static_cast<double>(m_BoxIndex[1]);
    const double cx = std::min(std::max(x, 0.0), static_cast<double>(m_BoxSize[0] - 1));
    const double cy = std::min(std::max(y, 0.0), static_cast<double>(m_BoxSize[1] - 1));
    double       value = Bilinear(cx, cy);
    if (cx != x || cy != y)
    {
      const double dx = (x - cx) * m_Pose.Spacing[0];
      const double dy = (y - cy) * m_Pose.Spacing[1];
      value -= std::sqrt(dx * dx + dy * dy);
    }
    return value;
  }

private:
  /** The signed distance of the box's mask, its corner contacts, maximum and Lipschitz bound. */
  void
  Transform(const std::vector<unsigned char> & box, MaskEnum chamferMask)
  {
    std::vector<unsigned char> inside(box.size());
    bool                       any = false;
    for (std::size_t p = 0; p < box.size(); ++p)
    {
      inside[p] = box[p] != 0 && box[p] != Occupied ? 1 : 0;
      any = any || inside[p];
    }
    m_Empty = !any;
    if (m_Empty)
    {
      return;
    }
    m_Distance.resize(box.size());
    SignedChamferTransform<2>(
      inside.data(), m_BoxSize, ChamferMetric<2>(chamferMask, m_Pose.Spacing), m_FarValue, m_Distance.data());
    this->JoinCornerContacts(
      box, inside, static_cast<float>(-CornerContactPixels * std::min(m_Pose.Spacing[0], m_Pose.Spacing[1])));
    // Bilinear interpolation's slope along i (j) is a blend of the differences between
    // neighbours along i (j); the far-point rule adds a slope of 1 across the box's border.
    double gi = 0.0, gj = 0.0;
    for (std::size_t j = 0; j < m_BoxSize[1]; ++j)
    {
      for (std::size_t i = 0; i < m_BoxSize[0]; ++i)
      {
        const float v = m_Distance[i + j * m_BoxSize[0]];
        m_MaxDistance = std::max(m_MaxDistance, v);
        if (i + 1 < m_BoxSize[0])
        {
          gi = std::max(gi, static_cast<double>(std::abs(m_Distance[i + 1 + j * m_BoxSize[0]] - v)));
        }
        if (j + 1 < m_BoxSize[1])
        {
          gj = std::max(gj, static_cast<double>(std::abs(m_Distance[i + (j + 1) * m_BoxSize[0]] - v)));
        }
      }
    }
    gi /= m_Pose.Spacing[0];
    gj /= m_Pose.Spacing[1];
    m_Lipschitz = std::sqrt(gi * gi + gj * gj + 1.0);
  }

  /** The corner contacts of the constructor: in every 2x2 block of the box whose inside pixels
   * are exactly one diagonal pair, the free outside pixels (mask 0) take at least `value`. */
  void
  JoinCornerContacts(const std::vector<unsigned char> & mask, const std::vector<unsigned char> & inside, float value)
  {
    const std::size_t w = m_BoxSize[0];
    for (std::size_t j = 0; j + 1 < m_BoxSize[1]; ++j)
    {
      for (std::size_t i = 0; i + 1 < w; ++i)
      {
        const std::size_t p[4] = { i + j * w, i + 1 + j * w, i + (j + 1) * w, i + 1 + (j + 1) * w };
        const bool        main = inside[p[0]] && inside[p[3]] && !inside[p[1]] && !inside[p[2]];
        const bool        anti = inside[p[1]] && inside[p[2]] && !inside[p[0]] && !inside[p[3]];
        if (!main && !anti)
        {
          continue;
        }
        for (const std::size_t q :
             main ? std::array<std::size_t, 2>{ p[1], p[2] } : std::array<std::size_t, 2>{ p[0], p[3] })
        {
          if (mask[q] == 0)
          {
            m_Distance[q] = std::max(m_Distance[q], value);
          }
        }
      }
    }
  }

  double
  Bilinear(double x, double y) const
  {
    std::size_t i0 = static_cast<std::size_t>(x);
    std::size_t j0 = static_cast<std::size_t>(y);
    if (m_BoxSize[0] > 1 && i0 > m_BoxSize[0] - 2)
    {
      i0 = m_BoxSize[0] - 2;
    }
    if (m_BoxSize[1] > 1 && j0 > m_BoxSize[1] - 2)
    {
      j0 = m_BoxSize[1] - 2;
    }
    const double      fx = x - static_cast<double>(i0);
    const double      fy = y - static_cast<double>(j0);
    const std::size_t i1 = m_BoxSize[0] > 1 ? i0 + 1 : i0;
    const std::size_t j1 = m_BoxSize[1] > 1 ? j0 + 1 : j0;
    const float *     d = m_Distance.data();
    const std::size_t w = m_BoxSize[0];
    if (fx == 0.0 && fy == 0.0)
    {
      return d[i0 + j0 * w]; // on a pixel (rays of parallel slices on their own grid): the same value
    }
    return (1.0 - fy) * ((1.0 - fx) * d[i0 + j0 * w] + fx * d[i1 + j0 * w]) +
           fy * ((1.0 - fx) * d[i0 + j1 * w] + fx * d[i1 + j1 * w]);
  }

  SectionPose                                       m_Pose;
  std::array<std::size_t, 2>                        m_BoxIndex{ { 0, 0 } };
  std::array<std::size_t, 2>                        m_BoxSize{ { 0, 0 } };
  std::vector<float, UninitialisedAllocator<float>> m_Distance; // written whole by Transform
  float                                             m_FarValue{ 0.0f };
  float                                             m_MaxDistance{ -std::numeric_limits<float>::infinity() };
  double                                            m_Lipschitz{ 1.0 }; // an empty section is constant
  bool                                              m_Empty{ true };
};

} // namespace dgi

#endif
