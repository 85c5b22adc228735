// Tests of itk::SignedChamferDistanceImageFilter against exact Euclidean distances.
#include "itkSignedChamferDistanceImageFilter.h"

#include "itkImage.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using Mask = itk::SignedChamferDistanceImageFilterEnums::Mask;
using Image2 = itk::Image<unsigned char, 2>;
using Image3 = itk::Image<unsigned char, 3>;
using Float2 = itk::Image<float, 2>;
using Float3 = itk::Image<float, 3>;

// Borgefors' error bounds of each mask with isotropic pixels, in our normalisation (an axis
// step weighs exactly one pixel): relative errors of the chamfer length against the
// Euclidean length, lowest and highest over all directions (from the weights: 3-4 gives
// 4/3 / sqrt 2 - 1 = -5.72% on the diagonal and sqrt(1 + 1/9) - 1 = +5.41% at atan(1/3)).
struct Bound
{
  double low;
  double high;
};
constexpr Bound bound34{ -0.0572, 0.0541 };
constexpr Bound bound5711{ -0.0162, 0.0199 };
constexpr Bound bound345{ -0.0572, 0.1056 };

itk::Vector<double, 2>
Spacing(double a, double b)
{
  itk::Vector<double, 2> v;
  v[0] = a;
  v[1] = b;
  return v;
}
itk::Vector<double, 3>
Spacing(double a, double b, double c)
{
  itk::Vector<double, 3> v;
  v[0] = a;
  v[1] = b;
  v[2] = c;
  return v;
}

template <typename TImage>
typename TImage::Pointer
MakeImage(const typename TImage::SizeType & size, const typename TImage::SpacingType & spacing)
{
  auto image = TImage::New();
  image->SetRegions(size);
  image->SetSpacing(spacing);
  image->Allocate(true);
  return image;
}

template <typename TImage>
typename itk::Image<float, TImage::ImageDimension>::Pointer
Chamfer(const TImage * image, Mask mask)
{
  using Filter = itk::SignedChamferDistanceImageFilter<TImage, itk::Image<float, TImage::ImageDimension>>;
  auto filter = Filter::New();
  filter->SetInput(image);
  filter->SetMask(mask);
  filter->Update();
  return filter->GetOutput();
}

// Exact Euclidean distance from a pixel centre to the boundary of the union of the inside
// pixels' squares (the zero level "halfway between inside and outside pixels"), by brute
// force; positive inside.
Float2::Pointer
ExactPixelBoundaryDistance(const Image2 * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const auto sp = image->GetSpacing();
  auto       out = MakeImage<Float2>(size, sp);
  for (itk::IndexValueType y = 0; y < static_cast<itk::IndexValueType>(size[1]); ++y)
  {
    for (itk::IndexValueType x = 0; x < static_cast<itk::IndexValueType>(size[0]); ++x)
    {
      const bool in = image->GetPixel({ { x, y } }) != 0;
      double     best = std::numeric_limits<double>::infinity();
      for (itk::IndexValueType v = 0; v < static_cast<itk::IndexValueType>(size[1]); ++v)
      {
        for (itk::IndexValueType u = 0; u < static_cast<itk::IndexValueType>(size[0]); ++u)
        {
          if ((image->GetPixel({ { u, v } }) != 0) == in)
          {
            continue;
          }
          const double dx = std::max(0.0, (std::abs(u - x) - 0.5) * sp[0]);
          const double dy = std::max(0.0, (std::abs(v - y) - 0.5) * sp[1]);
          best = std::min(best, std::sqrt(dx * dx + dy * dy));
        }
      }
      out->SetPixel({ { x, y } }, static_cast<float>(in ? best : -best));
    }
  }
  return out;
}

Image2::Pointer
RandomBlobs(unsigned int seed, const Image2::SizeType & size, const Image2::SpacingType & spacing)
{
  auto                                   image = MakeImage<Image2>(size, spacing);
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int b = 0; b < 4; ++b)
  {
    const double                              cx = u(rng) * size[0], cy = u(rng) * size[1], r = 3.0 + u(rng) * 10.0;
    itk::ImageRegionIteratorWithIndex<Image2> it(image, image->GetLargestPossibleRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      const auto i = it.GetIndex();
      if (std::hypot(i[0] - cx, 1.3 * (i[1] - cy)) <= r)
      {
        it.Set(b % 3 == 2 ? 0 : 1); // some blobs cut holes
      }
    }
  }
  return image;
}

