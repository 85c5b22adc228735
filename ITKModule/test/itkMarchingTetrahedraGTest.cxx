// Tests of the surfaces: regularised marching tetrahedra on a BCC lattice sampling the
// interpolated signed distance; topology, orientation, volume, triangle counts.
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include "dgiPhantoms.h"

#include "itkImageDuplicator.h"
#include "itkImageFileReader.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <iterator>
#include <string>

namespace
{
using LabelImage = dgi::phantom::LabelImage;
using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;
using SurfaceFilter = itk::DiscGuidedInterpolationSurfaceFilter<LabelImage>;

/** The surface filter on `filter`'s dense map and interpolated distance. */
SurfaceFilter::Pointer
SurfacesOf(Filter * filter)
{
  filter->KeepDistanceFunctionOn();
  auto surfaces = SurfaceFilter::New();
  surfaces->SetInput(filter->GetOutput());
  surfaces->SetDistance(filter->GetDistanceOutput());
  return surfaces;
}
using dgi::phantom::Shape;

struct Result
{
  std::vector<dgi::TriangleMesh> surfaces;
  std::vector<std::size_t>       voxels; // per used label
  double                         voxelVolume = 0.0;
};

Result
Extract(const LabelImage * truth,
        unsigned int       k,
        bool               regularise = true,
        double             spacing = 0.0,
        bool               refine = true,
        bool               shared = true)
{
  LabelImage::Pointer sparse = dgi::phantom::DeepCopy(truth);
  if (k > 1)
  {
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, k);
  }
  auto filter = Filter::New();
  filter->SetInput(sparse);
  filter->SetSliceAxis(2);
  auto surfaceFilter = SurfacesOf(filter);
  surfaceFilter->SetSurfaceSpacing(spacing);
  dgi::MarchingTetrahedraParameters p;
  p.Regularise = regularise;
  p.RefineCrossings = refine;
  surfaceFilter->SetSurfaceParameters(p);
  surfaceFilter->SetSharedSurfaces(shared);
  surfaceFilter->Update();
  Result r;
  r.surfaces = surfaceFilter->GetSurfaces();
  const auto & labels = filter->GetUsedLabels();
  const auto * out = filter->GetOutput();
  const auto & sp = out->GetSpacing();
  r.voxelVolume = sp[0] * sp[1] * sp[2];
  for (const auto l : labels)
  {
    std::size_t  n = 0;
    const auto * pixels = out->GetBufferPointer();
    for (std::size_t i = 0; i < out->GetBufferedRegion().GetNumberOfPixels(); ++i)
    {
      n += pixels[i] == l;
    }
    r.voxels.push_back(n);
  }
  return r;
}

void
ExpectClosedManifold(const dgi::TriangleMesh & mesh, long euler)
{
  const auto t = mesh.ComputeTopology(1e-10);
  EXPECT_GT(mesh.Triangles.size(), 100u);
  EXPECT_EQ(t.BadEdges, 0u) << "boundary or non-manifold edges";
  EXPECT_EQ(t.MisorientedEdges, 0u);
  EXPECT_EQ(t.DegenerateTriangles, 0u);
  EXPECT_EQ(t.EulerCharacteristic, euler);
  EXPECT_GT(mesh.Volume(), 0.0); // outward normals
}
} // namespace

TEST(Surfaces, SphereIsClosedWithVolumeWithinOnePercent)
{
  // Every slice annotated: the surface follows the sphere itself. r = 0.75 x 32 = 24 mm.
  const auto truth = dgi::phantom::Rasterise(Shape::Sphere, 64);
  const auto r = Extract(truth, 1);
  ASSERT_EQ(r.surfaces.size(), 1u);
  ExpectClosedManifold(r.surfaces[0], 2);
  const double exact = 4.0 / 3.0 * M_PI * std::pow(24.0, 3);
  EXPECT_NEAR(r.surfaces[0].Volume(), exact, 0.01 * exact);
}

TEST(Surfaces, AsAnITKMesh)
{
  const auto truth = dgi::phantom::Rasterise(Shape::Sphere, 32);
  const auto r = Extract(truth, 1);
  const auto mesh = dgi::MakeITKMesh(r.surfaces[0]);
  EXPECT_EQ(mesh->GetNumberOfPoints(), r.surfaces[0].Points.size());
  EXPECT_EQ(mesh->GetNumberOfCells(), r.surfaces[0].Triangles.size());
  itk::Mesh<double, 3>::CellAutoPointer cell;
  ASSERT_TRUE(mesh->GetCell(0, cell));
  EXPECT_EQ(cell->GetNumberOfPoints(), 3u);
}

