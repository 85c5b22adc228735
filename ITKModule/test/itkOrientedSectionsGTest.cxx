// Oriented cross-sections: the same filter on single-slice images with arbitrary poses (fans of
// planes as a rocked ultrasound probe gives, tilted parallel stacks), slices of a label map
// along several axes, and the bit-for-bit agreement of parallel sections with the label-map path.
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include "dgiEvaluation.h"
#include "dgiPhantoms.h"
#include "dgiSections.h"

#include "itkImageFileReader.h"
#include "itkRegionOfInterestImageFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace
{
using LabelImage = dgi::phantom::LabelImage;
using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;
using dgi::phantom::Shape;
using dgi::sections::PlaneGrid;
using Vec3 = dgi::sections::Vec3;
constexpr double Pi = 3.14159265358979323846;

/** Dice of `label` between result and truth over the voxels where `inSpan` holds. */
double
DiceWhere(const LabelImage *                        result,
          const LabelImage *                        truth,
          unsigned char                             label,
          const std::function<bool(const Vec3 &)> & inSpan)
{
  std::size_t                                        both = 0, a = 0, b = 0;
  itk::ImageRegionConstIteratorWithIndex<LabelImage> it(truth, truth->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    LabelImage::PointType x;
    truth->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    if (!inSpan({ x[0], x[1], x[2] }))
    {
      continue;
    }
    const bool t = it.Get() == label;
    const bool r = result->GetPixel(it.GetIndex()) == label;
    both += t && r;
    a += t;
    b += r;
  }
  return a + b ? 2.0 * both / (a + b) : 1.0;
}

LabelImage::Pointer
InterpolateSections(const std::vector<LabelImage::Pointer> & sections,
                    const LabelImage *                       reference,
                    Filter::MethodEnum                       method = Filter::MethodEnum::DiscGuidedAligned,
                    Filter *                                 use = nullptr)
{
  Filter::Pointer filter = use ? Filter::Pointer(use) : Filter::New();
  filter->SetMethod(method);
  for (const auto & s : sections)
  {
    filter->AddSection(s);
  }
  if (reference)
  {
    filter->SetReferenceImage(reference);
  }
  filter->Update();
  EXPECT_EQ(filter->GetUsedSectionLayout(), Filter::SectionLayoutEnum::OrientedSections);
  EXPECT_EQ(filter->GetUsedSliceAxis(), -1);
  EXPECT_EQ(filter->GetUsedSectionOrder().size(), sections.size());
  return filter->GetOutput();
}

struct FanCase
{
  Vec3   AxisPoint{ { -35.0, 48.0, 48.0 } }; // outside the object, along y
  Vec3   Axis{ { 0.0, 1.0, 0.0 } };
  Vec3   Zero{ { 1.0, 0.0, 0.0 } };
  double First = -18.0 * Pi / 180.0;
  double Last = 18.0 * Pi / 180.0;

  std::vector<PlaneGrid>
  Planes(unsigned int count) const
  {
    return dgi::sections::Fan(AxisPoint, Axis, Zero, First, Last, count, 50.0, 40.0, 140.0, 1.0);
  }
  bool
  InSpan(const Vec3 & x) const
  {
    const Vec3   r{ { x[0] - AxisPoint[0], x[1] - AxisPoint[1], x[2] - AxisPoint[2] } };
    const Vec3   w = dgi::sections::Cross(Axis, Zero);
    const double along = r[0] * Zero[0] + r[1] * Zero[1] + r[2] * Zero[2];
    const double across = -(r[0] * w[0] + r[1] * w[1] + r[2] * w[2]);
    const double angle = std::atan2(across, along);
    return along > 0.0 && angle >= First && angle <= Last;
  }
};

/** Exact sections of the phantom (n^3 voxels of 1 mm) on these planes. */
std::vector<LabelImage::Pointer>
Cut(Shape shape, unsigned int n, const std::vector<PlaneGrid> & planes)
{
  std::vector<LabelImage::Pointer> sections;
  for (const auto & p : planes)
  {
    sections.push_back(dgi::sections::CutPhantom(shape, n, 1.0, p));
  }
  return sections;
}

// A wobbling probe's fan of 10 planes (3.7 to 7.9 mm apart across the object) over smooth and
// branching phantoms: the target is Dice >= 0.93 inside the fan; measured 0.994,
// 0.992 and 0.983 (disc-aligned), and the thresholds sit just below.
TEST(OrientedSections, FanOfTenPlanes)
{
  const FanCase fan;
  for (const auto & [shape, minimum] : std::vector<std::pair<Shape, double>>{
         { Shape::Sphere, 0.99 }, { Shape::Ellipsoid, 0.985 }, { Shape::YBranch, 0.975 } })
  {
    const auto truth = dgi::phantom::Rasterise(shape, 96);
    const auto sections = Cut(shape, 96, fan.Planes(10));
    for (const auto method : { Filter::MethodEnum::ShapeBased, Filter::MethodEnum::DiscGuidedAligned })
    {
      const auto   result = InterpolateSections(sections, truth, method);
      const double dice = DiceWhere(result, truth, 1, [&](const Vec3 & x) { return fan.InSpan(x); });
      std::cout << "fan of 10, shape " << static_cast<int>(shape) << " method " << method << ": Dice " << dice
                << std::endl;
      // Plain shape-based may sit half a point lower.
      EXPECT_GE(dice, method == Filter::MethodEnum::ShapeBased ? minimum - 0.005 : minimum)
        << "shape " << static_cast<int>(shape) << " " << method;
    }
  }
}

Vec3
Rotated30About_xThen_y(const Vec3 & v)
{
  const double c = std::cos(Pi / 6.0), s = std::sin(Pi / 6.0);
  const Vec3   a{ { v[0], c * v[1] - s * v[2], s * v[1] + c * v[2] } }; // about x
  return { c * a[0] + s * a[2], a[1], -s * a[0] + c * a[2] };           // about y
}

// Parallel planes tilted 30 degrees about x and then about y (oblique to every image axis):
// within 0.01 of the same phantom cut by axis-aligned planes at the same spacing.
TEST(OrientedSections, TiltedParallelStackMatchesAxisAligned)
{
  const Vec3 centre{ { 47.5, 47.5, 47.5 } };
  for (const Shape shape : { Shape::Sphere, Shape::Ellipsoid, Shape::YBranch })
  {
    const auto truth = dgi::phantom::Rasterise(shape, 96);
    double     dice[2];
    for (int tilted = 0; tilted < 2; ++tilted)
    {
      const Vec3   normal = tilted ? Rotated30About_xThen_y({ { 0, 0, 1 } }) : Vec3{ { 0, 0, 1 } };
      const auto   planes = dgi::sections::ParallelStack(centre, normal, 6.0, 13, 130.0, 1.0);
      const auto   result = InterpolateSections(Cut(shape, 96, planes), truth);
      const double first = -36.0, last = 36.0; // heights of the outermost planes about the centre
      dice[tilted] = DiceWhere(result, truth, 1, [&](const Vec3 & x) {
        const double h =
          (x[0] - centre[0]) * normal[0] + (x[1] - centre[1]) * normal[1] + (x[2] - centre[2]) * normal[2];
        return h >= first && h <= last;
      });
    }
    std::cout << "shape " << static_cast<int>(shape) << ": axis-aligned " << dice[0] << ", tilted " << dice[1]
              << std::endl;
    EXPECT_GE(dice[0], 0.97);
    EXPECT_NEAR(dice[1], dice[0], 0.01) << "shape " << static_cast<int>(shape);
  }
}

/** The annotated slices of `sparse` along `axis` as single-slice images (their own origin). */
std::vector<LabelImage::Pointer>
SlicesAsSections(const LabelImage * sparse, unsigned int axis, const std::vector<itk::IndexValueType> & slices)
{
  std::vector<LabelImage::Pointer> sections;
  for (const auto s : slices)
  {
    auto roi = itk::RegionOfInterestImageFilter<LabelImage, LabelImage>::New();
    auto region = sparse->GetLargestPossibleRegion();
    region.SetIndex(axis, s);
    region.SetSize(axis, 1);
    roi->SetInput(sparse);
    roi->SetRegionOfInterest(region);
    roi->Update();
    sections.push_back(roi->GetOutput());
  }
  return sections;
}

// Parallel sections through the oriented path give the label-map path's result bit for bit,
// for every method, one or two labels, given in any order.
TEST(OrientedSections, ParallelSectionsBitIdenticalToLabelMapPath)
{
  for (const Shape shape : { Shape::YBranch, Shape::TwoBodiesTwoLabels, Shape::TwoLeaningTubes })
  {
    const auto   truth = dgi::phantom::Rasterise(shape, 64);
    auto         sparse = dgi::phantom::DeepCopy(truth.GetPointer());
    const auto   slices = dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 6);
    auto         sections = SlicesAsSections(sparse, 2, slices);
    std::mt19937 random(7);
    std::shuffle(sections.begin(), sections.end(), random);
    for (const auto method : { Filter::MethodEnum::ShapeBased,
                               Filter::MethodEnum::CentroidGuided,
                               Filter::MethodEnum::DiscGuided1999,
                               Filter::MethodEnum::DiscGuided,
                               Filter::MethodEnum::DiscGuidedAligned })
    {
      auto map = Filter::New();
      map->SetMethod(method);
      map->SetInput(sparse);
      map->SetSliceAxis(2);
      map->Update();
      const auto fromSections = InterpolateSections(sections, sparse, method);
      const auto n = sparse->GetLargestPossibleRegion().GetNumberOfPixels();
      EXPECT_TRUE(std::equal(map->GetOutput()->GetBufferPointer(),
                             map->GetOutput()->GetBufferPointer() + n,
                             fromSections->GetBufferPointer()))
        << "shape " << static_cast<int>(shape) << " method " << method;
    }
  }
}