void
ExpectWithinBound(const Float2 * chamfer, const Float2 * exact, Bound bound, double absoluteTolerance)
{
  itk::ImageRegionConstIterator<Float2> c(chamfer, chamfer->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<Float2> e(exact, exact->GetLargestPossibleRegion());
  int                                   checked = 0;
  for (; !c.IsAtEnd(); ++c, ++e)
  {
    const double d = e.Get();
    const double m = std::abs(d);
    const double low = m * (1.0 + bound.low) - absoluteTolerance;
    const double high = m * (1.0 + bound.high) + absoluteTolerance;
    ASSERT_GE(std::abs(c.Get()), low) << "exact " << d << " chamfer " << c.Get();
    ASSERT_LE(std::abs(c.Get()), high) << "exact " << d << " chamfer " << c.Get();
    ASSERT_EQ(c.Get() > 0, d > 0);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}
} // namespace

TEST(SignedChamferDistance, ZeroLevelHalfwayBetweenPixels)
{
  // A half-plane x >= 10 with spacing (0.5, 2): the nearest pixels on either side of the
  // boundary are half an x-step from it; three steps in: 2.5 steps.
  auto                                      image = MakeImage<Image2>({ { 20, 7 } }, Spacing(0.5, 2.0));
  itk::ImageRegionIteratorWithIndex<Image2> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    it.Set(it.GetIndex()[0] >= 10 ? 1 : 0);
  }
  for (Mask mask : { Mask::Chamfer34, Mask::Chamfer5711 })
  {
    auto d = Chamfer(image.GetPointer(), mask);
    for (itk::IndexValueType y = 0; y < 7; ++y)
    {
      EXPECT_FLOAT_EQ(d->GetPixel({ { 10, y } }), 0.25f);
      EXPECT_FLOAT_EQ(d->GetPixel({ { 9, y } }), -0.25f);
      EXPECT_FLOAT_EQ(d->GetPixel({ { 13, y } }), 1.75f);
      EXPECT_FLOAT_EQ(d->GetPixel({ { 5, y } }), -2.25f);
    }
  }
}

TEST(SignedChamferDistance, ExactSignRoundTrip)
{
  std::mt19937 rng(7);
  for (unsigned int seed = 0; seed < 5; ++seed)
  {
    // Random noise masks: every pixel's sign must come back, in 2-D and 3-D.
    auto                             image2 = MakeImage<Image2>({ { 31, 17 } }, Spacing(0.7, 1.9));
    auto                             image3 = MakeImage<Image3>({ { 13, 11, 9 } }, Spacing(1.0, 0.4, 3.0));
    std::bernoulli_distribution      coin(0.3 + 0.1 * seed);
    itk::ImageRegionIterator<Image2> i2(image2, image2->GetLargestPossibleRegion());
    for (; !i2.IsAtEnd(); ++i2)
    {
      i2.Set(coin(rng) ? 5 : 0);
    }
    itk::ImageRegionIterator<Image3> i3(image3, image3->GetLargestPossibleRegion());
    for (; !i3.IsAtEnd(); ++i3)
    {
      i3.Set(coin(rng) ? 1 : 0);
    }
    for (Mask mask : { Mask::Chamfer34, Mask::Chamfer5711 })
    {
      auto                                  d = Chamfer(image2.GetPointer(), mask);
      itk::ImageRegionConstIterator<Float2> di(d, d->GetLargestPossibleRegion());
      for (i2.GoToBegin(); !i2.IsAtEnd(); ++i2, ++di)
      {
        ASSERT_EQ(di.Get() > 0.0f, i2.Get() != 0);
        ASSERT_NE(di.Get(), 0.0f);
      }
    }
    auto                                  d3 = Chamfer(image3.GetPointer(), Mask::Chamfer345);
    itk::ImageRegionConstIterator<Float3> di(d3, d3->GetLargestPossibleRegion());
    for (i3.GoToBegin(); !i3.IsAtEnd(); ++i3, ++di)
    {
      ASSERT_EQ(di.Get() > 0.0f, i3.Get() != 0);
    }
  }
}

TEST(SignedChamferDistance, WithinBorgeforsBoundsOfExactEuclidean)
{
  for (unsigned int seed = 0; seed < 3; ++seed)
  {
    auto image = RandomBlobs(seed, { { 48, 40 } }, Spacing(0.8, 0.8));
    auto exact = ExactPixelBoundaryDistance(image);
    // The half-step seeds differ from the exact distance to the pixel boundary by at most
    // half a pixel diagonal; the rest is the mask's relative error.
    const double tolerance = 0.5 * std::sqrt(2.0) * 0.8;
    ExpectWithinBound(Chamfer(image.GetPointer(), Mask::Chamfer34), exact, bound34, tolerance);
    ExpectWithinBound(Chamfer(image.GetPointer(), Mask::Chamfer5711), exact, bound5711, tolerance);
  }
}

