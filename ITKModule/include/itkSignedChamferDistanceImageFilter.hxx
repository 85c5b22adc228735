/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSignedChamferDistanceImageFilter_hxx
#define itkSignedChamferDistanceImageFilter_hxx

#include "itkSignedChamferDistanceImageFilter.h"

#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkProgressTransformer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dgi
{

namespace chamfer_detail
{
// Borgefors' integer weight of a step (by its number of non-zero components and its
// largest component) and the integer weight of an axis step.
inline bool
IntegerWeight(itk::SignedChamferDistanceImageFilterEnums::Mask mask,
              int                                              nonZero,
              int                                              maxAbs,
              double &                                         weight,
              double &                                         axis)
{
  using M = itk::SignedChamferDistanceImageFilterEnums::Mask;
  switch (mask)
  {
    case M::Chamfer34:
      axis = 3.0;
      if (maxAbs != 1 || nonZero > 2)
      {
        return false;
      }
      weight = nonZero == 1 ? 3.0 : 4.0;
      return true;
    case M::Chamfer345:
      axis = 3.0;
      if (maxAbs != 1)
      {
        return false;
      }
      weight = nonZero == 1 ? 3.0 : (nonZero == 2 ? 4.0 : 5.0);
      return true;
    case M::Chamfer5711:
      axis = 5.0;
      if (maxAbs == 1)
      {
        weight = nonZero == 1 ? 5.0 : 7.0;
        return nonZero <= 2;
      }
      if (maxAbs == 2 && nonZero == 2)
      {
        weight = 11.0; // knight's move (2, 1); (2, 2) is excluded below
        return true;
      }
      return false;
  }
  return false;
}
} // namespace chamfer_detail

template <unsigned int VDimension>
ChamferMetric<VDimension>::ChamferMetric(MaskEnum mask, const std::array<double, VDimension> & spacing)
  : m_Mask(mask)
  , m_Spacing(spacing)
{
  const int   reach = mask == MaskEnum::Chamfer5711 ? 2 : 1;
  OffsetType  offset;
  std::size_t count = 1;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    count *= static_cast<std::size_t>(2 * reach + 1);
  }
  m_MinimumWeight = std::numeric_limits<double>::max();
  for (std::size_t k = 0; k < count; ++k)
  {
    std::size_t rest = k;
    int         nonZero = 0;
    int         maxAbs = 0;
    int         ones = 0;
    double      mm2 = 0.0;
    double      px2 = 0.0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      offset[d] = static_cast<int>(rest % (2 * reach + 1)) - reach;
      rest /= (2 * reach + 1);
      const int a = std::abs(offset[d]);
      nonZero += a != 0;
      ones += a == 1;
      maxAbs = std::max(maxAbs, a);
      mm2 += offset[d] * offset[d] * spacing[d] * spacing[d];
      px2 += offset[d] * offset[d];
    }
    if (nonZero == 0)
    {
      continue;
    }
    if (maxAbs == 2 && ones != 1)
    {
      continue; // only knight's moves reach 2
    }
    double integerWeight = 0.0;
    double axisWeight = 1.0;
    if (!chamfer_detail::IntegerWeight(mask, nonZero, maxAbs, integerWeight, axisWeight))
    {
      continue;
    }
    const double w = std::sqrt(mm2) * (integerWeight / axisWeight) / std::sqrt(px2);
    m_Steps.push_back(Step{ offset, w });
    m_MinimumWeight = std::min(m_MinimumWeight, w);
  }
  if (VDimension == 2 && mask == MaskEnum::Chamfer34)
  {
    m_Fast34 = true;
    std::array<double, VDimension> v{};
    v[0] = 1.0;
    m_WeightX = this->GeneralLength(v);
    v[0] = 0.0;
    v[1] = 1.0;
    m_WeightY = this->GeneralLength(v);
    v[0] = 1.0;
    m_WeightDiagonal = this->GeneralLength(v);
  }
}

template <unsigned int VDimension>
double
ChamferMetric<VDimension>::Length(const std::array<double, VDimension> & pixels) const
{
  if (m_Fast34)
  {
    // The same decomposition as GeneralLength: straight steps along the longer axis, then
    // diagonal steps.
    const double ax = std::abs(pixels[0]);
    const double ay = std::abs(pixels[VDimension - 1]);
    return ax >= ay ? (ax - ay) * m_WeightX + ay * m_WeightDiagonal : (ay - ax) * m_WeightY + ax * m_WeightDiagonal;
  }
  return this->GeneralLength(pixels);
}

