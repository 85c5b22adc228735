// End-to-end tests of the DiscGuidedInterpolation command line: formats, pixel types,
// geometry, options, and bad input (one line on stderr, exit 1, no output file).
#include "dgiEvaluation.h"
#include "dgiPhantoms.h"
#include "dgiSections.h"
#include "dgiTestFiles.h"

#include "itkCastImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionIterator.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
using LabelImage = dgi::phantom::LabelImage;

struct Result
{
  int         status;
  std::string err;
};

class CommandLine : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir = fs::temp_directory_path() / ("dgi-cli-" + std::to_string(getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void
  TearDown() override
  {
    fs::remove_all(dir);
  }

  // Runs the command line in the test's folder; `environment`: "NAME=value ..." for its run.
  Result
  Run(const std::string & args, const std::string & environment = "") const
  {
    const std::string errFile = (dir / "stderr.txt").string();
    const std::string command = std::string("cd '") + dir.string() + "' && " +
                                (environment.empty() ? "" : "env " + environment + " ") + "'" + DGI_CLI + "' " + args +
                                " 2> '" + errFile + "' > /dev/null";
    const int         raw = std::system(command.c_str());
    Result            r{ WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, "" };
    std::ifstream     in(errFile);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    fs::remove(errFile);
    return r;
  }

  std::set<std::string>
  Files() const
  {
    std::set<std::string> names;
    for (const auto & e : fs::directory_iterator(dir))
    {
      names.insert(e.path().filename().string());
    }
    return names;
  }

  // Runs a command that must fail: status 1, one line on stderr containing `part`, and no
  // new file in the folder (no output, no temporary).
  void
  ExpectFailure(const std::string & args, const std::string & part) const
  {
    const auto before = Files();
    const auto r = Run(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(Files(), before) << args;
  }

  template <typename TImage>
  void
  Write(const TImage * image, const std::string & name) const
  {
    auto writer = itk::ImageFileWriter<TImage>::New();
    writer->SetFileName((dir / name).string());
    writer->SetInput(image);
    writer->Update();
  }

  template <typename TImage>
  typename TImage::Pointer
  Read(const std::string & name) const
  {
    auto reader = itk::ImageFileReader<TImage>::New();
    reader->SetFileName((dir / name).string());
    reader->Update();
    return reader->GetOutput();
  }

  fs::path dir;
};

LabelImage::Pointer
SparseSphere(std::vector<itk::IndexValueType> * kept = nullptr, LabelImage::Pointer * truth = nullptr)
{
  auto t = dgi::phantom::Rasterise(dgi::phantom::Shape::Sphere, { 40, 36, 30 }, { 0.9, 0.9, 1.5 });
  auto cast = itk::CastImageFilter<LabelImage, LabelImage>::New();
  cast->SetInput(t);
  cast->Update();
  LabelImage::Pointer sparse = cast->GetOutput();
  sparse->DisconnectPipeline();
  auto k = dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 4);
  if (kept)
  {
    *kept = k;
  }
  if (truth)
  {
    *truth = t;
  }
  return sparse;
}
} // namespace

TEST_F(CommandLine, InterpolatesAndKeepsGeometryInEveryFormat)
{
  std::vector<itk::IndexValueType> kept;
  LabelImage::Pointer              truth;
  auto                             sparse = SparseSphere(&kept, &truth);
  LabelImage::DirectionType        dir;
  dir.Fill(0);
  dir[0][1] = 1;
  dir[1][0] = -1;
  dir[2][2] = 1;
  sparse->SetDirection(dir);
  LabelImage::PointType origin;
  origin[0] = 10.5, origin[1] = -3.25, origin[2] = 100;
  sparse->SetOrigin(origin);
  Write(sparse.GetPointer(), "sparse.nrrd");
  for (const std::string ext : { ".nrrd", ".nii", ".nii.gz", ".mha", ".mhd" })
  {
    const auto r = Run("--method shape sparse.nrrd dense" + ext);
    ASSERT_EQ(r.status, 0) << r.err;
    auto dense = Read<LabelImage>("dense" + ext);
    EXPECT_EQ(dense->GetLargestPossibleRegion(), sparse->GetLargestPossibleRegion());
    for (unsigned d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(dense->GetSpacing()[d], sparse->GetSpacing()[d], 1e-5);
      EXPECT_NEAR(dense->GetOrigin()[d], sparse->GetOrigin()[d], 1e-4);
      for (unsigned e = 0; e < 3; ++e)
      {
        EXPECT_NEAR(dense->GetDirection()[d][e], dir[d][e], 1e-6);
      }
    }
    const auto slab = dgi::evaluation::Slab(truth.GetPointer(), 2, kept.front(), kept.back());
    const auto a = dgi::evaluation::LabelMask(dense.GetPointer(), 1, slab);
    const auto b = dgi::evaluation::LabelMask(truth.GetPointer(), 1, slab);
    EXPECT_GE(dgi::evaluation::Dice(a, b), 0.95) << ext; // measured 0.956 (6 mm between slices)
  }
  // Nothing but the outputs was left in the folder.
  EXPECT_EQ(Files(),
            (std::set<std::string>{
              "sparse.nrrd", "dense.nrrd", "dense.nii", "dense.nii.gz", "dense.mha", "dense.mhd", "dense.zraw" }));
}