TEST(SignedChamferDistance, AnisotropicSpacingInPhysicalUnits)
{
  // With pixels 1 x 1.5 mm the masks' cones widen: measured worst cases of our weights are
  // +10.4% (3-4) and +4.6% (5-7-11), -5.7% and -1.6% below (see the header's weights).
  auto         image = RandomBlobs(11, { { 48, 40 } }, Spacing(1.0, 1.5));
  auto         exact = ExactPixelBoundaryDistance(image);
  const double tolerance = 0.5 * std::hypot(1.0, 1.5);
  ExpectWithinBound(Chamfer(image.GetPointer(), Mask::Chamfer34), exact, { -0.0572, 0.1035 }, tolerance);
  ExpectWithinBound(Chamfer(image.GetPointer(), Mask::Chamfer5711), exact, { -0.0162, 0.0460 }, tolerance);
}

TEST(SignedChamferDistance, AnalyticDisc)
{
  const double                              R = 17.3;
  auto                                      image = MakeImage<Image2>({ { 64, 64 } }, Spacing(0.5, 0.5));
  itk::ImageRegionIteratorWithIndex<Image2> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    it.Set(std::hypot(i[0] - 31.2, i[1] - 30.7) <= R ? 1 : 0);
  }
  for (auto mb : { std::make_pair(Mask::Chamfer34, bound34), std::make_pair(Mask::Chamfer5711, bound5711) })
  {
    auto d = Chamfer(image.GetPointer(), mb.first);
    for (it.GoToBegin(); !it.IsAtEnd(); ++it)
    {
      const auto   i = it.GetIndex();
      const double exact = 0.5 * (R - std::hypot(i[0] - 31.2, i[1] - 30.7));
      const double m = std::abs(exact);
      // pixelisation of the circle (up to half a pixel diagonal) plus the half-step seeds
      const double tol = 2 * 0.5 * 0.5 * std::sqrt(2.0);
      const double v = std::abs(d->GetPixel(i));
      ASSERT_GE(v, m * (1 + mb.second.low) - tol) << i;
      ASSERT_LE(v, m * (1 + mb.second.high) + tol) << i;
    }
  }
}

TEST(SignedChamferDistance, AnalyticSphereAndMaurer3D)
{
  const double                              R = 11.0;
  auto                                      image = MakeImage<Image3>({ { 32, 30, 28 } }, Spacing(1.0, 1.0, 1.0));
  itk::ImageRegionIteratorWithIndex<Image3> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    it.Set(std::sqrt(std::pow(i[0] - 15.4, 2) + std::pow(i[1] - 14.6, 2) + std::pow(i[2] - 13.8, 2)) <= R ? 1 : 0);
  }
  auto d = Chamfer(image.GetPointer(), Mask::Chamfer345);
  using Maurer = itk::SignedMaurerDistanceMapImageFilter<Image3, Float3>;
  auto maurer = Maurer::New();
  maurer->SetInput(image);
  maurer->InsideIsPositiveOn();
  maurer->SquaredDistanceOff();
  maurer->UseImageSpacingOn();
  maurer->Update();
  const double tol = 0.5 * std::sqrt(3.0);
  for (it.GoToBegin(); !it.IsAtEnd(); ++it)
  {
    const auto   i = it.GetIndex();
    const double exact = R - std::sqrt(std::pow(i[0] - 15.4, 2) + std::pow(i[1] - 14.6, 2) + std::pow(i[2] - 13.8, 2));
    const double v = d->GetPixel(i);
    ASSERT_EQ(v > 0, it.Get() != 0);
    ASSERT_GE(std::abs(v), std::abs(exact) * (1 + bound345.low) - tol) << i;
    ASSERT_LE(std::abs(v), std::abs(exact) * (1 + bound345.high) + tol) << i;
    // ITK's exact Euclidean transform measures to the boundary pixels' centres: within a
    // pixel of ours, plus the mask's relative error.
    const double m = maurer->GetOutput()->GetPixel(i);
    ASSERT_LE(std::abs(v - m), std::abs(m) * bound345.high + 1.0) << i;
  }
}

