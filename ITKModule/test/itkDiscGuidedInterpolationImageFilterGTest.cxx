// Tests of itk::DiscGuidedInterpolationImageFilter (shape-based method) on phantoms with known truth.
#include "itkDiscGuidedInterpolationImageFilter.h"

#include "dgiEvaluation.h"
#include "dgiPhantoms.h"

#include "itkCommand.h"
#include "itkImageDuplicator.h"
#include "itkImageRegionIterator.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using LabelImage = dgi::phantom::LabelImage;
using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;
using dgi::phantom::Shape;

LabelImage::Pointer
Copy(const LabelImage * image)
{
  return dgi::phantom::DeepCopy(image);
}

LabelImage::Pointer
Interpolate(const LabelImage * sparse, int axis = -1, unsigned int threads = 0, Filter * filter = nullptr)
{
  Filter::Pointer f = filter;
  if (!f)
  {
    f = Filter::New();
    f->SetMethod(Filter::MethodEnum::ShapeBased);
  }
  f->SetInput(sparse);
  f->SetSliceAxis(axis);
  if (threads)
  {
    f->SetNumberOfWorkUnits(threads);
  }
  f->Update();
  return f->GetOutput();
}

// Reference shape-based interpolation with exact Euclidean distances (ITK's Maurer transform),
// zero level half a pixel from the boundary pixels, linear along z between kept slices.
LabelImage::Pointer
ReferenceShapeBased(const LabelImage * sparse, const std::vector<itk::IndexValueType> & kept)
{
  using Slice = itk::Image<unsigned char, 2>;
  using FloatSlice = itk::Image<float, 2>;
  const auto                       size = sparse->GetLargestPossibleRegion().GetSize();
  const auto                       sp = sparse->GetSpacing();
  std::vector<FloatSlice::Pointer> fields;
  for (const auto z : kept)
  {
    auto in = Slice::New();
    auto out = Slice::New();
    in->SetRegions(Slice::SizeType{ { size[0], size[1] } });
    out->SetRegions(Slice::SizeType{ { size[0], size[1] } });
    itk::Vector<double, 2> s2;
    s2[0] = sp[0];
    s2[1] = sp[1];
    in->SetSpacing(s2);
    out->SetSpacing(s2);
    in->Allocate();
    out->Allocate();
    for (itk::IndexValueType j = 0; j < static_cast<itk::IndexValueType>(size[1]); ++j)
    {
      for (itk::IndexValueType i = 0; i < static_cast<itk::IndexValueType>(size[0]); ++i)
      {
        const bool v = sparse->GetPixel({ { i, j, z } }) != 0;
        in->SetPixel({ { i, j } }, v);
        out->SetPixel({ { i, j } }, !v);
      }
    }
    using Maurer = itk::SignedMaurerDistanceMapImageFilter<Slice, FloatSlice>;
    auto toInside = Maurer::New(); // positive outside: distance to the nearest inside pixel
    toInside->SetInput(in);
    toInside->UseImageSpacingOn();
    toInside->SquaredDistanceOff();
    toInside->Update();
    auto toOutside = Maurer::New(); // positive inside: distance to the nearest outside pixel
    toOutside->SetInput(out);
    toOutside->UseImageSpacingOn();
    toOutside->SquaredDistanceOff();
    toOutside->Update();
    auto field = FloatSlice::New();
    field->SetRegions(Slice::SizeType{ { size[0], size[1] } });
    field->Allocate();
    const double half = 0.5 * std::min(sp[0], sp[1]);
    for (itk::IndexValueType j = 0; j < static_cast<itk::IndexValueType>(size[1]); ++j)
    {
      for (itk::IndexValueType i = 0; i < static_cast<itk::IndexValueType>(size[0]); ++i)
      {
        const bool   v = in->GetPixel({ { i, j } }) != 0;
        const double d = v ? toOutside->GetOutput()->GetPixel({ { i, j } }) - half
                           : -(toInside->GetOutput()->GetPixel({ { i, j } }) - half);
        field->SetPixel({ { i, j } }, static_cast<float>(d));
      }
    }
    fields.push_back(field);
  }
  auto result = Copy(sparse);
  result->FillBuffer(0);
  for (std::size_t k = 0; k + 1 < kept.size(); ++k)
  {
    for (auto z = kept[k]; z <= kept[k + 1]; ++z)
    {
      const double t = double(z - kept[k]) / double(kept[k + 1] - kept[k]);
      for (itk::IndexValueType j = 0; j < static_cast<itk::IndexValueType>(size[1]); ++j)
      {
        for (itk::IndexValueType i = 0; i < static_cast<itk::IndexValueType>(size[0]); ++i)
        {
          const double d = (1 - t) * fields[k]->GetPixel({ { i, j } }) + t * fields[k + 1]->GetPixel({ { i, j } });
          if (d > 0)
          {
            result->SetPixel({ { i, j, z } }, 1);
          }
        }
      }
    }
  }
  return result;
}