TEST_F(CommandLine, KeepsThePixelType)
{
  auto sparse = SparseSphere();
  auto toShort = itk::CastImageFilter<LabelImage, itk::Image<short, 3>>::New();
  toShort->SetInput(sparse);
  toShort->Update();
  Write(toShort->GetOutput(), "short.nrrd");
  auto toFloat = itk::CastImageFilter<LabelImage, itk::Image<float, 3>>::New();
  toFloat->SetInput(sparse);
  toFloat->Update();
  Write(toFloat->GetOutput(), "float.nii.gz");
  ASSERT_EQ(Run("short.nrrd out-short.nrrd --threads 2").status, 0);
  ASSERT_EQ(Run("float.nii.gz out-float.nii.gz").status, 0);
  ASSERT_EQ(Run("float.nii.gz out-uchar.nrrd").status, 0); // reference run, same labels
  auto io = [this](const std::string & name) {
    auto r = itk::ImageFileReader<itk::Image<float, 3>>::New();
    r->SetFileName((dir / name).string());
    r->UpdateOutputInformation();
    return r->GetImageIO()->GetComponentType();
  };
  EXPECT_EQ(io("out-short.nrrd"), itk::IOComponentEnum::SHORT);
  EXPECT_EQ(io("out-float.nii.gz"), itk::IOComponentEnum::FLOAT);
  auto                                                a = Read<itk::Image<float, 3>>("out-float.nii.gz");
  auto                                                b = Read<itk::Image<float, 3>>("out-short.nrrd");
  itk::ImageRegionConstIterator<itk::Image<float, 3>> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<itk::Image<float, 3>> ib(b, b->GetLargestPossibleRegion());
  for (; !ia.IsAtEnd(); ++ia, ++ib)
  {
    ASSERT_EQ(ia.Get(), ib.Get());
  }
}

TEST_F(CommandLine, OptionsAxisLabelsSlices)
{
  auto sparse = SparseSphere();
  Write(sparse.GetPointer(), "sparse.nrrd");
  // The sphere is kept on slices 7, 11, 15, 19.
  EXPECT_EQ(Run("--axis 2 --labels 1 --slices 7,11,15 sparse.nrrd a.nrrd").status, 0);
  auto a = Read<LabelImage>("a.nrrd");
  EXPECT_NE(a->GetPixel({ { 20, 18, 9 } }), 0);
  EXPECT_EQ(a->GetPixel({ { 20, 18, 17 } }), 0); // beyond the last listed slice
  ExpectFailure("--axis 2 --slices 4,5 sparse.nrrd b.nrrd", "absent from every annotated slice");
}

TEST_F(CommandLine, BadInputGivesOneLineAndNoOutput)
{
  auto sparse = SparseSphere();
  Write(sparse.GetPointer(), "sparse.nrrd");
  ExpectFailure("missing.nrrd out.nrrd", "does not exist");
  {
    std::ofstream(dir / "garbage.nrrd") << "this is not an image";
  }
  ExpectFailure("garbage.nrrd out.nrrd", "garbage.nrrd");
  {
    std::ofstream(dir / "empty.nii");
  }
  ExpectFailure("empty.nii out.nrrd", "empty");
  // Truncated file: the header promises more pixels than there are.
  {
    auto writer = itk::ImageFileWriter<LabelImage>::New();
    writer->SetFileName((dir / "full.nii").string());
    writer->SetInput(sparse);
    writer->Update();
    fs::resize_file(dir / "full.nii", fs::file_size(dir / "full.nii") / 2);
    fs::rename(dir / "full.nii", dir / "truncated.nii");
  }
  ExpectFailure("truncated.nii out.nrrd", "truncated");
  {
    auto writer = itk::ImageFileWriter<LabelImage>::New();
    writer->SetFileName((dir / "full.nrrd").string());
    writer->SetInput(sparse);
    writer->UseCompressionOff();
    writer->Update();
    fs::resize_file(dir / "full.nrrd", fs::file_size(dir / "full.nrrd") / 2);
    fs::rename(dir / "full.nrrd", dir / "truncated.nrrd");
  }
  ExpectFailure("truncated.nrrd out.nrrd", "truncated.nrrd");
  // An all-zero map and a single annotated slice.
  auto zero = LabelImage::New();
  zero->SetRegions(sparse->GetLargestPossibleRegion());
  zero->Allocate(true);
  Write(zero.GetPointer(), "zero.nrrd");
  ExpectFailure("zero.nrrd out.nrrd", "empty");
  zero->SetPixel({ { 5, 5, 5 } }, 1);
  zero->SetPixel({ { 6, 5, 5 } }, 1);
  Write(zero.GetPointer(), "single.nrrd");
  ExpectFailure("single.nrrd out.nrrd", "one annotated slice");
  // Float pixels with non-integer values.
  auto f = itk::Image<float, 3>::New();
  f->SetRegions(sparse->GetLargestPossibleRegion());
  f->Allocate(true);
  f->SetPixel({ { 3, 3, 3 } }, 1.5f);
  Write(f.GetPointer(), "float.nrrd");
  ExpectFailure("float.nrrd out.nrrd", "integer");
  // A 2-D image.
  auto flat = itk::Image<unsigned char, 2>::New();
  flat->SetRegions(itk::Image<unsigned char, 2>::SizeType{ { 8, 8 } });
  flat->Allocate(true);
  Write(flat.GetPointer(), "flat.nrrd");
  ExpectFailure("flat.nrrd out.nrrd", "2-D");
  // Output problems.
  ExpectFailure("sparse.nrrd missing-folder/out.nrrd", "folder does not exist");
  ExpectFailure("sparse.nrrd sparse.nrrd", "is the input");
  ExpectFailure("sparse.nrrd out.png", "extension");
  // Options.
  ExpectFailure("--method fancy sparse.nrrd out.nrrd", "--method");
  ExpectFailure("--axis 3 sparse.nrrd out.nrrd", "--axis");
  ExpectFailure("--labels 1,x sparse.nrrd out.nrrd", "--labels");
  ExpectFailure("--labels 7 sparse.nrrd out.nrrd", "Label 7 does not occur");
  ExpectFailure("--labels 300 sparse.nrrd out.nrrd", "pixel type");
  ExpectFailure("--axis 2 --slices 4,99 sparse.nrrd out.nrrd", "outside the image");
  ExpectFailure("--slices 4,8 sparse.nrrd out.nrrd", "--axis");
  ExpectFailure("--threads -1 sparse.nrrd out.nrrd", "--threads");
  ExpectFailure("--threads many sparse.nrrd out.nrrd", "threads");
  ExpectFailure("--frobnicate sparse.nrrd out.nrrd", "unknown option --frobnicate");
  ExpectFailure("sparse.nrrd", "output");
}