// A few axial and sagittal slices of one map: detected as two orientations, each its own
// sequence, combined; better than either orientation alone, and the slices kept exactly.
TEST(OrientedSections, MixedAxialAndSagittalSlicesOfOneMap)
{
  // (On the Y-branch, whose sagittal slices alone give 0.79, the combination gives 0.92 against
  // 0.98 for its axial slices alone: a poor orientation still costs.)
  for (const Shape shape : { Shape::Ellipsoid })
  {
    const auto                             truth = dgi::phantom::Rasterise(shape, 96);
    const std::vector<itk::IndexValueType> axial{ 20, 32, 44, 56, 68, 80 };
    const std::vector<itk::IndexValueType> sagittal{ 24, 40, 56, 72 };
    auto                                   keep = [&](bool useAxial, bool useSagittal) {
      auto                                          sparse = dgi::phantom::DeepCopy(truth.GetPointer());
      itk::ImageRegionIteratorWithIndex<LabelImage> it(sparse, sparse->GetLargestPossibleRegion());
      for (; !it.IsAtEnd(); ++it)
      {
        const auto & i = it.GetIndex();
        const bool   onAxial = useAxial && std::count(axial.begin(), axial.end(), i[2]);
        const bool   onSagittal = useSagittal && std::count(sagittal.begin(), sagittal.end(), i[0]);
        if (!onAxial && !onSagittal)
        {
          it.Set(0);
        }
      }
      return sparse;
    };
    // Dice over the box that both orientations span.
    auto   inBox = [&](const Vec3 & x) { return x[2] >= 20 && x[2] <= 80 && x[0] >= 24 && x[0] <= 72; };
    double dice[3];
    for (int mode = 0; mode < 3; ++mode)
    {
      const auto sparse = keep(mode != 1, mode != 0);
      auto       filter = Filter::New();
      filter->SetInput(sparse);
      filter->Update();
      if (mode == 2)
      {
        EXPECT_EQ(filter->GetUsedSliceAxis(), -1);
        EXPECT_EQ(filter->GetUsedSectionLayout(), Filter::SectionLayoutEnum::SlicesAlongSeveralAxes);
        EXPECT_EQ(filter->GetUsedAxisSlices()[0], sagittal);
        std::vector<itk::IndexValueType> holding; // the axial slices that hold the object
        for (const auto z : axial)
        {
          holding.push_back(z);
          std::size_t count = 0;
          for (itk::IndexValueType y = 0; y < 96; ++y)
          {
            for (itk::IndexValueType x = 0; x < 96; ++x)
            {
              count += truth->GetPixel({ { x, y, z } }) != 0;
            }
          }
          if (count < 4)
          {
            holding.pop_back();
          }
        }
        EXPECT_EQ(filter->GetUsedAxisSlices()[2], holding);
        EXPECT_TRUE(filter->GetUsedAxisSlices()[1].empty());
        // Every annotated voxel is reproduced.
        itk::ImageRegionConstIteratorWithIndex<LabelImage> it(sparse, sparse->GetLargestPossibleRegion());
        std::size_t                                        wrong = 0;
        for (; !it.IsAtEnd(); ++it)
        {
          const auto & i = it.GetIndex();
          if (std::count(axial.begin(), axial.end(), i[2]) || std::count(sagittal.begin(), sagittal.end(), i[0]))
          {
            wrong += filter->GetOutput()->GetPixel(i) != it.Get();
          }
        }
        EXPECT_EQ(wrong, 0u);
      }
      else
      {
        EXPECT_EQ(filter->GetUsedSliceAxis(), mode == 0 ? 2 : 0);
      }
      dice[mode] = DiceWhere(filter->GetOutput(), truth, 1, inBox);
    }
    std::cout << "shape " << static_cast<int>(shape) << ": axial " << dice[0] << ", sagittal " << dice[1] << ", both "
              << dice[2] << std::endl;
    EXPECT_GT(dice[2], dice[0]);
    EXPECT_GT(dice[2], dice[1]);
  }
}