struct Sparse
{
  LabelImage::Pointer              truth;
  LabelImage::Pointer              sparse;
  std::vector<itk::IndexValueType> kept;
};

Sparse
MakeSparse(Shape shape, unsigned int n, unsigned int k, unsigned int axis = 2, double spacing = 1.0)
{
  Sparse s;
  s.truth = dgi::phantom::Rasterise(shape, n, spacing);
  s.sparse = Copy(s.truth);
  s.kept = dgi::phantom::KeepEveryKthSlice(s.sparse.GetPointer(), axis, k);
  return s;
}

void
ExpectAnnotatedSlicesReproduced(const LabelImage *                       sparse,
                                const LabelImage *                       result,
                                unsigned int                             axis,
                                const std::vector<itk::IndexValueType> & kept)
{
  itk::ImageRegionConstIteratorWithIndex<LabelImage> it(sparse, sparse->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (std::binary_search(kept.begin(), kept.end(), it.GetIndex()[axis]))
    {
      ASSERT_EQ(result->GetPixel(it.GetIndex()), it.Get()) << it.GetIndex();
    }
  }
}
} // namespace

TEST(DiscGuidedInterpolationShapeBased, SphereAccuracyAndExactAnnotations)
{
  const auto s = MakeSparse(Shape::Sphere, 64, 6);
  auto       result = Interpolate(s.sparse);
  const auto slab = dgi::evaluation::Slab(s.truth.GetPointer(), 2, s.kept.front(), s.kept.back());
  const auto scores = dgi::evaluation::Compare(result.GetPointer(), s.truth.GetPointer(), 1, slab);
  // Measured: Dice 0.982, HD95 4.5 mm, volume -3.3% (shape-based cones at the poles).
  EXPECT_GE(scores.Dice, 0.98);
  EXPECT_LE(scores.Hausdorff95, 5.0);
  EXPECT_LE(std::abs(scores.VolumeErrorPercent), 4.0);
  EXPECT_EQ(scores.ResultComponents, 1u);
  ExpectAnnotatedSlicesReproduced(s.sparse, result, 2, s.kept);
  // Background beyond the outermost annotated slices.
  for (itk::IndexValueType z = 0; z < 64; ++z)
  {
    if (z < s.kept.front() || z > s.kept.back())
    {
      ASSERT_EQ(result->GetPixel({ { 32, 32, z } }), 0);
    }
  }
}

TEST(DiscGuidedInterpolationShapeBased, AgreesWithExactEuclideanReference)
{
  for (Shape shape : { Shape::TorusStanding, Shape::YBranch, Shape::Ellipsoid })
  {
    const auto s = MakeSparse(shape, 64, 5);
    auto       result = Interpolate(s.sparse, 2);
    auto       reference = ReferenceShapeBased(s.sparse, s.kept);
    const auto region = s.truth->GetLargestPossibleRegion();
    const auto a = dgi::evaluation::LabelMask(result.GetPointer(), 1, region);
    const auto b = dgi::evaluation::LabelMask(reference.GetPointer(), 1, region);
    EXPECT_GE(dgi::evaluation::Dice(a, b), 0.985) << static_cast<int>(shape);
  }
}