TEST_F(CommandLine, HeaderWithInvalidSpacingIsRefusedBeforeReading)
{
  // ITK itself aborts on a NaN spacing deep in VNL: the tool must refuse bad spacing from the
  // header. (NRRD's "nan" means "unknown", which ITK reads as 1.)
  const std::string header = "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 4 4 4\nspacings: nan 1 1\n"
                             "encoding: raw\nendian: little\n\n";
  for (const std::string & spacing : { std::string("inf 1 1"), std::string("0 1 1"), std::string("1 -2 1") })
  {
    std::string text = header;
    text.replace(text.find("nan 1 1"), 7, spacing);
    std::ofstream out(dir / "bad.nrrd", std::ios::binary);
    out << text << std::string(64, '\0');
    out.close();
    ExpectFailure("bad.nrrd out.nrrd", "spacing");
  }
  for (const std::string & spacing : { std::string("nan 1 1"), std::string("0 1 1") })
  {
    std::ofstream out(dir / "bad.mha", std::ios::binary);
    out << "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementSpacing = " << spacing
        << "\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"
        << std::string(64, '\1');
    out.close();
    ExpectFailure("bad.mha out.nrrd", spacing == "0 1 1" ? "spacing" : "bad.mha");
  }
  // A degenerate direction matrix.
  {
    std::ofstream out(dir / "degenerate.mha", std::ios::binary);
    out << "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nTransformMatrix = 1 0 0 1 0 0 0 0 1"
        << "\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"
        << std::string(64, '\1');
    out.close();
    ExpectFailure("degenerate.mha out.nrrd", "direction");
  }
}