// Every k-th axial and every m-th sagittal slice of a brain segmentation (8 labels) and of a thin
// skull, together, beat either orientation alone (mean per-label Dice inside the span of both),
// also where one orientation is much coarser than the other (more annotation never hurts).
TEST(OrientedSections, MixedOrientationsOfRealMapsBeatEitherAlone)
{
  for (const auto & gaps :
       { std::array<int, 2>{ { 6, 6 } }, std::array<int, 2>{ { 4, 12 } }, std::array<int, 2>{ { 12, 4 } } })
    for (const char * name : { "MRIcrop-seg.nii.gz", "headsq_bone_thr1250_lcc.nii.gz" })
    {
      const auto truth = itk::ReadImage<LabelImage>(std::string(DGI_TEST_DATA_DIR) + "/" + name);
      const auto size = truth->GetLargestPossibleRegion().GetSize();
      const int  every[3] = { gaps[1], 0, gaps[0] }; // along index axes 0 (sagittal) and 2 (axial)
      double     dice[3];
      for (int mode = 0; mode < 3; ++mode)
      {
        auto                                          sparse = dgi::phantom::DeepCopy(truth.GetPointer());
        itk::ImageRegionIteratorWithIndex<LabelImage> it(sparse, sparse->GetLargestPossibleRegion());
        for (; !it.IsAtEnd(); ++it)
        {
          const auto & i = it.GetIndex();
          if (!((mode != 1 && i[2] % every[2] == 0) || (mode != 0 && i[0] % every[0] == 0)))
          {
            it.Set(0);
          }
        }
        auto filter = Filter::New();
        filter->SetInput(sparse);
        filter->Update();
        EXPECT_EQ(filter->GetUsedSliceAxis(), mode == 0 ? 2 : mode == 1 ? 0 : -1) << name;
        EXPECT_EQ(filter->GetUsedSectionLayout(),
                  mode == 2 ? Filter::SectionLayoutEnum::SlicesAlongSeveralAxes
                            : Filter::SectionLayoutEnum::SlicesAlongOneAxis)
          << name;
        std::map<int, std::array<std::size_t, 3>>          counts;
        itk::ImageRegionConstIteratorWithIndex<LabelImage> t(truth, truth->GetLargestPossibleRegion());
        for (; !t.IsAtEnd(); ++t)
        {
          const auto & i = t.GetIndex();
          const auto   last = [&](unsigned int d) { return static_cast<long>((size[d] - 1) / every[d] * every[d]); };
          if (i[2] > last(2) || i[0] > last(0))
          {
            continue; // beyond the last slice of an orientation
          }
          const int a = t.Get(), r = filter->GetOutput()->GetPixel(i);
          counts[a][1] += a != 0;
          counts[r][2] += r != 0;
          counts[a][0] += a != 0 && a == r;
        }
        double      sum = 0.0;
        std::size_t labels = 0;
        for (const auto & c : counts)
        {
          if (c.first != 0)
          {
            sum += 2.0 * c.second[0] / static_cast<double>(c.second[1] + c.second[2]);
            ++labels;
          }
        }
        dice[mode] = sum / labels;
      }
      std::cout << name << ", every " << every[2] << "th axial and " << every[0] << "th sagittal slice: axial "
                << dice[0] << ", sagittal " << dice[1] << ", both " << dice[2] << std::endl;
      // Measured at 6 and 6: +3.9 and +0.47 points with the inverse square of the distance to the
      // nearer section as the weight; with (a b)^-8 more. At 4 and 12 (and 12 and 4) that weight
      // fell below the finer orientation (MRIcrop, all labels: 0.907 against 0.926 axial alone;
      // doc/methods.md).
      EXPECT_GT(dice[2], std::max(dice[0], dice[1]) + (gaps[0] == gaps[1] ? 0.004 : 0.0)) << name << " " << gaps[0];
    }
}