template <unsigned int VDimension>
double
ChamferMetric<VDimension>::GeneralLength(const std::array<double, VDimension> & pixels) const
{
  // Decompose the vector into the two (2-D) or three (3-D) mask steps of its cone.
  std::array<unsigned int, VDimension> order;
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    order[d] = d;
  }
  std::sort(order.begin(), order.end(), [&pixels](unsigned int a, unsigned int b) {
    return std::abs(pixels[a]) > std::abs(pixels[b]);
  });
  auto stepLength = [this](const std::array<double, VDimension> & step) {
    double mm2 = 0.0;
    double px2 = 0.0;
    int    nonZero = 0;
    int    maxAbs = 0;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      mm2 += step[d] * step[d] * m_Spacing[d] * m_Spacing[d];
      px2 += step[d] * step[d];
      nonZero += step[d] != 0.0;
      maxAbs = std::max(maxAbs, static_cast<int>(std::abs(step[d])));
    }
    double integerWeight = 0.0;
    double axisWeight = 1.0;
    chamfer_detail::IntegerWeight(m_Mask, nonZero, maxAbs, integerWeight, axisWeight);
    return std::sqrt(mm2) * (integerWeight / axisWeight) / std::sqrt(px2);
  };
  std::array<double, VDimension> a{};
  for (unsigned int d = 0; d < VDimension; ++d)
  {
    a[d] = std::abs(pixels[order[d]]);
  }
  // Unit steps along the sorted dimensions: e1 (axis), e1+e2 (diagonal), e1+e2+e3 (3-D).
  auto make = [&order](std::initializer_list<std::pair<unsigned int, double>> parts) {
    std::array<double, VDimension> s{};
    for (const auto & p : parts)
    {
      s[order[p.first]] = p.second;
    }
    return s;
  };
  if (a[0] == 0.0)
  {
    return 0.0;
  }
  if (VDimension == 2)
  {
    if (m_Mask == MaskEnum::Chamfer5711)
    {
      if (2.0 * a[1] <= a[0])
      {
        return (a[0] - 2.0 * a[1]) * stepLength(make({ { 0, 1.0 } })) +
               a[1] * stepLength(make({ { 0, 2.0 }, { 1, 1.0 } }));
      }
      return (a[0] - a[1]) * stepLength(make({ { 0, 2.0 }, { 1, 1.0 } })) +
             (2.0 * a[1] - a[0]) * stepLength(make({ { 0, 1.0 }, { 1, 1.0 } }));
    }
    return (a[0] - a[1]) * stepLength(make({ { 0, 1.0 } })) +
           (a[1] > 0.0 ? a[1] * stepLength(make({ { 0, 1.0 }, { 1, 1.0 } })) : 0.0);
  }
  double length = (a[0] - a[1]) * stepLength(make({ { 0, 1.0 } }));
  if (a[1] > 0.0)
  {
    length += (a[1] - a[2]) * stepLength(make({ { 0, 1.0 }, { 1, 1.0 } }));
  }
  if (VDimension > 2 && a[2] > 0.0)
  {
    length += a[2] * stepLength(make({ { 0, 1.0 }, { 1, 1.0 }, { 2, 1.0 } }));
  }
  return length;
}

namespace chamfer_detail
{
/** A chamfer mask laid over a buffer of `size` (first index fastest): its steps as buffer
 * offsets, split into those visited before a pixel in raster order (`Backward`) and after it
 * (`Forward`; the mask is symmetric), and the raster walks that test them against the
 * buffer's bounds. */
template <unsigned int VDimension>
class RasterMask
{
public:
  using Coordinate = std::array<std::size_t, VDimension>;

  struct LinearStep
  {
    std::array<int, VDimension> offset;
    std::ptrdiff_t              linear;
    float                       weight;
  };

  RasterMask(const Coordinate & size, const ChamferMetric<VDimension> & metric)
    : m_Size(size)
  {
    std::array<std::ptrdiff_t, VDimension> stride;
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      stride[d] = static_cast<std::ptrdiff_t>(m_Pixels);
      m_Pixels *= size[d];
    }
    for (const auto & s : metric.GetSteps())
    {
      LinearStep ls{ s.offset, 0, static_cast<float>(s.weight) };
      for (unsigned int d = 0; d < VDimension; ++d)
      {
        ls.linear += s.offset[d] * stride[d];
      }
      m_All.push_back(ls);
      (ls.linear < 0 ? m_Backward : m_Forward).push_back(ls);
    }
  }