TEST_F(CommandLine, SurfacesInEveryFormatAndAReport)
{
  auto sparse = SparseSphere();
  Write(sparse.GetPointer(), "sparse.nrrd");
  for (const std::string ext : { ".vtk", ".vtp", ".stl", ".obj", ".ply" })
  {
    const auto r = Run("sparse.nrrd dense.nrrd --surface surface" + ext + " --report report.json");
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir / ("surface" + ext))) << ext;
    EXPECT_GT(fs::file_size(dir / ("surface" + ext)), 1000u) << ext;
  }
  // Slicer reads the coordinate system from the legacy header.
  std::ifstream vtk(dir / "surface.vtk", std::ios::binary);
  std::string   line;
  std::getline(vtk, line);
  std::getline(vtk, line);
  EXPECT_NE(line.find("SPACE=LPS"), std::string::npos) << line;
  std::ifstream in(dir / "report.json");
  const auto    report = nlohmann::json::parse(in);
  ASSERT_EQ(report["labels"].size(), 1u);
  const double mesh = report["labels"][0]["mesh_volume_mm3"];
  const double voxels = report["labels"][0]["voxel_volume_mm3"];
  EXPECT_NEAR(mesh, voxels, 0.03 * voxels);
  EXPECT_GT(report["labels"][0]["triangles"].get<int>(), 100);
  EXPECT_EQ(report["method"], "disc-aligned");
  // Several labels: every label in the one file Slicer loads, each triangle's label in the cell
  // array Label, each label's surface closed; or one file per label, name-label<L>.ext.
  auto two = dgi::phantom::Rasterise(dgi::phantom::Shape::TwoBodiesTwoLabels, 48);
  dgi::phantom::KeepEveryKthSlice(two.GetPointer(), 2, 4);
  Write(two.GetPointer(), "two.nrrd");
  ASSERT_EQ(Run("two.nrrd two-dense.nrrd --surface parts.vtk --report parts.json").status, 0);
  {
    vtkNew<vtkPolyDataReader> reader;
    reader->SetFileName((dir / "parts.vtk").string().c_str());
    reader->Update();
    vtkPolyData *  all = reader->GetOutput();
    vtkDataArray * label = all->GetCellData()->GetArray("Label");
    ASSERT_NE(label, nullptr);
    ASSERT_EQ(label->GetNumberOfTuples(), all->GetNumberOfCells());
    const auto partsReport = nlohmann::json::parse(dgi::test::ReadFile(dir / "parts.json"));
    ASSERT_EQ(partsReport["labels"].size(), 2u);
    std::map<long long, long long> triangles;
    for (vtkIdType c = 0; c < all->GetNumberOfCells(); ++c)
    {
      ++triangles[static_cast<long long>(label->GetTuple1(c))];
    }
    for (const auto & entry : partsReport["labels"])
    {
      EXPECT_EQ(triangles[entry["label"].get<long long>()], entry["triangles"].get<long long>());
      EXPECT_TRUE(entry["closed_manifold"].get<bool>());
      EXPECT_EQ(entry["surface"], "parts.vtk");
    }
  }
  ASSERT_EQ(Run("two.nrrd two-dense.nrrd --surface parts.stl --surface-per-label").status, 0);
  EXPECT_TRUE(fs::exists(dir / "parts-label1.stl"));
  EXPECT_TRUE(fs::exists(dir / "parts-label2.stl"));
  // STL has no cell data: several labels in one STL file are refused, naming the way out.
  ExpectFailure("two.nrrd two-stl.nrrd --surface parts.stl", "--surface-per-label");
  EXPECT_FALSE(fs::exists(dir / "two-stl.nrrd"));
  // Progress lines for long runs: start, increasing fractions up to 1, end.
  {
    const std::string out = (dir / "progress.txt").string();
    const std::string command = std::string("cd '") + dir.string() + "' && '" + DGI_CLI +
                                "' --progress sparse.nrrd p.nrrd --surface p.vtk > '" + out + "'";
    ASSERT_EQ(std::system(command.c_str()), 0);
    std::ifstream lines(out);
    std::string   text((std::istreambuf_iterator<char>(lines)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<filter-start>"), std::string::npos);
    EXPECT_NE(text.find("<filter-progress>1</filter-progress>"), std::string::npos) << text;
    EXPECT_NE(text.find("<filter-end>"), std::string::npos);
    fs::remove(out);
  }
  ExpectFailure("sparse.nrrd x.nrrd --surface s.xyz", "--surface");
  ExpectFailure("sparse.nrrd x.nrrd --surface nowhere/s.vtk", "folder does not exist");
  ExpectFailure("sparse.nrrd x.nrrd --surface-spacing -0.5", "--surface-spacing");
  ExpectFailure("sparse.nrrd x.nrrd --surface s.vtk --surface-spacing 0.001", "raise the surface spacing");
}

namespace
{
/** A fan of `count` exact sphere sections written into `dir` as section files, a list and a
 * tracked sequence. */
std::vector<LabelImage::Pointer>
WriteFan(const fs::path & dir, unsigned int count)
{
  const double                     pi = 3.14159265358979323846;
  const auto                       planes = dgi::sections::Fan({ { -14.0, 20.0, 20.0 } },
                                         { { 0, 1, 0 } },
                                         { { 1, 0, 0 } },
                                         -18.0 * pi / 180.0,
                                         18.0 * pi / 180.0,
                                         count,
                                         22.0,
                                         16.0,
                                         60.0,
                                         1.0);
  std::vector<LabelImage::Pointer> sections;
  std::ofstream                    list(dir / "sections.txt");
  list << "# a fan of planes, in sweep order\n";
  for (unsigned int k = 0; k < count; ++k)
  {
    sections.push_back(dgi::sections::CutPhantom(dgi::phantom::Shape::Sphere, 40, 1.0, planes[k]));
    auto writer = itk::ImageFileWriter<LabelImage>::New();
    writer->SetFileName((dir / ("s" + std::to_string(k) + ".nrrd")).string());
    writer->SetInput(sections.back());
    writer->Update();
    list << "s" << k << ".nrrd\n";
  }
  dgi::sections::WriteTrackedSequence((dir / "fan.seq.mha").string(), sections);
  return sections;
}
} // namespace

// The VTK and GDCM parts (IO/dgiParts.h) are loaded only by the runs that need them: a dense
// map alone loads neither (glibc's loader reports every object it loads under LD_DEBUG=files),
// a surface loads the VTK part, and a missing part is named in one line with no output left.
TEST_F(CommandLine, PartsAreLoadedOnlyWhenNeeded)
{
#ifndef __linux__
  GTEST_SKIP() << "LD_DEBUG is glibc's";
#endif
  Write(SparseSphere().GetPointer(), "sparse.nrrd");
  const auto dense = Run("sparse.nrrd dense.nrrd", "LD_DEBUG=files");
  ASSERT_EQ(dense.status, 0) << dense.err;
  EXPECT_NE(dense.err.find("libITKCommon"), std::string::npos) << "LD_DEBUG reported nothing";
  EXPECT_EQ(dense.err.find("libvtk"), std::string::npos);
  EXPECT_EQ(dense.err.find("libgdcm"), std::string::npos);
  EXPECT_EQ(dense.err.find("DiscGuidedInterpolationVTK"), std::string::npos);
  const auto surface = Run("sparse.nrrd dense.nrrd --surface surface.vtp", "LD_DEBUG=files");
  ASSERT_EQ(surface.status, 0) << surface.err;
  EXPECT_NE(surface.err.find("DiscGuidedInterpolationVTK"), std::string::npos);
  EXPECT_NE(surface.err.find("libvtkIOXML"), std::string::npos);
  EXPECT_EQ(surface.err.find("libgdcm"), std::string::npos);
  ASSERT_TRUE(fs::exists(dir / "surface.vtp"));
  fs::remove(dir / "dense.nrrd");
  fs::remove(dir / "surface.vtp");

  const auto before = Files();
  const auto missing = Run("sparse.nrrd dense.nrrd --surface surface.vtp", "DGI_PARTS_DIR=/nonexistent");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
  EXPECT_NE(missing.err.find("writing the surface surface.vtp needs libDiscGuidedInterpolationVTK.so"),
            std::string::npos)
    << missing.err;
  EXPECT_NE(missing.err.find("DGI_PARTS_DIR"), std::string::npos) << missing.err;
  EXPECT_EQ(Files(), before);
}

TEST_F(CommandLine, OrientedSectionsFromAListOrATrackedSequence)
{
  WriteFan(dir, 8);
  Write(dgi::phantom::Rasterise(dgi::phantom::Shape::Sphere, 40).GetPointer(), "reference.nrrd");
  ASSERT_EQ(Run("--sections sections.txt --reference reference.nrrd fromlist.nrrd --report report.json").status, 0);
  ASSERT_EQ(Run("--sections fan.seq.mha reference.nrrd fromseq.nrrd").status, 0); // as Slicer passes its input
  const auto a = Read<LabelImage>("fromlist.nrrd");
  const auto b = Read<LabelImage>("fromseq.nrrd");
  EXPECT_EQ(a->GetLargestPossibleRegion().GetSize()[0], 40u);
  const auto n = a->GetLargestPossibleRegion().GetNumberOfPixels();
  EXPECT_TRUE(std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, b->GetBufferPointer()));
  EXPECT_GT(std::count(a->GetBufferPointer(), a->GetBufferPointer() + n, 1), 5000);
  std::ifstream in(dir / "report.json");
  const auto    report = nlohmann::json::parse(in);
  EXPECT_EQ(report["section_order"].size(), 8u);
  // The sections' bounding box at a spacing.
  ASSERT_EQ(Run("--sections sections.txt --spacing 2 boxed.nrrd").status, 0);
  EXPECT_EQ(Read<LabelImage>("boxed.nrrd")->GetSpacing()[0], 2.0);
  // With the defaults Slicer passes for the label-map options (--axis auto, --spacing 0, and the
  // others at their defaults): the same result.
  ASSERT_EQ(Run("--method disc-aligned --axis auto --label-slices auto --spacing 0 --threads 0 --memory-limit 0 "
                "--surface-spacing 0 --sections sections.txt --reference reference.nrrd defaults.nrrd")
              .status,
            0);
  const auto c = Read<LabelImage>("defaults.nrrd");
  EXPECT_TRUE(std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, c->GetBufferPointer()));
  // The label map as --input (how Slicer passes it, and only when one is chosen).
  ASSERT_EQ(Run("--input reference.nrrd --method shape flagged.nrrd").status, 0);
  ASSERT_EQ(Run("--method shape reference.nrrd positional.nrrd").status, 0);
  const auto f = Read<LabelImage>("flagged.nrrd");
  const auto p = Read<LabelImage>("positional.nrrd");
  EXPECT_TRUE(std::equal(f->GetBufferPointer(), f->GetBufferPointer() + n, p->GetBufferPointer()));
}