TEST(Surfaces, TorusHasEulerCharacteristicZero)
{
  const auto truth = dgi::phantom::Rasterise(Shape::TorusLying, 96);
  const auto r = Extract(truth, 4);
  ExpectClosedManifold(r.surfaces[0], 0);
}

TEST(Surfaces, MeshAndVoxelVolumesAgreeOnSmoothPhantoms)
{
  for (Shape shape : { Shape::Sphere, Shape::Ellipsoid, Shape::TorusStanding })
  {
    const auto   truth = dgi::phantom::Rasterise(shape, 96);
    const auto   r = Extract(truth, 6);
    const double voxel = static_cast<double>(r.voxels[0]) * r.voxelVolume;
    EXPECT_NEAR(r.surfaces[0].Volume(), voxel, 0.02 * voxel) << static_cast<int>(shape);
    ExpectClosedManifold(r.surfaces[0], shape == Shape::TorusStanding ? 0 : 2);
  }
}

TEST(Surfaces, RefinedCrossingsBringTheMeshVolumeNearerTheVoxels)
{
  // The crossings' regula falsi step (MarchingTetrahedraParameters::RefineCrossings) against
  // the linear crossings: the same topology, a volume nearer the dense map's on a smooth
  // phantom and on the real atlas (MRIcrop, every 4th slice; measured 2.9% -> 2.3% below).
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/MRIcrop-seg.nii.gz");
  reader->Update();
  const auto ellipsoid = dgi::phantom::Rasterise(Shape::Ellipsoid, 96);
  for (const LabelImage * truth : { static_cast<const LabelImage *>(ellipsoid.GetPointer()),
                                    static_cast<const LabelImage *>(reader->GetOutput()) })
  {
    const auto refined = Extract(truth, truth == ellipsoid.GetPointer() ? 6 : 4);
    const auto linear = Extract(truth, truth == ellipsoid.GetPointer() ? 6 : 4, true, 0.0, false);
    ASSERT_EQ(refined.surfaces.size(), linear.surfaces.size());
    double voxels = 0.0, a = 0.0, b = 0.0;
    for (std::size_t l = 0; l < refined.surfaces.size(); ++l)
    {
      const auto ta = refined.surfaces[l].ComputeTopology(1e-10);
      const auto tb = linear.surfaces[l].ComputeTopology(1e-10);
      EXPECT_EQ(ta.BadEdges, 0u);
      EXPECT_EQ(ta.MisorientedEdges, 0u);
      EXPECT_EQ(ta.EulerCharacteristic, tb.EulerCharacteristic) << "label index " << l;
      voxels += static_cast<double>(refined.voxels[l]) * refined.voxelVolume;
      a += refined.surfaces[l].Volume();
      b += linear.surfaces[l].Volume();
    }
    std::cout << "voxels " << voxels << " mm3, refined mesh " << a << ", linear " << b << std::endl;
    EXPECT_LT(std::abs(a - voxels), std::abs(b - voxels));
  }
}

TEST(Surfaces, RegularisationHalvesTrianglesAndImprovesAngles)
{
  const auto   truth = dgi::phantom::Rasterise(Shape::YBranch, 96);
  const auto   regular = Extract(truth, 6, true);
  const auto   plain = Extract(truth, 6, false);
  const auto & a = regular.surfaces[0];
  const auto & b = plain.surfaces[0];
  ExpectClosedManifold(a, 2);
  EXPECT_EQ(b.ComputeTopology(0.0).BadEdges, 0u); // plain marching tetrahedra is closed too
  EXPECT_LE(static_cast<double>(a.Triangles.size()), 0.5 * static_cast<double>(b.Triangles.size()));
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  auto fraction = [](const std::vector<double> & v, double below) {
    return static_cast<double>(std::count_if(v.begin(), v.end(), [below](double x) { return x < below; })) / v.size();
  };
  EXPECT_GT(median(a.MinimumAngles()), median(b.MinimumAngles()));
  EXPECT_LT(fraction(a.MinimumAngles(), 10.0), fraction(b.MinimumAngles(), 10.0));
  EXPECT_NEAR(a.Volume(), b.Volume(), 0.01 * b.Volume());
}