  std::size_t
  GetNumberOfPixels() const
  {
    return m_Pixels;
  }

  /** Seeds the two distances to the nearest boundary crossing: on inside pixels (`din`) and
   * on outside pixels (`dout`), a pixel next to a pixel of the other class gets half the
   * step between them (the zero level lies halfway); every other pixel keeps infinity. */
  void
  Seed(const unsigned char * inside, std::vector<float> & din, std::vector<float> & dout) const
  {
    Coordinate c{};
    for (std::size_t p = 0; p < m_Pixels; ++p, this->Advance(c))
    {
      const unsigned char cls = inside[p] != 0;
      float               seed = std::numeric_limits<float>::infinity();
      for (const auto & s : m_All)
      {
        if (this->InBounds(c, s.offset) && (inside[p + s.linear] != 0) != cls)
        {
          seed = std::min(seed, 0.5f * s.weight);
        }
      }
      (cls ? din : dout)[p] = seed;
    }
  }

  /** Two raster passes, forwards with the backward steps and backwards with the forward
   * ones, propagate a seed set over the whole buffer (no obstacles: the nearest crossing is
   * reached before leaving the class). */
  void
  Propagate(std::vector<float> & dist) const
  {
    Coordinate q{};
    for (std::size_t p = 0; p < m_Pixels; ++p, this->Advance(q))
    {
      float v = dist[p];
      for (const auto & s : m_Backward)
      {
        if (this->InBounds(q, s.offset))
        {
          v = std::min(v, dist[p + s.linear] + s.weight);
        }
      }
      dist[p] = v;
    }
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      q[d] = m_Size[d] - 1;
    }
    for (std::size_t k = m_Pixels; k-- > 0; this->Retreat(q))
    {
      float v = dist[k];
      for (const auto & s : m_Forward)
      {
        if (this->InBounds(q, s.offset))
        {
          v = std::min(v, dist[k + s.linear] + s.weight);
        }
      }
      dist[k] = v;
    }
  }

private:
  bool
  InBounds(const Coordinate & c, const std::array<int, VDimension> & o) const
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      const std::ptrdiff_t x = static_cast<std::ptrdiff_t>(c[d]) + o[d];
      if (x < 0 || x >= static_cast<std::ptrdiff_t>(m_Size[d]))
      {
        return false;
      }
    }
    return true;
  }
  void
  Advance(Coordinate & c) const
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      if (++c[d] < m_Size[d])
      {
        return;
      }
      c[d] = 0;
    }
  }
  void
  Retreat(Coordinate & c) const
  {
    for (unsigned int d = 0; d < VDimension; ++d)
    {
      if (c[d] > 0)
      {
        --c[d];
        return;
      }
      c[d] = m_Size[d] - 1;
    }
  }

  Coordinate              m_Size;
  std::size_t             m_Pixels{ 1 };
  std::vector<LinearStep> m_Backward;
  std::vector<LinearStep> m_Forward;
  std::vector<LinearStep> m_All;
};
/** The 2-D transform (every section's distance runs through it) on a buffer padded by the
 * mask's reach: pad pixels belong to neither class and stay at infinity, so that no step needs
 * a bounds test. The same seeds and the same candidates per pixel as RasterMask's raster sweeps,
 * so the same floats. */