TEST_F(CommandLine, BadOrientedSectionsGiveOneLineAndNoOutput)
{
  const auto sections = WriteFan(dir, 4);
  Write(dgi::phantom::Rasterise(dgi::phantom::Shape::Sphere, 40).GetPointer(), "reference.nrrd");
  ExpectFailure("--sections sections.txt out.nrrd", "give --reference IMAGE or --spacing MM");
  ExpectFailure("--sections sections.txt --reference reference.nrrd --spacing 1 out.nrrd", "one of them");
  ExpectFailure("--sections sections.txt --spacing -1 out.nrrd", "--spacing must be a positive");
  ExpectFailure("--sections sections.txt --spacing 0 out.nrrd", "give --reference IMAGE or --spacing MM");
  ExpectFailure("--sections sections.txt --spacing nan out.nrrd", "spacing");
  ExpectFailure("--sections missing.txt --spacing 1 out.nrrd", "section list does not exist: missing.txt");
  ExpectFailure("--sections sections.txt --reference reference.nrrd s0.nrrd", "is the input file");
  ExpectFailure("--sections sections.txt --axis 2 --spacing 1 out.nrrd", "apply to a label map");
  ExpectFailure("reference.nrrd --spacing 1 out.nrrd", "apply to --sections");
  ExpectFailure("--sections sections.txt --reference reference.nrrd reference.nrrd out.nrrd",
                "give the output grid once");
  ExpectFailure("--sections sections.txt --spacing 2 reference.nrrd out.nrrd", "one of them");
  ExpectFailure("--sections sections.txt --input reference.nrrd --spacing 1 out.nrrd", "two inputs");
  ExpectFailure("--input reference.nrrd reference.nrrd out.nrrd", "give OUTPUT only");
  ExpectFailure("--input reference.nrrd", "missing the output file OUTPUT");
  {
    std::ofstream list(dir / "bad.txt");
    list << "s0.nrrd\nnot-there.nrrd\n";
  }
  ExpectFailure("--sections bad.txt --spacing 1 out.nrrd", "line 2: file does not exist");
  {
    // Found by fuzzing (test/fuzz/regressions/FuzzSectionList): a name longer than the system
    // allows threw std::filesystem::filesystem_error instead of the tool's error.
    std::ofstream list(dir / "long.txt");
    list << "s0.nrrd\n" << std::string(300, 'n') << ".nrrd\n";
  }
  ExpectFailure("--sections long.txt --spacing 1 out.nrrd", "line 2: file does not exist");
  {
    std::ofstream list(dir / "empty.txt");
    list << "# nothing\n\n";
  }
  ExpectFailure("--sections empty.txt --spacing 1 out.nrrd", "names no file");
  {
    std::ofstream list(dir / "one.txt");
    list << "s0.nrrd\n";
  }
  ExpectFailure("--sections one.txt --spacing 1 out.nrrd", "at least two oriented sections");
  {
    std::ofstream list(dir / "twice.txt");
    list << "s0.nrrd\ns1.nrrd\ns1.nrrd\n";
  }
  ExpectFailure("--sections twice.txt --spacing 1 out.nrrd", "lie in the same plane");
  // Malformed sequence headers.
  auto writeSequence = [&](const std::string & name, const std::string & field, const std::string & value) {
    std::ifstream in(dir / "fan.seq.mha", std::ios::binary);
    std::string   text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto    at = text.find(field + " =");
    const auto    end = text.find('\n', at);
    text =
      text.substr(0, at) + (value.empty() ? "" : field + " = " + value) + text.substr(end + (value.empty() ? 1 : 0));
    std::ofstream out(dir / name, std::ios::binary);
    out << text;
  };
  writeSequence("short.seq.mha", "Seq_Frame0001_ImageToReferenceTransform", "1 0 0 0 0 1 0 0");
  ExpectFailure("--sections short.seq.mha --spacing 1 out.nrrd", "must hold 16 finite numbers");
  writeSequence("nan.seq.mha", "Seq_Frame0001_ImageToReferenceTransform", "1 0 0 0 0 1 0 0 0 0 1 nan 0 0 0 1");
  ExpectFailure("--sections nan.seq.mha --spacing 1 out.nrrd", "must hold 16 finite numbers");
  writeSequence("shear.seq.mha", "Seq_Frame0001_ImageToReferenceTransform", "1 1 0 0 0 1 0 0 0 0 1 0 0 0 0 1");
  ExpectFailure("--sections shear.seq.mha --spacing 1 out.nrrd", "shears the image");
  writeSequence("missing.seq.mha", "Seq_Frame0002_ImageToReferenceTransform", "");
  ExpectFailure("--sections missing.seq.mha --spacing 1 out.nrrd", "frame 2 has no field");
  // A frame number beyond 64 bits (std::stoull threw std::out_of_range; kept with the 40 kB field
  // name that overflowed std::regex's stack in test/fuzz/regressions/FuzzTrackedSequence, which
  // MetaIO's header reader refuses before ours sees it).
  const std::string identity = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1";
  writeSequence("huge.seq.mha",
                "Seq_Frame0001_ImageToReferenceTransform",
                identity + "\nSeq_Frame123456789012345678901234567890_ImageToReferenceTransform = " + identity);
  ExpectFailure("--sections huge.seq.mha --spacing 1 out.nrrd", "is out of range");
  // A frame the tracker lost is left out.
  dgi::sections::WriteTrackedSequence((dir / "lost.seq.mha").string(), sections, { "OK", "INVALID", "OK", "OK" });
  EXPECT_EQ(Run("--sections lost.seq.mha --reference reference.nrrd lost.nrrd --report lost.json").status, 0);
  std::ifstream in(dir / "lost.json");
  EXPECT_EQ(nlohmann::json::parse(in)["section_order"].size(), 3u);
}