TEST(DiscGuidedInterpolationShapeBased, PhantomAccuracyAtEveryEighthSlice)
{
  // Correct shape-based figures at k = 8 (notes and issue: about 0.99 / 0.96 / 0.97).
  struct Case
  {
    Shape         shape;
    double        dice;
    unsigned long components;
  };
  for (const Case c : { Case{ Shape::Sphere, 0.985, 1 },
                        Case{ Shape::Ellipsoid, 0.95, 1 },
                        Case{ Shape::YBranch, 0.93, 1 },
                        Case{ Shape::TorusStanding, 0.93, 1 } })
  {
    const auto s = MakeSparse(c.shape, 96, 8);
    auto       result = Interpolate(s.sparse);
    const auto slab = dgi::evaluation::Slab(s.truth.GetPointer(), 2, s.kept.front(), s.kept.back());
    const auto scores = dgi::evaluation::Compare(result.GetPointer(), s.truth.GetPointer(), 1, slab);
    EXPECT_GE(scores.Dice, c.dice) << static_cast<int>(c.shape);
    EXPECT_EQ(scores.ResultComponents, c.components) << static_cast<int>(c.shape);
  }
}

TEST(DiscGuidedInterpolationShapeBased, DetectsTheSliceAxis)
{
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    const auto s = MakeSparse(Shape::Ellipsoid, 48, 4, axis);
    auto       filter = Filter::New();
    filter->SetMethod(Filter::MethodEnum::ShapeBased);
    auto result = Interpolate(s.sparse, -1, 0, filter);
    EXPECT_EQ(filter->GetUsedSliceAxis(), static_cast<int>(axis));
    EXPECT_EQ(filter->GetUsedSlices(), s.kept);
    const auto slab = dgi::evaluation::Slab(s.truth.GetPointer(), axis, s.kept.front(), s.kept.back());
    EXPECT_GE(dgi::evaluation::Compare(result.GetPointer(), s.truth.GetPointer(), 1, slab).Dice, 0.96);
  }
}

TEST(DiscGuidedInterpolationShapeBased, MultiLabelFillsTheUnionWithoutGaps)
{
  const auto s = MakeSparse(Shape::TwoBodiesTwoLabels, 96, 5);
  auto       result = Interpolate(s.sparse);
  // The union of the labels equals the interpolation of the union, voxel for voxel.
  auto binary = Copy(s.sparse);
  for (itk::ImageRegionIterator<LabelImage> it(binary, binary->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(it.Get() ? 1 : 0);
  }
  auto                                      unionResult = Interpolate(binary);
  itk::ImageRegionConstIterator<LabelImage> a(result, result->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<LabelImage> b(unionResult, unionResult->GetLargestPossibleRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    ASSERT_EQ(a.Get() != 0, b.Get() != 0);
  }
  ExpectAnnotatedSlicesReproduced(s.sparse, result, 2, s.kept);
  const auto slab = dgi::evaluation::Slab(s.truth.GetPointer(), 2, s.kept.front(), s.kept.back());
  // Measured: Dice 0.975 (label 1), 0.977 (label 2); all labels together -2.3% in volume.
  EXPECT_GE(dgi::evaluation::Compare(result.GetPointer(), s.truth.GetPointer(), 1, slab).Dice, 0.97);
  EXPECT_GE(dgi::evaluation::Compare(result.GetPointer(), s.truth.GetPointer(), 2, slab).Dice, 0.97);
  EXPECT_LE(std::abs(dgi::evaluation::Compare(result.GetPointer(), s.truth.GetPointer(), 0, slab).VolumeErrorPercent),
            3.0);
}

TEST(DiscGuidedInterpolationShapeBased, MissingLabelFadesOutMidGap)
{
  // A block annotated on slices 0 and 10: label 2 on slice 0 gives way to label 1 on slice 10.
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 20, 20, 11 } });
  image->Allocate(true);
  for (itk::IndexValueType j = 5; j < 15; ++j)
  {
    for (itk::IndexValueType i = 5; i < 15; ++i)
    {
      image->SetPixel({ { i, j, 0 } }, 2);
      image->SetPixel({ { i, j, 10 } }, 1);
    }
  }
  auto result = Interpolate(image, 2);
  EXPECT_EQ(result->GetPixel({ { 10, 10, 4 } }), 2);
  EXPECT_EQ(result->GetPixel({ { 10, 10, 6 } }), 1);
  for (itk::IndexValueType z = 0; z <= 10; ++z)
  {
    EXPECT_NE(result->GetPixel({ { 10, 10, z } }), 0) << z;
  }
}