inline void
SignedChamferTransform2D(const unsigned char *              inside,
                         const std::array<std::size_t, 2> & size,
                         const ChamferMetric<2> &           metric,
                         float                              farValue,
                         float *                            out)
{
  constexpr unsigned char Pad = 2;
  constexpr float         inf = std::numeric_limits<float>::infinity();
  int                     reach = 1;
  for (const auto & s : metric.GetSteps())
  {
    reach = std::max({ reach, std::abs(s.offset[0]), std::abs(s.offset[1]) });
  }
  const std::size_t    r = static_cast<std::size_t>(reach);
  const std::size_t    width = size[0] + 2 * r;
  const std::size_t    height = size[1] + 2 * r;
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(width);
  struct PaddedStep
  {
    std::ptrdiff_t linear;
    float          weight;
  };
  // Steps within a row (the neighbour along i) make each sweep sequential along the row; the
  // steps from other rows read rows already final, and run over whole rows (vectorised).
  std::vector<PaddedStep> all, backwardRows, backwardInRow, forwardRows, forwardInRow;
  for (const auto & s : metric.GetSteps())
  {
    const PaddedStep ps{ s.offset[0] + s.offset[1] * stride, static_cast<float>(s.weight) };
    all.push_back(ps);
    if (ps.linear < 0)
    {
      (s.offset[1] == 0 ? backwardInRow : backwardRows).push_back(ps);
    }
    else
    {
      (s.offset[1] == 0 ? forwardInRow : forwardRows).push_back(ps);
    }
  }

  // Scratch buffers kept per thread: a map's sections call this thousands of times (every label
  // on every section), and fresh buffers cost more than the transform. Every element is written
  // before it is read: pad pixels (class Pad, distance infinity), then the seeds.
  struct Scratch
  {
    std::vector<unsigned char> Class;
    std::vector<float>         In, Out, Seed;
  };
  thread_local Scratch scratch;
  const std::size_t    n0 = size[0];
  const std::size_t    total = width * height;
  for (auto * v : { &scratch.In, &scratch.Out })
  {
    if (v->size() < total)
    {
      v->resize(total);
    }
  }
  if (scratch.Class.size() < total)
  {
    scratch.Class.resize(total);
  }
  if (scratch.Seed.size() < n0)
  {
    scratch.Seed.resize(n0);
  }
  unsigned char * cls = scratch.Class.data();
  float *         din = scratch.In.data();
  float *         dout = scratch.Out.data();
  float *         seed = scratch.Seed.data();
  auto            padRows = [&](std::size_t from, std::size_t to) {
    std::fill(cls + from * width, cls + to * width, Pad);
    std::fill(din + from * width, din + to * width, inf);
    std::fill(dout + from * width, dout + to * width, inf);
  };
  padRows(0, r);
  padRows(r + size[1], height);
  for (std::size_t j = 0; j < size[1]; ++j)
  {
    const std::size_t row = (j + r) * width;
    for (const std::size_t p : { row, row + r + n0 }) // the pad columns of the row
    {
      std::fill(cls + p, cls + p + r, Pad);
      std::fill(din + p, din + p + r, inf);
      std::fill(dout + p, dout + p + r, inf);
    }
    for (std::size_t i = 0; i < n0; ++i)
    {
      cls[row + r + i] = inside[i + j * n0] != 0;
    }
  }
  // Seeds: half the step to the nearest neighbour of the other class (a pad is neither); the
  // other field is infinite there.
  for (std::size_t j = r; j < r + size[1]; ++j)
  {
    const std::size_t     row = j * width + r;
    const unsigned char * c = cls + row;
    std::fill(seed, seed + n0, inf);
    for (const auto & st : all)
    {
      const unsigned char * q = c + st.linear;
      const float           half = 0.5f * st.weight;
      for (std::size_t i = 0; i < n0; ++i)
      {
        seed[i] = (q[i] != Pad && q[i] != c[i]) ? std::min(seed[i], half) : seed[i];
      }
    }
    for (std::size_t i = 0; i < n0; ++i)
    {
      din[row + i] = c[i] ? seed[i] : inf;
      dout[row + i] = c[i] ? inf : seed[i];
    }
  }
  // Both fields propagate over the whole buffer (no obstacles), in one sweep each way: each
  // pixel takes the minimum over its steps of the neighbour's distance plus the step (the same
  // candidates as a pixel-by-pixel sweep; the minimum does not depend on their order).
  auto sweepRows = [&](std::size_t row, const std::vector<PaddedStep> & rows) {
    float * a = din + row;
    float * b = dout + row;
    for (const auto & st : rows)
    {
      const float * qa = a + st.linear;
      const float * qb = b + st.linear;
      for (std::size_t i = 0; i < n0; ++i)
      {
        a[i] = std::min(a[i], qa[i] + st.weight);
        b[i] = std::min(b[i], qb[i] + st.weight);
      }
    }
  };
  auto relax = [&](std::size_t p, const std::vector<PaddedStep> & inRow) {
    for (const auto & st : inRow)
    {
      din[p] = std::min(din[p], din[p + st.linear] + st.weight);
      dout[p] = std::min(dout[p], dout[p + st.linear] + st.weight);
    }
  };
  for (std::size_t j = r; j < r + size[1]; ++j)
  {
    const std::size_t row = j * width + r;
    sweepRows(row, backwardRows);
    for (std::size_t p = row, end = row + n0; p < end; ++p)
    {
      relax(p, backwardInRow);
    }
  }
  for (std::size_t j = r + size[1]; j-- > r;)
  {
    const std::size_t row = j * width + r;
    sweepRows(row, forwardRows);
    for (std::size_t p = row + n0; p-- > row;)
    {
      relax(p, forwardInRow);
    }
  }
  for (std::size_t j = 0; j < size[1]; ++j)
  {
    for (std::size_t i = 0; i < size[0]; ++i)
    {
      const std::size_t p = (i + r) + (j + r) * width;
      out[i + j * size[0]] = cls[p] ? (din[p] == inf ? farValue : din[p]) : (dout[p] == inf ? -farValue : -dout[p]);
    }
  }
}