TEST(Surfaces, OneClosedSurfacePerLabelAndCoarseLattice)
{
  const auto truth = dgi::phantom::Rasterise(Shape::TwoBodiesTwoLabels, 64);
  const auto r = Extract(truth, 4, true, 2.0);
  ASSERT_EQ(r.surfaces.size(), 2u);
  for (std::size_t l = 0; l < 2; ++l)
  {
    ExpectClosedManifold(r.surfaces[l], 2);
    const double voxel = static_cast<double>(r.voxels[l]) * r.voxelVolume;
    EXPECT_NEAR(r.surfaces[l].Volume(), voxel, 0.06 * voxel) << l; // 2 mm lattice on 1 mm voxels
  }
}

/** The sum of the labels' mesh volumes against the volume of their union's mesh (the map with
 * every label set to 1, run the same way), after checking each label's mesh is closed,
 * manifold and consistently oriented; relative difference. */
double
LabelsAgainstUnion(const LabelImage * truth, unsigned int k, bool shared, const std::string & name)
{
  const auto r = Extract(truth, k, true, 0.0, true, shared);
  double     sum = 0.0;
  for (std::size_t l = 0; l < r.surfaces.size(); ++l)
  {
    SCOPED_TRACE(name + " label " + std::to_string(l + 1));
    const auto t = r.surfaces[l].ComputeTopology(1e-10);
    EXPECT_EQ(t.BadEdges, 0u) << "boundary or non-manifold edges";
    EXPECT_EQ(t.MisorientedEdges, 0u);
    EXPECT_EQ(t.DegenerateTriangles, 0u);
    sum += r.surfaces[l].Volume();
  }
  const auto   u = Extract(dgi::phantom::UnionOfLabels(truth), k);
  const double whole = u.surfaces.at(0).Volume();
  std::cout << name << (shared ? ", shared surfaces" : ", surfaces label by label") << ": labels' meshes " << sum
            << " mm3, their union's mesh " << whole << " mm3 (" << 100.0 * (sum - whole) / whole << "%)" << std::endl;
  return (sum - whole) / whole;
}

// Labels that tile a body, as in an atlas: the labels' meshes should fill the body's mesh, with
// neither gaps nor overlaps between neighbours. Made together (SharedSurfaces, the default), two
// labels' meshes share the triangles of their interface, and the meshes of the labels and of
// their union have the same crossings with the outside: measured -0.03% on the tiled ball,
// -0.19% on the atlas block. Made label by label, each label's surface is the zero level of its
// margin over the other labels: where two labels meet the outside each cuts its own corner,
// which leaves a thin gap along those lines (doc/methods.md, "Where labels meet"): -0.19% and
// -1.45%, and the atlas misses the 0.5% that the shared surfaces hold.
TEST(Surfaces, TilingLabelsMeshesFillTheirUnionsMesh)
{
  const auto ball = dgi::phantom::Rasterise(Shape::TiledBall, 64);
  EXPECT_LT(std::abs(LabelsAgainstUnion(ball, 4, true, "tiled ball")), 0.005);
  EXPECT_LT(std::abs(LabelsAgainstUnion(ball, 4, false, "tiled ball")), 0.005);
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(std::string(DGI_TEST_DATA_DIR) + "/jhu189_crop40.nii.gz");
  reader->Update();
  const LabelImage * atlas = reader->GetOutput();
  EXPECT_LT(std::abs(LabelsAgainstUnion(atlas, 4, true, "atlas block")), 0.005);
  EXPECT_GT(std::abs(LabelsAgainstUnion(atlas, 4, false, "atlas block")), 0.005); // what the shared surfaces fix
}