TEST(DiscGuidedInterpolationShapeBased, ExplicitSlicesCapAndAdjacentSlices)
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 16, 16, 12 } });
  image->Allocate(true);
  for (itk::IndexValueType z : { 2, 3 })
  {
    for (itk::IndexValueType j = 4; j < 12; ++j)
    {
      for (itk::IndexValueType i = 4; i < 12; ++i)
      {
        image->SetPixel({ { i, j, z } }, 3);
      }
    }
  }
  // Detected slices 2 and 3 (adjacent): they are reproduced and nothing else is set.
  auto filter = Filter::New();
  filter->SetMethod(Filter::MethodEnum::ShapeBased);
  auto result = Interpolate(image, 2, 0, filter);
  EXPECT_EQ(filter->GetUsedSlices(), (std::vector<itk::IndexValueType>{ 2, 3 }));
  ExpectAnnotatedSlicesReproduced(image, result, 2, { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 });
  // An empty slice 11 listed as annotated caps the object: it shrinks towards slice 11.
  auto capped = Filter::New();
  capped->SetMethod(Filter::MethodEnum::ShapeBased);
  capped->SetAnnotatedSlices({ 3, 11 });
  auto r2 = Interpolate(image, 2, 0, capped);
  EXPECT_EQ(r2->GetPixel({ { 7, 7, 3 } }), 3);
  EXPECT_EQ(r2->GetPixel({ { 7, 7, 4 } }), 3);
  EXPECT_EQ(r2->GetPixel({ { 4, 4, 5 } }), 0);
  EXPECT_EQ(r2->GetPixel({ { 7, 7, 11 } }), 0);
  EXPECT_EQ(r2->GetPixel({ { 7, 7, 2 } }), 0); // slice 2 is not in the list: not an annotation
}

TEST(DiscGuidedInterpolationShapeBased, UnselectedLabelsAreLeftUntouched)
{
  const auto s = MakeSparse(Shape::TwoBodiesTwoLabels, 48, 4);
  auto       input = Copy(s.sparse);
  input->SetPixel({ { 1, 1, 1 } }, 9); // a stray voxel of another label, off the annotated slices
  auto filter = Filter::New();
  filter->SetMethod(Filter::MethodEnum::ShapeBased);
  filter->SetLabels({ 2 });
  auto                                      result = Interpolate(input, 2, 0, filter);
  itk::ImageRegionConstIterator<LabelImage> in(input, input->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<LabelImage> out(result, result->GetLargestPossibleRegion());
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    if (in.Get() == 1 || in.Get() == 9)
    {
      ASSERT_EQ(out.Get(), in.Get());
    }
    ASSERT_TRUE(out.Get() == in.Get() || out.Get() == 2 || (in.Get() == 2 && out.Get() == 0));
  }
}

TEST(DiscGuidedInterpolationShapeBased, SpacingAndDirectionAreHonoured)
{
  // Anisotropic slices (0.8 x 0.8 x 2.5 mm): a sphere in mm, every 3rd slice.
  auto truth = dgi::phantom::Rasterise(Shape::Sphere, { 64, 64, 24 }, { 0.8, 0.8, 2.5 });
  auto sparse = Copy(truth);
  auto kept = dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 3);
  auto result = Interpolate(sparse);
  auto slab = dgi::evaluation::Slab(truth.GetPointer(), 2, kept.front(), kept.back());
  // 7.5 mm between annotated slices on a sphere of radius 19 mm: measured Dice 0.963.
  EXPECT_GE(dgi::evaluation::Compare(result.GetPointer(), truth.GetPointer(), 1, slab).Dice, 0.955);
  // A rotated direction matrix and a shifted origin change nothing in index space.
  auto                      rotated = Copy(sparse);
  LabelImage::DirectionType dir;
  const double              c = std::cos(0.4), sn = std::sin(0.4);
  dir[0][0] = c, dir[0][1] = -sn, dir[0][2] = 0;
  dir[1][0] = 0, dir[1][1] = 0, dir[1][2] = -1;
  dir[2][0] = sn, dir[2][1] = c, dir[2][2] = 0;
  rotated->SetDirection(dir);
  LabelImage::PointType origin;
  origin[0] = -12.5, origin[1] = 40.25, origin[2] = 3.0;
  rotated->SetOrigin(origin);
  auto                                      r2 = Interpolate(rotated);
  itk::ImageRegionConstIterator<LabelImage> a(result, result->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<LabelImage> b(r2, r2->GetLargestPossibleRegion());
  std::size_t                               differ = 0;
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    differ += a.Get() != b.Get();
  }
  EXPECT_EQ(differ, 0u);
}