TEST(SignedChamferDistance, SliceWiseEqualsEach2DSlice)
{
  auto                             image = MakeImage<Image3>({ { 21, 19, 6 } }, Spacing(0.9, 1.1, 4.0));
  std::mt19937                     rng(3);
  std::bernoulli_distribution      coin(0.4);
  itk::ImageRegionIterator<Image3> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    it.Set(coin(rng) ? 1 : 0);
  }
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    using Filter = itk::SignedChamferDistanceImageFilter<Image3, Float3>;
    auto filter = Filter::New();
    filter->SetInput(image);
    filter->SliceWiseOn();
    filter->SetSliceAxis(axis);
    filter->SetMask(Mask::Chamfer5711);
    filter->SetNumberOfWorkUnits(3);
    filter->Update();
    const auto     size = image->GetLargestPossibleRegion().GetSize();
    const unsigned a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;
    for (itk::IndexValueType s = 0; s < static_cast<itk::IndexValueType>(size[axis]); ++s)
    {
      auto slice = MakeImage<Image2>({ { size[a], size[b] } }, Spacing(image->GetSpacing()[a], image->GetSpacing()[b]));
      for (itk::IndexValueType j = 0; j < static_cast<itk::IndexValueType>(size[b]); ++j)
      {
        for (itk::IndexValueType i = 0; i < static_cast<itk::IndexValueType>(size[a]); ++i)
        {
          Image3::IndexType idx;
          idx[axis] = s;
          idx[a] = i;
          idx[b] = j;
          slice->SetPixel({ { i, j } }, image->GetPixel(idx));
        }
      }
      auto d2 = Chamfer(slice.GetPointer(), Mask::Chamfer5711);
      for (itk::IndexValueType j = 0; j < static_cast<itk::IndexValueType>(size[b]); ++j)
      {
        for (itk::IndexValueType i = 0; i < static_cast<itk::IndexValueType>(size[a]); ++i)
        {
          Image3::IndexType idx;
          idx[axis] = s;
          idx[a] = i;
          idx[b] = j;
          ASSERT_EQ(filter->GetOutput()->GetPixel(idx), d2->GetPixel({ { i, j } }));
        }
      }
    }
  }
}

TEST(SignedChamferDistance, EmptyAndFullImagesGetTheFarValue)
{
  auto image = MakeImage<Image2>({ { 8, 6 } }, Spacing(1.0, 1.0));
  auto d = Chamfer(image.GetPointer(), Mask::Chamfer34);
  EXPECT_FLOAT_EQ(d->GetPixel({ { 3, 3 } }), -static_cast<float>(std::hypot(8.0, 6.0)));
  image->FillBuffer(1);
  image->Modified();
  d = Chamfer(image.GetPointer(), Mask::Chamfer34);
  EXPECT_FLOAT_EQ(d->GetPixel({ { 3, 3 } }), static_cast<float>(std::hypot(8.0, 6.0)));
}

// The 2-D kernel (padded buffer, no bounds tests) gives the same floats as the transform of
// any dimension, on random masks of every shape down to one pixel, with both 2-D masks and
// anisotropic spacing.
TEST(SignedChamferDistance, TwoDimensionalKernelEqualsTheGeneralTransform)
{
  std::mt19937                     rng(7);
  const std::array<double, 2>      spacings[] = { { 1.0, 1.0 }, { 0.7, 2.3 } };
  const std::array<std::size_t, 2> sizes[] = { { 1, 1 }, { 1, 9 }, { 9, 1 }, { 2, 3 }, { 17, 11 }, { 64, 40 } };
  for (const Mask mask : { Mask::Chamfer34, Mask::Chamfer5711 })
  {
    for (const auto & spacing : spacings)
    {
      const dgi::ChamferMetric<2> metric(mask, spacing);
      for (const auto & size : sizes)
      {
        for (const double fill : { 0.0, 0.1, 0.5, 0.9, 1.0 })
        {
          std::bernoulli_distribution inside(fill);
          std::vector<unsigned char>  m(size[0] * size[1]);
          for (auto & v : m)
          {
            v = inside(rng) ? 1 : 0;
          }
          std::vector<float> fast(m.size()), general(m.size());
          dgi::SignedChamferTransform<2>(m.data(), size, metric, 99.0f, fast.data());
          dgi::chamfer_detail::RasterTransform<2>(m.data(), size, metric, 99.0f, general.data());
          for (std::size_t p = 0; p < m.size(); ++p)
          {
            ASSERT_EQ(fast[p], general[p]) << "pixel " << p << " of " << size[0] << "x" << size[1] << ", fill " << fill;
          }
        }
      }
    }
  }
}

TEST(SignedChamferDistance, RejectsInvalidMasksAndSpacing)
{
  auto image = MakeImage<Image2>({ { 8, 6 } }, Spacing(1.0, 1.0));
  using Filter = itk::SignedChamferDistanceImageFilter<Image2, Float2>;
  auto filter = Filter::New();
  filter->SetInput(image);
  filter->SetMask(Mask::Chamfer345);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  // ITK itself refuses a zero spacing (a NaN one aborts inside VNL: readers must check the
  // header first, as the command line does).
  EXPECT_THROW(image->SetSpacing(Spacing(0.0, 1.0)), itk::ExceptionObject);
}