// Made together, the meshes of two touching labels have the same triangles where they meet, in
// opposite orientations.
TEST(Surfaces, SharedSurfacesMeetOnTheSameTriangles)
{
  const auto truth = dgi::phantom::Rasterise(Shape::TwoBodiesTwoLabels, 48);
  const auto r = Extract(truth, 4);
  ASSERT_EQ(r.surfaces.size(), 2u);
  using Key = std::array<std::array<double, 3>, 3>;
  auto keys = [](const dgi::TriangleMesh & mesh, bool turn) {
    std::vector<Key> out;
    for (auto t : mesh.Triangles)
    {
      if (turn)
      {
        std::swap(t[1], t[2]);
      }
      // Rotated to start at the smallest point, so that equal triangles compare equal.
      Key k{ { mesh.Points[t[0]], mesh.Points[t[1]], mesh.Points[t[2]] } };
      std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
      out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto       a = keys(r.surfaces[0], false), b = keys(r.surfaces[1], true);
  std::vector<Key> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  std::cout << "two touching bodies: " << a.size() << " and " << b.size() << " triangles, " << common.size()
            << " shared" << std::endl;
  EXPECT_GT(common.size(), 200u);
  for (std::size_t l = 0; l < 2; ++l)
  {
    ExpectClosedManifold(r.surfaces[l], 2);
  }
}

TEST(Surfaces, ObjectTouchingTheImageBorderStillCloses)
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 20, 20, 9 } });
  image->Allocate(true);
  for (itk::IndexValueType z : { 0, 8 })
  {
    for (itk::IndexValueType j = 0; j < 20; ++j)
    {
      for (itk::IndexValueType i = 0; i < 12; ++i)
      {
        image->SetPixel({ { i, j, z } }, 1);
      }
    }
  }
  const auto r = Extract(image, 1);
  ExpectClosedManifold(r.surfaces[0], 2);
  const double voxel = static_cast<double>(r.voxels[0]) * r.voxelVolume;
  EXPECT_NEAR(r.surfaces[0].Volume(), voxel, 0.05 * voxel);
  // Two labels side by side in the slab (columns 0-5 and 6-11), their surfaces made together
  // and each on its own lattice: each fills its columns out to the grid's faces.
  for (itk::IndexValueType z : { 0, 8 })
  {
    for (itk::IndexValueType j = 0; j < 20; ++j)
    {
      for (itk::IndexValueType i = 6; i < 12; ++i)
      {
        image->SetPixel({ { i, j, z } }, 2);
      }
    }
  }
  for (const bool shared : { true, false })
  {
    SCOPED_TRACE(shared ? "shared" : "label by label");
    const auto two = Extract(image, 1, true, 0.0, true, shared);
    ASSERT_EQ(two.surfaces.size(), 2u);
    for (std::size_t l = 0; l < 2; ++l)
    {
      ExpectClosedManifold(two.surfaces[l], 2);
      const double v = static_cast<double>(two.voxels[l]) * two.voxelVolume;
      EXPECT_NEAR(two.surfaces[l].Volume(), v, 0.06 * v) << "label " << l + 1;
    }
  }
}

TEST(Surfaces, DeterministicAcrossThreadsWithTheDefaultMethod)
{
  const auto truth = dgi::phantom::Rasterise(Shape::TwoBodiesTwoLabels, 48);
  auto       sparse = dgi::phantom::DeepCopy(truth.GetPointer());
  dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 4);
  std::vector<dgi::TriangleMesh> meshes[2];
  LabelImage::Pointer            images[2];
  for (int run = 0; run < 2; ++run)
  {
    auto filter = Filter::New(); // default method: disc-aligned
    filter->SetInput(sparse);
    filter->SetNumberOfWorkUnits(run == 0 ? 1 : 5);
    auto surfaceFilter = SurfacesOf(filter);
    surfaceFilter->SetNumberOfWorkUnits(run == 0 ? 1 : 5);
    surfaceFilter->Update();
    meshes[run] = surfaceFilter->GetSurfaces();
    images[run] = filter->GetOutput();
  }
  const std::size_t n = images[0]->GetBufferedRegion().GetNumberOfPixels();
  EXPECT_TRUE(
    std::equal(images[0]->GetBufferPointer(), images[0]->GetBufferPointer() + n, images[1]->GetBufferPointer()));
  ASSERT_EQ(meshes[0].size(), meshes[1].size());
  for (std::size_t l = 0; l < meshes[0].size(); ++l)
  {
    EXPECT_EQ(meshes[0][l].Points, meshes[1][l].Points);
    EXPECT_EQ(meshes[0][l].Triangles, meshes[1][l].Triangles);
  }
}