namespace
{
/** A legacy VTK polydata file of closed polylines: each contour a list of points (the file
 * repeats the first point to close it unless `open`), with a cell array Label. */
void
WriteContours(const fs::path &                                        path,
              const std::vector<std::vector<std::array<double, 3>>> & contours,
              const std::vector<int> &                                labels,
              bool                                                    open = false)
{
  std::ofstream out(path);
  std::size_t   points = 0, size = 0;
  for (const auto & c : contours)
  {
    points += c.size();
    size += c.size() + (open ? 1 : 2);
  }
  out << "# vtk DataFile Version 3.0\ncontours\nASCII\nDATASET POLYDATA\nPOINTS " << points << " double\n";
  for (const auto & c : contours)
  {
    for (const auto & p : c)
    {
      out << p[0] << " " << p[1] << " " << p[2] << "\n";
    }
  }
  out << "LINES " << contours.size() << " " << size << "\n";
  std::size_t first = 0;
  for (const auto & c : contours)
  {
    out << c.size() + (open ? 0 : 1);
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      out << " " << first + k;
    }
    if (!open)
    {
      out << " " << first;
    }
    out << "\n";
    first += c.size();
  }
  out << "CELL_DATA " << contours.size() << "\nSCALARS Label int 1\nLOOKUP_TABLE default\n";
  for (const int l : labels)
  {
    out << l << "\n";
  }
}