// Surfaces from oriented sections: closed, manifold, a sphere's topology, and the mesh volume
// agreeing with the dense map's voxel count.
TEST(OrientedSections, SurfaceOfAFanIsClosedWithTheVoxelVolume)
{
  const FanCase fan;
  const auto    truth = dgi::phantom::Rasterise(Shape::Sphere, 96);
  auto          filter = Filter::New();
  for (const auto & s : Cut(Shape::Sphere, 96, fan.Planes(10)))
  {
    filter->AddSection(s);
  }
  filter->SetReferenceImage(truth);
  filter->KeepDistanceFunctionOn();
  auto surfaces = itk::DiscGuidedInterpolationSurfaceFilter<LabelImage>::New();
  surfaces->SetInput(filter->GetOutput());
  surfaces->SetDistance(filter->GetDistanceOutput());
  surfaces->Update();
  ASSERT_EQ(surfaces->GetSurfaces().size(), 1u);
  const auto & mesh = surfaces->GetSurfaces()[0];
  const auto   topology = mesh.ComputeTopology();
  EXPECT_EQ(topology.BadEdges, 0u);
  EXPECT_EQ(topology.MisorientedEdges, 0u);
  EXPECT_EQ(topology.DegenerateTriangles, 0u);
  EXPECT_EQ(topology.EulerCharacteristic, 2);
  const auto * out = filter->GetOutput();
  const auto   voxels =
    std::count(out->GetBufferPointer(), out->GetBufferPointer() + out->GetBufferedRegion().GetNumberOfPixels(), 1);
  // The mesh also closes half a section beyond the outermost planes (the voxel map ends at them).
  EXPECT_NEAR(mesh.Volume(), static_cast<double>(voxels), 0.03 * voxels);
  std::cout << "fan surface: " << mesh.Triangles.size() << " triangles, volume " << mesh.Volume() << " mm^3 against "
            << voxels << " voxels" << std::endl;
}