/** The transform of any dimension, with bounds tests on every step. */
template <unsigned int VDimension>
void
RasterTransform(const unsigned char *                       inside,
                const std::array<std::size_t, VDimension> & size,
                const ChamferMetric<VDimension> &           metric,
                float                                       farValue,
                float *                                     out)
{
  const chamfer_detail::RasterMask<VDimension> mask(size, metric);
  const std::size_t                            n = mask.GetNumberOfPixels();
  if (n == 0)
  {
    return;
  }
  constexpr float    inf = std::numeric_limits<float>::infinity();
  std::vector<float> din(n, inf);
  std::vector<float> dout(n, inf);
  mask.Seed(inside, din, dout);
  mask.Propagate(din);
  mask.Propagate(dout);
  for (std::size_t p = 0; p < n; ++p)
  {
    if (inside[p] != 0)
    {
      out[p] = din[p] == inf ? farValue : din[p];
    }
    else
    {
      out[p] = dout[p] == inf ? -farValue : -dout[p];
    }
  }
}

} // namespace chamfer_detail

template <unsigned int VDimension>
void
SignedChamferTransform(const unsigned char *                       inside,
                       const std::array<std::size_t, VDimension> & size,
                       const ChamferMetric<VDimension> &           metric,
                       float                                       farValue,
                       float *                                     out)
{
  if constexpr (VDimension == 2)
  {
    chamfer_detail::SignedChamferTransform2D(inside, size, metric, farValue, out);
  }
  else
  {
    chamfer_detail::RasterTransform<VDimension>(inside, size, metric, farValue, out);
  }
}

} // namespace dgi

namespace itk
{

template <typename TInputImage, typename TOutputImage>
SignedChamferDistanceImageFilter<TInputImage, TOutputImage>::SignedChamferDistanceImageFilter()
  : m_Mask(ImageDimension == 3 ? MaskEnum::Chamfer345 : MaskEnum::Chamfer34)
{}

template <typename TInputImage, typename TOutputImage>
void
SignedChamferDistanceImageFilter<TInputImage, TOutputImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (m_SliceWise)
  {
    if (ImageDimension != 3)
    {
      itkExceptionMacro("Slice-wise chamfer distance needs a 3-D image; this one is " << ImageDimension << "-D.");
    }
    if (m_SliceAxis >= ImageDimension)
    {
      itkExceptionMacro("Slice axis " << m_SliceAxis << " is not an axis of a 3-D image (0, 1 or 2).");
    }
    if (!dgi::ChamferMetric<2>::IsValidFor(m_Mask))
    {
      itkExceptionMacro("Chamfer mask " << m_Mask
                                        << " is not a 2-D mask; slice-wise mode takes Chamfer34 or Chamfer5711.");
    }
  }
  else if (!dgi::ChamferMetric<ImageDimension>::IsValidFor(m_Mask))
  {
    itkExceptionMacro("Chamfer mask " << m_Mask << " is not defined for " << ImageDimension
                                      << "-D images (2-D: Chamfer34, Chamfer5711; 3-D: Chamfer345).");
  }
  const auto & spacing = this->GetInput()->GetSpacing();
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    if (!(spacing[d] > 0.0) || !std::isfinite(spacing[d]))
    {
      itkExceptionMacro("Image spacing must be positive and finite; axis " << d << " has " << spacing[d] << ".");
    }
  }
}