/** Circles of radius r(z) of a sphere of radius 12 about (20, 20, 20), in planes tilted 20
 * degrees about x, 5 mm apart. */
std::vector<std::vector<std::array<double, 3>>>
SphereContours(double shift = 0.0)
{
  const double                                    pi = 3.14159265358979323846, c = std::cos(0.35), s = std::sin(0.35);
  std::vector<std::vector<std::array<double, 3>>> contours;
  for (int k = -2; k <= 2; ++k)
  {
    const double                       h = 5.0 * k, r = std::sqrt(144.0 - h * h);
    std::vector<std::array<double, 3>> contour;
    for (int a = 0; a < 72; ++a)
    {
      const double x = r * std::cos(2 * pi * a / 72), y = r * std::sin(2 * pi * a / 72);
      contour.push_back({ 20.0 + shift + x, 20.0 + c * y - s * h, 20.0 + s * y + c * h });
    }
    contours.push_back(contour);
  }
  return contours;
}
} // namespace

TEST_F(CommandLine, ClosedPlanarContoursBecomeOrientedSections)
{
  WriteContours(dir / "sphere.vtk", SphereContours(), { 4, 4, 4, 4, 4 });
  ASSERT_EQ(Run("--sections sphere.vtk --spacing 1 out.nrrd --report report.json").status, 0);
  std::ifstream in(dir / "report.json");
  const auto    report = nlohmann::json::parse(in);
  ASSERT_EQ(report["labels"].size(), 1u);
  EXPECT_EQ(report["labels"][0]["label"], 4);
  // Shape-based interpolation between circles makes the radius nearly linear between planes:
  // the volume of the four frustums between heights -10 .. 10 (the dense map ends at the outer
  // planes), to within the voxelisation.
  double frustums = 0.0;
  for (int k = -2; k < 2; ++k)
  {
    const double r1 = std::sqrt(144.0 - 25.0 * k * k), r2 = std::sqrt(144.0 - 25.0 * (k + 1) * (k + 1));
    frustums += 3.14159265358979323846 * 5.0 / 3.0 * (r1 * r1 + r1 * r2 + r2 * r2);
  }
  const double volume = report["labels"][0]["voxel_volume_mm3"];
  EXPECT_NEAR(volume, frustums, 0.03 * frustums); // measured 6473 against 6588
  // Open, self-intersecting and non-planar contours are refused.
  WriteContours(dir / "open.vtk", { { { 0, 0, 0 }, { 10, 0, 0 }, { 10, 10, 0 }, { 0, 10, 0 } } }, { 1 }, true);
  ExpectFailure("--sections open.vtk --spacing 1 o.nrrd", "contour 0 is not closed");
  WriteContours(dir / "cross.vtk", { { { 0, 0, 0 }, { 10, 10, 0 }, { 10, 0, 0 }, { 0, 10, 0 } } }, { 1 });
  ExpectFailure("--sections cross.vtk --spacing 1 o.nrrd", "intersects itself");
  WriteContours(dir / "bent.vtk", { { { 0, 0, 0 }, { 10, 0, 0 }, { 10, 10, 5 }, { 0, 10, 0 } } }, { 1 });
  ExpectFailure("--sections bent.vtk --spacing 1 o.nrrd", "is not planar");
  WriteContours(dir / "label.vtk", { { { 0, 0, 0 }, { 10, 0, 0 }, { 10, 10, 0 }, { 0, 10, 0 } } }, { -3 });
  ExpectFailure("--sections label.vtk --spacing 1 o.nrrd", "labels must be integers from 1 to 65535");
  {
    std::ofstream garbage(dir / "garbage.vtk");
    garbage << "not a VTK file\n";
  }
  ExpectFailure("--sections garbage.vtk --spacing 1 o.nrrd", "holds no polylines");
}