// The lattice is evaluated only near the label map's boundaries (SparseSurfaceSampling, on by
// default): the meshes must be exactly those of sampling every lattice point, with far fewer
// evaluations, for one and two labels, thin shells, a coarser lattice and fewer slices, objects
// cut by the grid's faces (`cut`: the first 12 columns and 10 slices of the phantom left out),
// and the tiled labels of a ball.
TEST(Surfaces, SparseSamplingGivesTheMeshesOfSamplingEverywhere)
{
  struct Case
  {
    Shape        shape;
    unsigned int size, every;
    double       spacing;
    bool         cut;
    double       band; // the largest share of the (cropped) lattice evaluated
  };
  // The band grows from the blocks on the boundary: 11-27% of the lattice is evaluated (38% on
  // the cut tiled ball); a fixed band of the blocks next to the boundary and a ring around them
  // evaluated 30-71% (the first seven cases).
  const Case cases[] = { { Shape::Sphere, 56, 6, 0.0, false, 0.3 },
                         { Shape::TorusStanding, 56, 4, 0.0, false, 0.3 },
                         { Shape::TwoBodiesTwoLabels, 48, 4, 0.0, false, 0.3 },
                         { Shape::ThinShell, 56, 4, 0.0, false, 0.3 },
                         { Shape::YBranch, 56, 8, 0.0, false, 0.3 },
                         { Shape::Sphere, 56, 6, 2.5, false, 0.3 },
                         { Shape::TwoLeaningTubes, 48, 8, 0.7, false, 0.3 },
                         { Shape::Sphere, 56, 5, 0.0, true, 0.3 },
                         { Shape::TiledBall, 48, 4, 0.0, false, 0.35 },
                         { Shape::TiledBall, 48, 4, 0.0, true, 0.45 } };
  for (const auto & c : cases)
  {
    auto truth = dgi::phantom::Rasterise(c.shape, c.size);
    if (c.cut)
    {
      // The phantom from column 12 and slice 10 on: the object meets the grid's faces x = 0 and
      // z = 0, and the first slice (kept) holds it.
      auto                 cut = LabelImage::New();
      LabelImage::SizeType size = truth->GetLargestPossibleRegion().GetSize();
      size[0] -= 12;
      size[2] -= 10;
      cut->SetRegions(size);
      cut->Allocate();
      for (itk::ImageRegionIteratorWithIndex<LabelImage> it(cut, cut->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
      {
        auto from = it.GetIndex();
        from[0] += 12;
        from[2] += 10;
        it.Set(truth->GetPixel(from));
      }
      truth = cut;
    }
    auto sparse = dgi::phantom::DeepCopy(truth.GetPointer());
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, c.every);
    std::vector<dgi::TriangleMesh> meshes[2];
    itk::SizeValueType             evaluated[2], points[2];
    for (int run = 0; run < 2; ++run)
    {
      auto filter = Filter::New();
      filter->SetInput(sparse);
      filter->SetSliceAxis(2);
      auto surfaceFilter = SurfacesOf(filter);
      surfaceFilter->SetSurfaceSpacing(c.spacing);
      surfaceFilter->SetSparseSurfaceSampling(run == 0);
      surfaceFilter->Update();
      meshes[run] = surfaceFilter->GetSurfaces();
      evaluated[run] = surfaceFilter->GetSurfaceEvaluatedPoints();
      points[run] = surfaceFilter->GetSurfaceLatticePoints();
    }
    SCOPED_TRACE("shape " + std::to_string(static_cast<int>(c.shape)) + " every " + std::to_string(c.every) +
                 ", lattice " + std::to_string(c.spacing) + (c.cut ? ", cut" : ""));
    // The sparse sampling's lattice is the part of the whole lattice around the evaluated blocks.
    EXPECT_LE(points[0], points[1]);
    EXPECT_EQ(evaluated[1], points[1]) << "sampling everywhere evaluates every point";
    // Blocks grow with the lattice cell (at least one cell and a voxel): on a 56-voxel grid a
    // 2.5 mm lattice's band covers most of the box.
    EXPECT_LT(evaluated[0], c.spacing > 1.0 ? points[1] : points[1] * 3 / 4) << "the sparse sampling skips far points";
    EXPECT_LT(static_cast<double>(evaluated[0]), c.band * static_cast<double>(points[0]))
      << "the band evaluated " << evaluated[0] << " of " << points[0] << " points";
    ASSERT_EQ(meshes[0].size(), meshes[1].size());
    for (std::size_t l = 0; l < meshes[0].size(); ++l)
    {
      EXPECT_GT(meshes[0][l].Triangles.size(), 100u);
      EXPECT_EQ(meshes[0][l].Points, meshes[1][l].Points);
      EXPECT_EQ(meshes[0][l].Triangles, meshes[1][l].Triangles);
    }
  }
}

// Real label maps (test/data: the MRIcrop atlas, 8 labels; the thin skull of headsq): every
// label's surface closed, manifold, consistently oriented, without degenerate triangles, its
// volume near the dense map's voxel volume, and the whole map's meshes near its voxels.
//
// The mesh is the zero level of the continuous interpolation, whose sections are the
// bilinear zero contours of the pixel outlines: they cut the outlines' staircase corners, so a
// label a few voxels thick has less volume than its voxels even on a fine lattice (MRIcrop
// label 2 at k=4, alone: 3.0% less at a 0.25 mm lattice, 4.7% at 1 mm). The per-label
// tolerance of MRIcrop was 5% until voxels exactly on the zero level counted inside (label 2:
// 2429 -> 2472 voxels, mesh 2348 mm3 with the refined crossings, 5.0% less): now 6%, with the
// whole map's 3% beside it (measured 2.3%).
TEST(Surfaces, RealMapsGiveClosedManifoldMeshes)
{
  struct Case
  {
    const char * file;
    unsigned int every;
    double       volumeTolerance; // relative, mesh against voxels, labels of 2000 voxels or more
    double       totalTolerance;  // relative, all labels' meshes against all their voxels
  };
  for (const Case & c :
       { Case{ "MRIcrop-seg.nii.gz", 4, 0.06, 0.03 }, Case{ "headsq_bone_thr1250_lcc.nii.gz", 6, 0.05, 0.03 } })
  {
    SCOPED_TRACE(c.file);
    auto reader = itk::ImageFileReader<LabelImage>::New();
    reader->SetFileName(std::string(DGI_TEST_DATA_DIR) + "/" + c.file);
    reader->Update();
    LabelImage::Pointer sparse = dgi::phantom::DeepCopy(reader->GetOutput());
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, c.every);
    auto filter = Filter::New();
    filter->SetInput(sparse);
    filter->SetSliceAxis(2);
    auto surfaceFilter = SurfacesOf(filter);
    surfaceFilter->Update();
    const auto & labels = filter->GetUsedLabels();
    const auto & surfaces = surfaceFilter->GetSurfaces();
    ASSERT_EQ(surfaces.size(), labels.size());
    const auto * out = filter->GetOutput();
    const auto & sp = out->GetSpacing();
    double       meshTotal = 0.0, voxelTotal = 0.0;
    for (std::size_t l = 0; l < labels.size(); ++l)
    {
      SCOPED_TRACE("label " + std::to_string(static_cast<int>(labels[l])));
      const auto & mesh = surfaces[l];
      const auto   t = mesh.ComputeTopology(1e-10);
      EXPECT_GT(mesh.Triangles.size(), 20u);
      EXPECT_EQ(t.BadEdges, 0u) << "boundary or non-manifold edges";
      EXPECT_EQ(t.MisorientedEdges, 0u);
      EXPECT_EQ(t.DegenerateTriangles, 0u);
      EXPECT_GT(mesh.Volume(), 0.0);
      const auto n = out->GetBufferedRegion().GetNumberOfPixels();
      const auto voxels =
        static_cast<double>(std::count(out->GetBufferPointer(), out->GetBufferPointer() + n, labels[l]));
      const double voxelVolume = voxels * sp[0] * sp[1] * sp[2];
      std::cout << c.file << " label " << static_cast<int>(labels[l]) << ": " << mesh.Triangles.size()
                << " triangles, Euler " << t.EulerCharacteristic << ", mesh " << mesh.Volume() << " mm3, voxels "
                << voxelVolume << " mm3" << std::endl;
      if (voxels >= 2000)
      {
        EXPECT_NEAR(mesh.Volume(), voxelVolume, c.volumeTolerance * voxelVolume);
      }
      meshTotal += mesh.Volume();
      voxelTotal += voxelVolume;
    }
    EXPECT_NEAR(meshTotal, voxelTotal, c.totalTolerance * voxelTotal);
  }
}