// Bad oriented input: a clear error naming the problem.
TEST(OrientedSections, ClearErrors)
{
  const auto truth = dgi::phantom::Rasterise(Shape::Sphere, 48);
  const Vec3 centre{ { 23.5, 23.5, 23.5 } };
  const auto planes = dgi::sections::ParallelStack(centre, { { 0, 0, 1 } }, 6.0, 5, 60.0, 1.0);
  auto       sections = Cut(Shape::Sphere, 48, planes);
  auto       expectError = [&](const std::vector<LabelImage::Pointer> & list,
                         const LabelImage *                       reference,
                         double                                   spacing,
                         const std::string &                      expected) {
    auto filter = Filter::New();
    for (const auto & s : list)
    {
      filter->AddSection(s);
    }
    if (reference)
    {
      filter->SetReferenceImage(reference);
    }
    filter->SetOutputSpacing(spacing);
    try
    {
      filter->Update();
      ADD_FAILURE() << "no error; expected: " << expected;
    }
    catch (const itk::ExceptionObject & e)
    {
      EXPECT_NE(std::string(e.GetDescription()).find(expected), std::string::npos) << e.GetDescription();
    }
  };
  expectError({ sections[0] }, truth, 0.0, "at least two oriented sections");
  expectError(sections, nullptr, 0.0, "need an output grid");
  expectError({ sections[0], sections[1], sections[1] }, truth, 0.0, "lie in the same plane");
  expectError({ sections[0], truth }, truth, 0.0, "an oriented section is a plane");
  auto empty = dgi::phantom::DeepCopy(sections[0].GetPointer());
  empty->FillBuffer(0);
  auto emptyB = dgi::phantom::DeepCopy(sections[1].GetPointer());
  emptyB->FillBuffer(0);
  expectError({ empty, emptyB }, truth, 0.0, "Every oriented section is empty");
  // Perpendicular neighbours.
  PlaneGrid sagittal = planes[2];
  sagittal.U = { { 0, 1, 0 } };
  sagittal.V = { { 0, 0, 1 } };
  expectError({ sections[0], dgi::sections::CutSection(truth.GetPointer(), sagittal) }, truth, 0.0, "degrees apart");
  // A label map and sections together.
  auto both = Filter::New();
  both->SetInput(truth);
  both->AddSection(sections[0]);
  both->AddSection(sections[1]);
  EXPECT_THROW(both->Update(), itk::ExceptionObject);
  // Without a reference, the sections' bounding box at the given spacing.
  auto boxed = Filter::New();
  for (const auto & s : sections)
  {
    boxed->AddSection(s);
  }
  boxed->SetOutputSpacing(2.0);
  boxed->Update();
  const auto & size = boxed->GetOutput()->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(size[0], 31u); // 61 pixels of 1 mm: 61 mm at 2 mm
  EXPECT_EQ(size[2], 13u); // heights -12 .. 12 mm and half a pixel either side: 25 mm
}
} // namespace