// A structure set lists all contours of one structure, then the next, on the same planes: the
// contours are grouped by plane whatever their order, and a structure's several contours in
// one plane are its islands and holes.
TEST_F(CommandLine, ContoursOfSeveralStructuresInAnyOrder)
{
  const auto                                      first = SphereContours(), second = SphereContours(30.0);
  std::vector<std::vector<std::array<double, 3>>> byStructure = first, interleaved;
  byStructure.insert(byStructure.end(), second.begin(), second.end());
  std::vector<int> structureLabels(5, 1), interleavedLabels;
  structureLabels.resize(10, 2);
  for (std::size_t k = 0; k < first.size(); ++k)
  {
    interleaved.push_back(second[k]);
    interleaved.push_back(first[k]);
    interleavedLabels.insert(interleavedLabels.end(), { 2, 1 });
  }
  WriteContours(dir / "structures.vtk", byStructure, structureLabels);
  WriteContours(dir / "interleaved.vtk", interleaved, interleavedLabels);
  ASSERT_EQ(Run("--sections structures.vtk --spacing 1 structures.nrrd --report structures.json").status, 0);
  ASSERT_EQ(Run("--sections interleaved.vtk --spacing 1 interleaved.nrrd").status, 0);
  std::ifstream in(dir / "structures.json");
  const auto    report = nlohmann::json::parse(in);
  EXPECT_EQ(report["section_order"].size(), 5u); // five planes, not ten sections
  ASSERT_EQ(report["labels"].size(), 2u);
  const double one = report["labels"][0]["voxel_volume_mm3"], two = report["labels"][1]["voxel_volume_mm3"];
  EXPECT_NEAR(one, 6588.0, 0.03 * 6588.0); // the frustums of ClosedPlanarContoursBecomeOrientedSections
  EXPECT_NEAR(two, one, 0.01 * one);
  using Image = itk::Image<unsigned short, 3>;
  const auto a = itk::ReadImage<Image>((dir / "structures.nrrd").string());
  const auto b = itk::ReadImage<Image>((dir / "interleaved.nrrd").string());
  ASSERT_EQ(a->GetLargestPossibleRegion(), b->GetLargestPossibleRegion());
  EXPECT_TRUE(std::equal(a->GetBufferPointer(),
                         a->GetBufferPointer() + a->GetLargestPossibleRegion().GetNumberOfPixels(),
                         b->GetBufferPointer()));
  // A ring: the outer circles and, as a second contour of the same label in each plane, a hole
  // of half their radius. Its volume is three quarters of the full one's.
  auto holes = first;
  for (const auto & circle : first)
  {
    std::array<double, 3> centre{};
    for (const auto & p : circle)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        centre[d] += p[d] / static_cast<double>(circle.size());
      }
    }
    std::vector<std::array<double, 3>> hole;
    for (const auto & p : circle)
    {
      hole.push_back({ centre[0] + 0.5 * (p[0] - centre[0]),
                       centre[1] + 0.5 * (p[1] - centre[1]),
                       centre[2] + 0.5 * (p[2] - centre[2]) });
    }
    holes.push_back(hole);
  }
  WriteContours(dir / "ring.vtk", holes, std::vector<int>(10, 1));
  ASSERT_EQ(Run("--sections ring.vtk --spacing 1 ring.nrrd --report ring.json").status, 0);
  std::ifstream ringIn(dir / "ring.json");
  const double  ring = nlohmann::json::parse(ringIn)["labels"][0]["voxel_volume_mm3"];
  EXPECT_NEAR(ring, 0.75 * one, 0.05 * one);
}

// Found by fuzzing (test/fuzz/regressions/FuzzContours): VTK 9.1's legacy reader crashed (a
// null stream read) on a cell or POINTS block shorter than it declares, ASCII or binary; a truncated
// version 5.1 file left point ids out of range (uninitialised), which were read out of bounds.
TEST_F(CommandLine, MalformedContourFilesAreRefused)
{
  const std::string header = "# vtk DataFile Version 3.0\nc\nASCII\nDATASET POLYDATA\nPOINTS 4 double\n"
                             "0 0 0 10 0 0 10 10 0 0 10 0\n";
  auto              write = [&](const std::string & name, const std::string & text) {
    std::ofstream out(dir / name, std::ios::binary);
    out << text;
  };
  write("short.vtk", header + "LINES 1 7\n5 0 1 2 3 0\n");
  ExpectFailure("--sections short.vtk --spacing 1 o.nrrd", "the lines block holds fewer than its size of 7 integers");
  write("token.vtk", header + "LINES 1 6\n5 0 1 2 3 x\nCELL_DATA 1\n");
  ExpectFailure("--sections token.vtk --spacing 1 o.nrrd", "the lines block holds fewer than its size");
  write("points.vtk",
        "# vtk DataFile Version 3.0\nc\nASCII\nDATASET POLYDATA\nPOINTS 4 double\n"
        "0 0 0 10 0 0 10 10 0 0 10\nLINES 1 6\n5 0 1 2 3 0\n");
  ExpectFailure("--sections points.vtk --spacing 1 o.nrrd", "a POINTS block holds fewer than its 12 numbers");
  write("cells.vtk", header + "LINES 1 6\n9 0 1 2 3 0\n");
  ExpectFailure("--sections cells.vtk --spacing 1 o.nrrd", "has more points than the block holds");
  {
    std::string binary = "# vtk DataFile Version 3.0\nc\nBINARY\nDATASET POLYDATA\nPOINTS 4 float\n";
    binary += std::string(48, '\0') + "\nLINES 1 6\n" + std::string(10, '\0');
    write("binary.vtk", binary);
  }
  ExpectFailure("--sections binary.vtk --spacing 1 o.nrrd", "the lines block is shorter than its size of 6 integers");
  write("v51.vtk",
        "# vtk DataFile Version 5.1\nc\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n"
        "0 0 0 10 0 0 10 10 0 0 10 0\nLINES 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2 7\n");
  ExpectFailure("--sections v51.vtk --spacing 1 o.nrrd", "contour 0 refers to point 7 of 4");
}