// The surface filter samples the distance the interpolation kept: without KeepDistanceFunction
// there is none, and the surface filter says how to get it instead of giving no surfaces.
TEST(Surfaces, SurfaceFilterNeedsTheKeptDistance)
{
  const auto truth = dgi::phantom::Rasterise(Shape::Sphere, 32);
  auto       sparse = dgi::phantom::DeepCopy(truth.GetPointer());
  dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 4);
  auto filter = Filter::New();
  filter->SetInput(sparse);
  auto surfaces = SurfaceFilter::New();
  surfaces->SetInput(filter->GetOutput());
  surfaces->SetDistance(filter->GetDistanceOutput());
  try
  {
    surfaces->Update();
    FAIL() << "the surface filter ran on an empty distance";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("KeepDistanceFunction"), std::string::npos) << e.GetDescription();
  }
  EXPECT_TRUE(filter->GetDistanceOutput()->IsEmpty());
  // With it, one closed mesh, and the distance is freed again by a run without it.
  filter->KeepDistanceFunctionOn();
  surfaces->Update();
  ASSERT_EQ(surfaces->GetSurfaces().size(), 1u);
  EXPECT_EQ(surfaces->GetSurfaces()[0].ComputeTopology().BadEdges, 0u);
  EXPECT_FALSE(filter->GetDistanceOutput()->IsEmpty());
  filter->KeepDistanceFunctionOff();
  filter->Update();
  EXPECT_TRUE(filter->GetDistanceOutput()->IsEmpty());
}