TEST(DiscGuidedInterpolationShapeBased, DeterministicAcrossThreads)
{
  const auto                                s = MakeSparse(Shape::TwoBodiesTwoLabels, 48, 5);
  auto                                      one = Interpolate(s.sparse, -1, 1);
  auto                                      four = Interpolate(s.sparse, -1, 4);
  itk::ImageRegionConstIterator<LabelImage> a(one, one->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<LabelImage> b(four, four->GetLargestPossibleRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    ASSERT_EQ(a.Get(), b.Get());
  }
}

TEST(DiscGuidedInterpolationShapeBased, ProgressAndAbort)
{
  const auto s = MakeSparse(Shape::Sphere, 48, 4);
  auto       filter = Filter::New();
  filter->SetInput(s.sparse);
  std::vector<float> progress;
  auto               observer = itk::CStyleCommand::New();
  observer->SetClientData(&progress);
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
  });
  filter->AddObserver(itk::ProgressEvent(), observer);
  filter->Update();
  ASSERT_FALSE(progress.empty());
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);

  auto aborting = Filter::New();
  aborting->SetInput(s.sparse);
  auto abort = itk::CStyleCommand::New();
  abort->SetCallback([](itk::Object * caller, const itk::EventObject &, void *) {
    auto * p = static_cast<itk::ProcessObject *>(caller);
    if (p->GetProgress() > 0.4f)
    {
      p->AbortGenerateDataOn();
    }
  });
  aborting->AddObserver(itk::ProgressEvent(), abort);
  EXPECT_THROW(aborting->Update(), itk::ProcessAborted);
}

TEST(DiscGuidedInterpolationShapeBased, ClearErrors)
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 8, 8, 8 } });
  image->Allocate(true);
  auto expectMessage = [](const LabelImage * input, const std::string & part, Filter * f = nullptr) {
    Filter::Pointer filter = f ? f : Filter::New().GetPointer();
    filter->SetInput(input);
    try
    {
      filter->Update();
      ADD_FAILURE() << "no exception; expected: " << part;
    }
    catch (const itk::ExceptionObject & e)
    {
      EXPECT_NE(std::string(e.GetDescription()).find(part), std::string::npos) << e.GetDescription();
    }
  };
  expectMessage(image, "empty");
  image->SetPixel({ { 3, 3, 3 } }, 1);
  expectMessage(image, "Only one annotated slice");
  image->SetPixel({ { 3, 3, 6 } }, 1);
  auto f = Filter::New();
  f->SetLabels({ 4 });
  expectMessage(image, "Label 4 does not occur", f);
  auto h = Filter::New();
  h->SetAnnotatedSlices({ 3, 9 });
  h->SetSliceAxis(2);
  expectMessage(image, "outside the image", h);
}

namespace
{
/** Sets label `v` on the box [i0, i1) x [j0, j1) of slice z. */
void
Fill(LabelImage *          image,
     itk::IndexValueType   z,
     itk::IndexValueType   i0,
     itk::IndexValueType   i1,
     itk::IndexValueType   j0,
     itk::IndexValueType   j1,
     LabelImage::PixelType v)
{
  for (itk::IndexValueType j = j0; j < j1; ++j)
  {
    for (itk::IndexValueType i = i0; i < i1; ++i)
    {
      image->SetPixel({ { i, j, z } }, v);
    }
  }
}

/** Voxels of label v on slice z. */
std::size_t
CountOnSlice(const LabelImage * image, itk::IndexValueType z, LabelImage::PixelType v)
{
  std::size_t  n = 0;
  const auto & size = image->GetLargestPossibleRegion().GetSize();
  for (itk::IndexValueType j = 0; j < static_cast<itk::IndexValueType>(size[1]); ++j)
  {
    for (itk::IndexValueType i = 0; i < static_cast<itk::IndexValueType>(size[0]); ++i)
    {
      n += image->GetPixel({ { i, j, z } }) == v;
    }
  }
  return n;
}

/** A liver (label 1, 20 x 20) drawn on slices 10, 20, 30 and a kidney (label 2, 15 x 15, beside
 * it) on slices 15 and 25: labels annotated on slices of their own. */
LabelImage::Pointer
LiverAndKidney()
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 64, 64, 41 } });
  image->Allocate(true);
  for (itk::IndexValueType z : { 10, 20, 30 })
  {
    Fill(image, z, 10, 30, 10, 30, 1);
  }
  for (itk::IndexValueType z : { 15, 25 })
  {
    Fill(image, z, 40, 55, 40, 55, 2);
  }
  return image;
}