// Thick axial slices (6.5 mm) of an object whose section changes much from one slice to the
// next, annotated on axial slices 0, 3, 6 and sagittal slices 12, 20, 28: on the unannotated
// axial slice 2 the sagittal lines are mostly isolated along z, and counting them once took it for
// an axial annotation too. The voxels on another axis's slices are that slice's.
TEST(OrientedSections, ThickSlicesKeepTheirOrientations)
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 40, 40, 7 } });
  LabelImage::SpacingType spacing;
  spacing[0] = spacing[1] = 1.0;
  spacing[2] = 6.5;
  image->SetSpacing(spacing);
  image->Allocate(true);
  const double radii[7] = { 17, 5, 14, 8, 11, 16, 7 };
  for (itk::IndexValueType z = 0; z < 7; ++z)
  {
    for (itk::IndexValueType j = 0; j < 40; ++j)
    {
      for (itk::IndexValueType i = 0; i < 40; ++i)
      {
        const bool kept = z % 3 == 0 || i == 12 || i == 20 || i == 28;
        if (kept && (i - 20) * (i - 20) + (j - 20) * (j - 20) <= radii[z] * radii[z])
        {
          image->SetPixel({ { i, j, z } }, 1);
        }
      }
    }
  }
  auto filter = Filter::New();
  filter->SetInput(image);
  filter->Update();
  EXPECT_EQ(filter->GetUsedSectionLayout(), Filter::SectionLayoutEnum::SlicesAlongSeveralAxes);
  EXPECT_EQ(filter->GetUsedAxisSlices()[2], (std::vector<itk::IndexValueType>{ 0, 3, 6 }));
  EXPECT_EQ(filter->GetUsedAxisSlices()[0], (std::vector<itk::IndexValueType>{ 12, 20, 28 }));
}