template <typename TInputImage, typename TOutputImage>
void
SignedChamferDistanceImageFilter<TInputImage, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (this->GetInput())
  {
    auto * input = const_cast<InputImageType *>(this->GetInput());
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputImage, typename TOutputImage>
void
SignedChamferDistanceImageFilter<TInputImage, TOutputImage>::EnlargeOutputRequestedRegion(DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

template <typename TInputImage, typename TOutputImage>
void
SignedChamferDistanceImageFilter<TInputImage, TOutputImage>::GenerateData()
{
  const InputImageType * input = this->GetInput();
  OutputImageType *      output = this->GetOutput();
  output->SetBufferedRegion(output->GetRequestedRegion());
  output->Allocate();

  const auto  region = input->GetLargestPossibleRegion();
  const auto  spacing = input->GetSpacing();
  const auto  size = region.GetSize();
  std::size_t n = region.GetNumberOfPixels();
  double      diagonal2 = 0.0;
  for (unsigned int d = 0; d < ImageDimension; ++d)
  {
    diagonal2 += (size[d] * spacing[d]) * (size[d] * spacing[d]);
  }
  const float farValue = static_cast<float>(m_FarValue > 0.0 ? m_FarValue : std::sqrt(diagonal2));

  std::vector<unsigned char> mask(n);
  {
    ImageRegionConstIterator<InputImageType> it(input, region);
    for (std::size_t p = 0; !it.IsAtEnd(); ++it, ++p)
    {
      mask[p] = it.Get() != m_BackgroundValue;
    }
  }
  std::vector<float> result(n);

  if (!m_SliceWise)
  {
    std::array<std::size_t, ImageDimension> sz;
    std::array<double, ImageDimension>      sp;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      sz[d] = size[d];
      sp[d] = spacing[d];
    }
    ProgressTransformer progress(0.0f, 1.0f, this);
    dgi::SignedChamferTransform<ImageDimension>(
      mask.data(), sz, dgi::ChamferMetric<ImageDimension>(m_Mask, sp), farValue, result.data());
  }
  else
  {
    // Every slice orthogonal to the slice axis, as a 2-D image (in-plane axes in increasing order).
    unsigned int in[2];
    for (unsigned int d = 0, k = 0; d < ImageDimension; ++d)
    {
      if (d != m_SliceAxis)
      {
        in[k++] = d;
      }
    }
    std::array<std::size_t, ImageDimension> stride{};
    std::size_t                             s = 1;
    for (unsigned int d = 0; d < ImageDimension; ++d)
    {
      stride[d] = s;
      s *= size[d];
    }
    const std::array<std::size_t, 2> sz2{ static_cast<std::size_t>(size[in[0]]),
                                          static_cast<std::size_t>(size[in[1]]) };
    const dgi::ChamferMetric<2>      metric(m_Mask, { spacing[in[0]], spacing[in[1]] });
    const float                      farValue2 = static_cast<float>(
      m_FarValue > 0.0 ? m_FarValue
                                            : std::sqrt(std::pow(sz2[0] * spacing[in[0]], 2) + std::pow(sz2[1] * spacing[in[1]], 2)));
    ProgressTransformer progress(0.0f, 1.0f, this);
    this->GetMultiThreader()->ParallelizeArray(
      0,
      size[m_SliceAxis],
      [&](SizeValueType slice) {
        std::vector<unsigned char> m2(sz2[0] * sz2[1]);
        std::vector<float>         d2(m2.size());
        const std::size_t          base = slice * stride[m_SliceAxis];
        for (std::size_t j = 0; j < sz2[1]; ++j)
        {
          for (std::size_t i = 0; i < sz2[0]; ++i)
          {
            m2[i + j * sz2[0]] = mask[base + i * stride[in[0]] + j * stride[in[1]]];
          }
        }
        dgi::SignedChamferTransform<2>(m2.data(), sz2, metric, farValue2, d2.data());
        for (std::size_t j = 0; j < sz2[1]; ++j)
        {
          for (std::size_t i = 0; i < sz2[0]; ++i)
          {
            result[base + i * stride[in[0]] + j * stride[in[1]]] = d2[i + j * sz2[0]];
          }
        }
      },
      progress.GetProcessObject());
  }

  ImageRegionIterator<OutputImageType> ot(output, region);
  for (std::size_t p = 0; !ot.IsAtEnd(); ++ot, ++p)
  {
    ot.Set(static_cast<OutputPixelType>(result[p]));
  }
}

template <typename TInputImage, typename TOutputImage>
void
SignedChamferDistanceImageFilter<TInputImage, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent
     << "BackgroundValue: " << static_cast<typename NumericTraits<InputPixelType>::PrintType>(m_BackgroundValue)
     << std::endl;
  os << indent << "Mask: " << m_Mask << std::endl;
  os << indent << "SliceWise: " << m_SliceWise << std::endl;
  os << indent << "SliceAxis: " << m_SliceAxis << std::endl;
  os << indent << "FarValue: " << m_FarValue << std::endl;
}

} // namespace itk

#endif
