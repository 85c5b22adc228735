// Determinism: the dense map, the surfaces (vertices and triangles) and the report's volumes are
// bit-identical for 1, 2 and 8 threads (the filter's work units and ITK's global thread count)
// and across repeated runs, for every method, on two phantoms and on oriented sections (a fan);
// and the command line's files are byte-identical with --threads 1 and --threads 8.
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include "dgiPhantoms.h"
#include "dgiSections.h"
#include "dgiTestFiles.h"

#include "itkImageFileWriter.h"
#include "itkMultiThreaderBase.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
using LabelImage = dgi::phantom::LabelImage;
using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;
using SurfaceFilter = itk::DiscGuidedInterpolationSurfaceFilter<LabelImage>;
using dgi::phantom::Shape;
constexpr double Pi = 3.14159265358979323846;

/** Everything a run produces, as bytes: the dense map, each surface's points and triangles. */
std::string
Fingerprint(const Filter * filter, const SurfaceFilter * surfaces)
{
  const auto *      out = filter->GetOutput();
  const std::size_t n = out->GetLargestPossibleRegion().GetNumberOfPixels();
  std::string       bytes(reinterpret_cast<const char *>(out->GetBufferPointer()), n);
  for (const auto & mesh : surfaces->GetSurfaces())
  {
    bytes.append(reinterpret_cast<const char *>(mesh.Points.data()), mesh.Points.size() * sizeof(mesh.Points[0]));
    bytes.append(reinterpret_cast<const char *>(mesh.Triangles.data()),
                 mesh.Triangles.size() * sizeof(mesh.Triangles[0]));
    const double volume = mesh.Volume();
    bytes.append(reinterpret_cast<const char *>(&volume), sizeof(volume));
  }
  return bytes;
}

/** Runs the filter on `threads` work units and global threads; returns its fingerprint. */
std::string
RunWithThreads(const std::function<void(Filter *)> & setInputs, Filter::MethodEnum method, unsigned int threads)
{
  const auto global = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  auto filter = Filter::New();
  setInputs(filter);
  filter->SetMethod(method);
  filter->SetNumberOfWorkUnits(threads);
  filter->KeepDistanceFunctionOn();
  auto surfaces = SurfaceFilter::New();
  surfaces->SetInput(filter->GetOutput());
  surfaces->SetDistance(filter->GetDistanceOutput());
  surfaces->SetNumberOfWorkUnits(threads);
  surfaces->Update();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(global);
  EXPECT_FALSE(surfaces->GetSurfaces().empty());
  EXPECT_FALSE(surfaces->GetSurfaces()[0].Triangles.empty());
  return Fingerprint(filter, surfaces);
}

void
ExpectDeterministic(const std::function<void(Filter *)> & setInputs)
{
  for (const auto method : { Filter::MethodEnum::ShapeBased,
                             Filter::MethodEnum::CentroidGuided,
                             Filter::MethodEnum::DiscGuided1999,
                             Filter::MethodEnum::DiscGuided,
                             Filter::MethodEnum::DiscGuidedAligned })
  {
    const std::string one = RunWithThreads(setInputs, method, 1);
    EXPECT_EQ(RunWithThreads(setInputs, method, 2), one) << method << ": 2 threads differ";
    EXPECT_EQ(RunWithThreads(setInputs, method, 8), one) << method << ": 8 threads differ";
    EXPECT_EQ(RunWithThreads(setInputs, method, 8), one) << method << ": a repeated run differs";
  }
}

LabelImage::Pointer
Sparse(Shape shape, unsigned int n, unsigned int every)
{
  auto image = dgi::phantom::Rasterise(shape, n);
  dgi::phantom::KeepEveryKthSlice(image.GetPointer(), 2, every);
  return image;
}

TEST(Determinism, YBranchEveryMethodAndThreadCount)
{
  const auto sparse = Sparse(Shape::YBranch, 40, 5);
  ExpectDeterministic([&](Filter * f) { f->SetInput(sparse); });
}

TEST(Determinism, TwoLabelsEveryMethodAndThreadCount)
{
  const auto sparse = Sparse(Shape::TwoBodiesTwoLabels, 40, 4);
  ExpectDeterministic([&](Filter * f) { f->SetInput(sparse); });
}

TEST(Determinism, FanOfOrientedSectionsEveryMethodAndThreadCount)
{
  const auto                       planes = dgi::sections::Fan({ { -14.0, 20.0, 20.0 } },
                                         { { 0, 1, 0 } },
                                         { { 1, 0, 0 } },
                                         -18.0 * Pi / 180.0,
                                         18.0 * Pi / 180.0,
                                         6,
                                         22.0,
                                         16.0,
                                         60.0,
                                         1.0);
  std::vector<LabelImage::Pointer> sections;
  for (const auto & p : planes)
  {
    sections.push_back(dgi::sections::CutPhantom(Shape::TorusStanding, 40, 1.0, p));
  }
  const auto reference = dgi::phantom::Rasterise(Shape::Sphere, 40);
  ExpectDeterministic([&](Filter * f) {
    for (const auto & s : sections)
    {
      f->AddSection(s);
    }
    f->SetReferenceImage(reference);
  });
}

TEST(Determinism, CommandLineFilesAreByteIdenticalForOneAndEightThreads)
{
  const fs::path dir = fs::temp_directory_path() / ("dgi-determinism-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto writer = itk::ImageFileWriter<LabelImage>::New();
  writer->SetFileName((dir / "s.nrrd").string());
  writer->SetInput(Sparse(Shape::TwoBodiesTwoLabels, 48, 4));
  writer->Update();
  for (const char * threads : { "1", "8" })
  {
    const std::string t = threads;
    const std::string command = "cd '" + dir.string() + "' && '" + DGI_CLI + "' s.nrrd d" + t + ".nrrd --threads " + t +
                                " --surface m" + t + ".vtk --report r" + t + ".json";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  EXPECT_EQ(dgi::test::ReadFile(dir / "d1.nrrd"), dgi::test::ReadFile(dir / "d8.nrrd"));
  const std::string a = dgi::test::ReadFile(dir / "m1.vtk");
  EXPECT_GT(a.size(), 2000u);
  EXPECT_EQ(a, dgi::test::ReadFile(dir / "m8.vtk"));
  auto r1 = nlohmann::json::parse(dgi::test::ReadFile(dir / "r1.json"));
  auto r8 = nlohmann::json::parse(dgi::test::ReadFile(dir / "r8.json"));
  ASSERT_EQ(r1["labels"].size(), 2u);
  for (auto * r : { &r1, &r8 })
  {
    for (auto & entry : (*r)["labels"])
    {
      entry.erase("surface"); // the file names differ
    }
  }
  EXPECT_EQ(r1["labels"], r8["labels"]); // voxel and mesh volumes, triangles, vertices, topology
  EXPECT_EQ(r1["maximal_discs_per_section"], r8["maximal_discs_per_section"]);
  fs::remove_all(dir);
}
} // namespace