/** A tiled map: label 1 fills a 48 x 48 square on slices 0, 8, 16; on slice 8 a 16 x 16 label 2
 * sits inside it, on that slice only. */
LabelImage::Pointer
LabelOnOneKeptSlice()
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 64, 64, 17 } });
  image->Allocate(true);
  for (itk::IndexValueType z : { 0, 8, 16 })
  {
    Fill(image, z, 8, 56, 8, 56, 1);
  }
  Fill(image, 8, 24, 40, 24, 40, 2);
  return image;
}
} // namespace

// Per-label slices (detected: the liver's slices 10..30 hold two kidney slices, the kidney's
// span one liver slice): each label is interpolated between its own slices only, whole on every
// slice of its span, and nothing of the one leaks into the other's span.
TEST(DiscGuidedInterpolationLabelSlices, PerLabelSlicesAreInterpolatedApart)
{
  for (const auto method : { Filter::MethodEnum::ShapeBased, Filter::MethodEnum::DiscGuidedAligned })
  {
    auto filter = Filter::New();
    filter->SetMethod(method);
    const auto result = Interpolate(LiverAndKidney(), -1, 0, filter);
    EXPECT_EQ(filter->GetUsedLabelSlices(), Filter::LabelSlicesEnum::PerLabel);
    for (itk::IndexValueType z = 0; z < 41; ++z)
    {
      EXPECT_EQ(CountOnSlice(result, z, 1), z >= 10 && z <= 30 ? 400u : 0u) << z;
      EXPECT_EQ(CountOnSlice(result, z, 2), z >= 15 && z <= 25 ? 225u : 0u) << z;
    }
  }
}

// Shared slices: a label drawn on one kept slice of a tiled map is absent from the two
// neighbouring annotated slices and fades out over about half of each gap (its deepest point
// reaches zero at mid-gap) instead of staying on its own slice; the union stays whole.
TEST(DiscGuidedInterpolationLabelSlices, SharedSlicesFadeALabelOutByMidGap)
{
  auto       filter = Filter::New();
  const auto result = Interpolate(LabelOnOneKeptSlice(), -1, 0, filter);
  EXPECT_EQ(filter->GetUsedLabelSlices(), Filter::LabelSlicesEnum::Shared);
  EXPECT_EQ(CountOnSlice(result, 8, 2), 256u);
  for (const itk::IndexValueType z : { 6, 7, 9, 10 })
  {
    EXPECT_GT(CountOnSlice(result, z, 2), 30u) << z; // the far value gave 0 here
    EXPECT_LT(CountOnSlice(result, z, 2), 256u) << z;
  }
  for (const itk::IndexValueType z : { 0, 1, 2, 3, 13, 14, 15, 16 })
  {
    EXPECT_EQ(CountOnSlice(result, z, 2), 0u) << z;
  }
  for (itk::IndexValueType z = 0; z <= 16; ++z)
  {
    EXPECT_EQ(CountOnSlice(result, z, 1) + CountOnSlice(result, z, 2), 48u * 48u) << z;
  }
}