// Per-label slices (labels interpolated apart, SequenceCombination::LabelGroups): each label's
// surface is closed, and its volume is its voxels'. Labels 1 and 3 share their slices (one
// sequence of two labels), label 2 has its own: each sequence indexes its own labels, and the
// lattice box of label 3 comes from the first sequence's second label (it once read past that
// sequence's labels).
TEST(Surfaces, LabelsInterpolatedApartHaveClosedSurfaces)
{
  auto image = LabelImage::New();
  image->SetRegions(LabelImage::SizeType{ { 48, 48, 33 } });
  image->Allocate(true);
  auto disc = [&](itk::IndexValueType z, double ci, double cj, double r, LabelImage::PixelType v) {
    for (itk::IndexValueType j = 0; j < 48; ++j)
    {
      for (itk::IndexValueType i = 0; i < 48; ++i)
      {
        if ((i - ci) * (i - ci) + (j - cj) * (j - cj) <= r * r)
        {
          image->SetPixel({ { i, j, z } }, v);
        }
      }
    }
  };
  for (itk::IndexValueType z : { 4, 16, 28 })
  {
    disc(z, 14, 14, 8, 1);
    disc(z, 36, 10, 5, 3);
  }
  for (itk::IndexValueType z : { 10, 22 })
  {
    disc(z, 34, 32, 7, 2);
  }
  auto filter = Filter::New();
  filter->SetInput(image);
  auto surfaceFilter = SurfacesOf(filter);
  surfaceFilter->Update();
  EXPECT_EQ(filter->GetUsedLabelSlices(), Filter::LabelSlicesEnum::PerLabel);
  const auto & surfaces = surfaceFilter->GetSurfaces();
  ASSERT_EQ(surfaces.size(), 3u);
  const auto * out = filter->GetOutput();
  for (std::size_t l = 0; l < 3; ++l)
  {
    ExpectClosedManifold(surfaces[l], 2);
    std::size_t n = 0;
    for (std::size_t i = 0; i < out->GetBufferedRegion().GetNumberOfPixels(); ++i)
    {
      n += out->GetBufferPointer()[i] == static_cast<LabelImage::PixelType>(l + 1);
    }
    EXPECT_NEAR(surfaces[l].Volume(), static_cast<double>(n), 0.08 * static_cast<double>(n)) << l;
  }
}

// The surface filter reports progress in small steps through every phase of a label (the
// lattice sampling, the crossings, the triangles and the regularisation), and an abort asked
// for at any of them stops it there, so that a user's cancel (Ctrl-C, Slicer's Cancel) does not
// wait for a whole mesh.
TEST(Surfaces, ProgressInSmallStepsAndAbortAnywhere)
{
  const auto truth = dgi::phantom::Rasterise(Shape::Sphere, 64);
  auto       sparse = dgi::phantom::DeepCopy(truth.GetPointer());
  dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 4);
  auto filter = Filter::New();
  filter->SetInput(sparse);
  auto surfaces = SurfacesOf(filter);
  filter->Update();
  std::vector<float> values;
  auto               observer = itk::CStyleCommand::New();
  observer->SetClientData(&values);
  observer->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
    static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress());
  });
  surfaces->AddObserver(itk::ProgressEvent(), observer);
  surfaces->Update();
  ASSERT_EQ(surfaces->GetSurfaces().size(), 1u);
  const std::size_t triangles = surfaces->GetSurfaces()[0].Triangles.size();
  EXPECT_TRUE(std::is_sorted(values.begin(), values.end()));
  // No step of more than a tenth of the run: sampling (0 to 0.6) and the mesh (0.6 to 1)
  // each report at least 16 times.
  std::vector<float> steps = { 0.0f };
  steps.insert(steps.end(), values.begin(), values.end());
  for (std::size_t i = 1; i < steps.size(); ++i)
  {
    EXPECT_LE(steps[i] - steps[i - 1], 0.1f) << "from " << steps[i - 1] << " to " << steps[i];
  }
  EXPECT_GE(std::count_if(values.begin(), values.end(), [](float v) { return v > 0.0f && v <= 0.6f; }), 16);
  EXPECT_GE(std::count_if(values.begin(), values.end(), [](float v) { return v > 0.6f && v <= 1.0f; }), 16);
  // An abort asked for at a progress event in each phase stops the filter at that event.
  for (const float at : { 0.3f, 0.65f, 0.8f, 0.95f })
  {
    auto  aborting = SurfacesOf(filter);
    auto  abort = itk::CStyleCommand::New();
    float limit = at;
    abort->SetClientData(&limit);
    abort->SetCallback([](itk::Object * caller, const itk::EventObject &, void * data) {
      auto * p = static_cast<itk::ProcessObject *>(caller);
      if (p->GetProgress() >= *static_cast<float *>(data))
      {
        p->AbortGenerateDataOn();
      }
    });
    aborting->AddObserver(itk::ProgressEvent(), abort);
    EXPECT_THROW(aborting->Update(), itk::ProcessAborted) << "abort at " << at;
    EXPECT_LT(aborting->GetProgress(), at + 0.1f) << "abort at " << at;
  }
  EXPECT_GT(triangles, 1000u);
}