// The rule can be forced either way: shared on the liver and kidney (the liver is absent from
// the kidney's slices, so it narrows towards them), per-label on the tiled map (label 2, on one
// slice only, is kept as drawn and label 1 interpolated apart).
TEST(DiscGuidedInterpolationLabelSlices, TheRuleCanBeForced)
{
  auto shared = Filter::New();
  shared->SetMethod(Filter::MethodEnum::ShapeBased);
  shared->SetLabelSlices(Filter::LabelSlicesEnum::Shared);
  const auto a = Interpolate(LiverAndKidney(), -1, 0, shared);
  EXPECT_EQ(shared->GetUsedLabelSlices(), Filter::LabelSlicesEnum::Shared);
  EXPECT_EQ(CountOnSlice(a, 10, 1), 400u);
  EXPECT_EQ(CountOnSlice(a, 15, 1), 0u);
  EXPECT_LT(CountOnSlice(a, 12, 1), 400u);

  auto perLabel = Filter::New();
  perLabel->SetMethod(Filter::MethodEnum::ShapeBased);
  perLabel->SetLabelSlices(Filter::LabelSlicesEnum::PerLabel);
  const auto b = Interpolate(LabelOnOneKeptSlice(), -1, 0, perLabel);
  EXPECT_EQ(perLabel->GetUsedLabelSlices(), Filter::LabelSlicesEnum::PerLabel);
  EXPECT_EQ(CountOnSlice(b, 8, 2), 256u);
  EXPECT_EQ(CountOnSlice(b, 7, 2), 0u);
  EXPECT_EQ(CountOnSlice(b, 9, 2), 0u);
  EXPECT_EQ(CountOnSlice(b, 4, 1), 48u * 48u);
}

// Every slice from the first to the last annotated one is annotated: the update gives the input
// back without computing the sections (no disc counts), as the whole computation does (kept
// distance function: every section computed); with per-label slices too, and with listed slices
// that leave labelled voxels out, which the interpolation overwrites.
TEST(DiscGuidedInterpolationLabelSlices, EverySliceAnnotatedGivesTheInputWithoutComputing)
{
  const auto full = dgi::phantom::Rasterise(Shape::TwoBodiesTwoLabels, 32);
  auto       same = [](const LabelImage * a, const LabelImage * b) {
    const auto n = a->GetBufferedRegion().GetNumberOfPixels();
    return std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, b->GetBufferPointer());
  };
  for (const auto slices : { Filter::LabelSlicesEnum::Shared, Filter::LabelSlicesEnum::PerLabel })
  {
    SCOPED_TRACE(slices == Filter::LabelSlicesEnum::Shared ? "shared" : "per-label");
    auto quick = Filter::New();
    quick->SetLabelSlices(slices);
    const auto a = Interpolate(full, 2, 0, quick);
    EXPECT_TRUE(same(a, full));
    EXPECT_TRUE(quick->GetDiscCounts().empty());
    auto whole = Filter::New();
    whole->SetMethod(Filter::MethodEnum::DiscGuidedAligned);
    whole->SetLabelSlices(slices);
    whole->KeepDistanceFunctionOn();
    const auto b = Interpolate(full, 2, 0, whole);
    EXPECT_TRUE(same(b, full));
    EXPECT_FALSE(whole->GetDiscCounts().empty());
  }
  // Slices 6 to 20 listed: the voxels of slices 21 to 25 lie beyond the last one, outside.
  auto                  listed = Filter::New();
  Filter::SliceListType first;
  for (itk::IndexValueType z = 6; z <= 20; ++z)
  {
    first.push_back(z);
  }
  listed->SetAnnotatedSlices(first);
  const auto c = Interpolate(full, 2, 0, listed);
  EXPECT_FALSE(same(c, full));
  EXPECT_EQ(CountOnSlice(c, 23, 1) + CountOnSlice(c, 23, 2), 0u);
}

// One annotated slice whose outline has gaps in-plane (two blobs): the labelled voxels lie on one
// slice along z, so that is the axis, and the filter refuses instead of choosing an in-plane axis
// along which every slice is annotated and returning the input.
TEST(DiscGuidedInterpolationLabelSlices, OneAnnotatedSliceIsRefusedWithAutoAxis)
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 32, 32, 12 } });
  image->Allocate(true);
  Fill(image, 5, 4, 10, 4, 28, 1);
  Fill(image, 5, 20, 26, 4, 28, 1);
  auto filter = Filter::New();
  filter->SetInput(image);
  try
  {
    filter->Update();
    FAIL() << "a single annotated slice was interpolated along axis " << filter->GetUsedSliceAxis();
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("Only one annotated slice (slice 5 along axis 2)"),
              std::string::npos)
      << e.GetDescription();
  }
}