// A cluster (the crossings of one lattice point) can hold more than 64 crossings where many
// interfaces meet: face and inner points join the edge crossings. The regulariser's tables over a
// cluster then take several words. A UV sphere whose north cap (101 vertices) and whose other
// vertices form two such clusters must merge into a closed manifold sphere (of a few vertices: the
// guard bounds each collapse's turn, not the drift of many), the same with and without threads.
TEST(Regulariser, ClustersOfMoreThan64CrossingsMergeIntoAClosedSurface)
{
  const std::size_t rings = 19, segments = 20; // rings of latitude between the poles
  auto              sphere = [&] {
    dgi::TriangleMesh mesh;
    mesh.Points.push_back({ 0.0, 0.0, 10.0 });
    for (std::size_t r = 1; r <= rings; ++r)
    {
      const double theta = M_PI * static_cast<double>(r) / static_cast<double>(rings + 1);
      for (std::size_t s = 0; s < segments; ++s)
      {
        const double phi = 2.0 * M_PI * static_cast<double>(s) / static_cast<double>(segments);
        mesh.Points.push_back(
          { 10.0 * std::sin(theta) * std::cos(phi), 10.0 * std::sin(theta) * std::sin(phi), 10.0 * std::cos(theta) });
      }
    }
    mesh.Points.push_back({ 0.0, 0.0, -10.0 });
    const auto at = [&](std::size_t r, std::size_t s) {
      return static_cast<std::uint32_t>(1 + (r - 1) * segments + s % segments);
    };
    const auto south = static_cast<std::uint32_t>(mesh.Points.size() - 1);
    for (std::size_t s = 0; s < segments; ++s)
    {
      mesh.Triangles.push_back({ 0, at(1, s), at(1, s + 1) });
      for (std::size_t r = 1; r < rings; ++r)
      {
        mesh.Triangles.push_back({ at(r, s), at(r + 1, s), at(r + 1, s + 1) });
        mesh.Triangles.push_back({ at(r, s), at(r + 1, s + 1), at(r, s + 1) });
      }
      mesh.Triangles.push_back({ at(rings, s), south, at(rings, s + 1) });
    }
    return mesh;
  };
  const dgi::TriangleMesh before = sphere();
  ASSERT_GT(before.Volume(), 0.0);
  ExpectClosedManifold(before, 2);
  dgi::BCCLattice lattice;
  lattice.Size = { 4, 4, 4 };
  std::vector<std::uint32_t> owner(before.Points.size(), lattice.CornerId(2, 2, 2));
  std::fill(owner.begin(), owner.begin() + 1 + 5 * segments, lattice.CornerId(1, 1, 1));
  std::vector<dgi::TriangleMesh> results;
  for (const bool threads : { false, true })
  {
    dgi::TriangleMesh mesh = before;
    auto              threader = itk::MultiThreaderBase::New();
    threader->SetMaximumNumberOfThreads(2);
    dgi::marching_detail::Regulariser(mesh, owner, lattice, 30.0, 1e-9, threads ? threader.GetPointer() : nullptr)
      .Run();
    const auto t = mesh.ComputeTopology(1e-10);
    EXPECT_EQ(t.BadEdges, 0u) << "boundary or non-manifold edges";
    EXPECT_EQ(t.MisorientedEdges, 0u);
    EXPECT_EQ(t.DegenerateTriangles, 0u);
    EXPECT_EQ(t.EulerCharacteristic, 2);
    EXPECT_GT(mesh.Volume(), 0.0);
    EXPECT_GE(mesh.Points.size(), 4u);
    EXPECT_LT(mesh.Points.size(), before.Points.size() / 4) << "the clusters merged too little";
    std::cout << "vertices " << before.Points.size() << " -> " << mesh.Points.size() << "\n";
    results.push_back(mesh);
  }
  EXPECT_EQ(results[0].Points, results[1].Points);
  EXPECT_EQ(results[0].Triangles, results[1].Triangles);
}
