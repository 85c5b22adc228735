// The bad-input catalogue: odd and bad inputs of the command line and of the filter, each with
// its exact expected outcome. A refusal is one line on stderr naming the problem, exit status 1,
// no new file (no output, no temporary) and the input files unchanged (hashed before and after);
// an odd but valid input gives a well-defined result, checked here. Python's cases are in
// wrapping/test/test_bad_input_catalogue.py.
//
// TruncatedFileCases: NIfTI, NRRD and MetaImage, raw and compressed, attached and detached, each
// cut at four points.
//
// Cases tested elsewhere, not repeated here:
//   test/CommandLineGTest.cxx BadInputGivesOneLineAndNoOutput: missing input, garbage .nrrd,
//     empty .nii, truncated .nii and .nrrd, all-zero map, one annotated slice, float pixels with
//     fractions, 2-D image, output in a missing folder, output = input, unsupported output
//     extension, --method fancy, --axis 3, --labels 1,x / 7 / 300, --slices outside the image,
//     --slices without --axis, --threads -1 / many, unknown option --frobnicate, no OUTPUT;
//   HeaderWithInvalidSpacingIsRefusedBeforeReading: NRRD spacing inf / 0 / -2, MetaImage spacing
//     nan / 0, degenerate MetaImage direction;
//   SurfacesInEveryFormatAndAReport: --surface .xyz, --surface in a missing folder,
//     --surface-spacing -0.5 and 0.001 (lattice too large);
//   BadOrientedSectionsGiveOneLineAndNoOutput: --sections without a grid, both grids, --spacing
//     -1 / 0 / nan, missing list, output = a section, --axis with --sections, --spacing without
//     --sections, two grids, a missing section file, an empty list, one section, coincident
//     planes, sequence transforms with 8 numbers / nan / a shear / no field, a lost frame;
//   ClosedPlanarContoursBecomeOrientedSections: open, self-intersecting, non-planar contours, a
//     label -3, a garbage contour file;
//   ITKModule/test/*GTest.cxx ClearErrors: the filter's empty map, one slice, absent label, slice
//     outside, one section, no grid, coincident sections, a 3-D "section", empty sections,
//     perpendicular neighbours, a map and sections together;
//   wrapping/test/test_discinterp.py: Python's type, value and OS errors.
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkDiscGuidedInterpolationSurfaceFilter.h"

#include "dgiPhantoms.h"
#include "dgiSections.h"
#include "dgiTestFiles.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
using LabelImage = dgi::phantom::LabelImage;
using dgi::phantom::Shape;
constexpr double Pi = 3.14159265358979323846;

// --- Helpers -------------------------------------------------------------------------------

/** Every file of the folder (recursively) with a hash of its bytes. */
std::map<std::string, std::size_t>
Snapshot(const fs::path & dir)
{
  std::map<std::string, std::size_t> files;
  for (const auto & e : fs::recursive_directory_iterator(dir))
  {
    if (e.is_regular_file() && !e.is_symlink())
    {
      files[fs::relative(e.path(), dir).string()] = std::hash<std::string>()(dgi::test::ReadFile(e.path()));
    }
    else
    {
      files[fs::relative(e.path(), dir).string()] = 0;
    }
  }
  return files;
}

template <typename TImage>
void
Write(const TImage * image, const fs::path & path, bool compress = false)
{
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetFileName(path.string());
  writer->SetInput(image);
  writer->SetUseCompression(compress);
  writer->Update();
}

template <typename TImage>
typename TImage::Pointer
Read(const fs::path & path)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path.string());
  reader->Update();
  return reader->GetOutput();
}

template <typename TImage>
bool
SamePixels(const TImage * a, const TImage * b)
{
  const auto n = a->GetLargestPossibleRegion().GetNumberOfPixels();
  return a->GetLargestPossibleRegion() == b->GetLargestPossibleRegion() &&
         std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, b->GetBufferPointer());
}

/** The sphere phantom (40 x 36 x 30 voxels of 0.9 x 0.9 x 1.5 mm), every 4th slice along z. */
LabelImage::Pointer
SparseSphere(LabelImage::Pointer * truth = nullptr, unsigned int n0 = 40, unsigned int n1 = 36, unsigned int n2 = 30)
{
  auto t = dgi::phantom::Rasterise(Shape::Sphere, { n0, n1, n2 }, { 0.9, 0.9, 1.5 });
  auto sparse = dgi::phantom::DeepCopy(t.GetPointer());
  dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 4);
  if (truth)
  {
    *truth = t;
  }
  return sparse;
}

/** The sparse sphere with its labels replaced: 1 -> `label`, in pixel type TPixel. */
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
SphereOfLabel(TPixel label, TPixel second = TPixel{})
{
  using Image = itk::Image<TPixel, 3>;
  const auto sparse = SparseSphere();
  auto       image = Image::New();
  image->CopyInformation(sparse);
  image->SetRegions(sparse->GetLargestPossibleRegion());
  image->Allocate(true);
  itk::ImageRegionConstIteratorWithIndex<LabelImage> it(sparse, sparse->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0)
    {
      // A second label on the left half, when given.
      image->SetPixel(it.GetIndex(), second != TPixel{} && it.GetIndex()[0] < 20 ? second : label);
    }
  }
  return image;
}

template <typename TImage>
std::map<long long, std::size_t>
Histogram(const TImage * image)
{
  std::map<long long, std::size_t>      counts;
  itk::ImageRegionConstIterator<TImage> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    ++counts[static_cast<long long>(it.Get())];
  }
  return counts;
}

/** The voxels of slice `k` along z holding a non-zero label. */
template <typename TImage>
std::size_t
SliceCount(const TImage * image, itk::IndexValueType k)
{
  auto region = image->GetLargestPossibleRegion();
  region.SetIndex(2, k);
  region.SetSize(2, 1);
  std::size_t                           n = 0;
  itk::ImageRegionConstIterator<TImage> it(image, region);
  for (; !it.IsAtEnd(); ++it)
  {
    n += it.Get() != 0;
  }
  return n;
}

void
WriteText(const fs::path & path, const std::string & text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/** A NRRD header of the given fields (a raw uchar 3-D image by default) and `bytes` of data. */
void
WriteNrrd(const fs::path & path, const std::string & fields, std::size_t bytes, char value = 1)
{
  WriteText(path, "NRRD0004\n" + fields + "encoding: raw\nendian: little\n\n" + std::string(bytes, value));
}

/** Exact sphere sections (40^3 phantom of 1 mm) on these planes, written as s<k>.nrrd and a
 * list sections.txt. */
void
WriteSections(const fs::path & dir, const std::vector<dgi::sections::PlaneGrid> & planes)
{
  std::ofstream list(dir / "sections.txt");
  for (std::size_t k = 0; k < planes.size(); ++k)
  {
    const auto section = dgi::sections::CutPhantom(Shape::Sphere, 40, 1.0, planes[k]);
    Write(section.GetPointer(), dir / ("s" + std::to_string(k) + ".nrrd"));
    list << "s" << k << ".nrrd\n";
  }
}

/** Two planes `degrees` apart through the line along y through the sphere's centre. */
std::vector<dgi::sections::PlaneGrid>
TwoPlanes(double degrees)
{
  const double half = 0.5 * degrees * Pi / 180.0;
  return dgi::sections::Fan(
    { { 19.5, 19.5, 19.5 } }, { { 0, 1, 0 } }, { { 1, 0, 0 } }, -half, half, 2, 22.0, -22.0, 22.0, 1.0);
}

void
WriteContour(const fs::path & path, const std::vector<std::array<double, 3>> & points, int label)
{
  std::ostringstream out;
  out << "# vtk DataFile Version 3.0\ncontour\nASCII\nDATASET POLYDATA\nPOINTS " << points.size() << " double\n";
  for (const auto & p : points)
  {
    out << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  out << "LINES 1 " << points.size() + 2 << "\n" << points.size() + 1;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    out << " " << k;
  }
  out << " 0\nCELL_DATA 1\nSCALARS Label int 1\nLOOKUP_TABLE default\n" << label << "\n";
  WriteText(path, out.str());
}

// --- The command line ----------------------------------------------------------------------

/** True if `text` holds the fragments of `pattern` in order, "{*}" in the pattern standing for
 * any text (a number that depends on the machine, say). */
bool
HasFragments(const std::string & text, const std::string & pattern)
{
  std::size_t at = 0, from = 0;
  while (true)
  {
    const std::size_t star = pattern.find("{*}", from);
    const std::string fragment = pattern.substr(from, star == std::string::npos ? std::string::npos : star - from);
    const std::size_t found = text.find(fragment, at);
    if (found == std::string::npos)
    {
      return false;
    }
    at = found + fragment.size();
    if (star == std::string::npos)
    {
      return true;
    }
    from = star + 3;
  }
}

struct CliCase
{
  std::string                           Name;
  std::function<void(const fs::path &)> Setup; // writes the inputs into the folder
  std::string                           Arguments;
  int                                   Status;  // expected exit status
  std::string                           Message; // a fragment of stderr: its one line (failures), a warning
  std::function<void(const fs::path &)> Check;   // checks the result (successes)
};

std::ostream &
operator<<(std::ostream & os, const CliCase & c)
{
  return os << c.Name;
}

void
WriteSparse(const fs::path & dir)
{
  Write(SparseSphere().GetPointer(), dir / "sparse.nrrd");
}

std::vector<CliCase>
CliCases()
{
  const auto           sparse = [](const fs::path & dir) { WriteSparse(dir); };
  const auto           noCheck = [](const fs::path &) {};
  std::vector<CliCase> cases = {
    // Files: garbage, truncated, missing pixel data, folders.
    { "GarbageNifti",
      [](const fs::path & d) { WriteText(d / "g.nii", std::string(2000, '\x7f')); },
      "g.nii out.nrrd",
      1,
      "g.nii",
      noCheck },
    { "GarbageGzippedNifti",
      [](const fs::path & d) { WriteText(d / "g.nii.gz", "not gzip at all\n"); },
      "g.nii.gz out.nrrd",
      1,
      "g.nii.gz",
      noCheck },
    { "TruncatedMetaImage",
      [](const fs::path & d) {
        Write(SparseSphere().GetPointer(), d / "full.mha");
        fs::resize_file(d / "full.mha", fs::file_size(d / "full.mha") / 2);
        fs::rename(d / "full.mha", d / "t.mha");
      },
      "t.mha out.nrrd",
      1,
      "t.mha",
      noCheck },
    { "DetachedHeaderWithoutItsData",
      [](const fs::path & d) {
        WriteText(d / "h.nhdr",
                  "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 8 8 8\nencoding: raw\ndata file: gone.raw\n\n");
      },
      "h.nhdr out.nrrd",
      1,
      "h.nhdr",
      noCheck },
    { "InputIsAFolder",
      [](const fs::path & d) { fs::create_directory(d / "in.nrrd"); },
      "in.nrrd out.nrrd",
      1,
      "is a folder",
      noCheck },
    // Dimensions.
    { "FourDImage",
      [](const fs::path & d) { WriteNrrd(d / "4d.nrrd", "type: uchar\ndimension: 4\nsizes: 4 4 4 2\n", 128); },
      "4d.nrrd out.nrrd",
      1,
      "is a 4-D image; a 3-D label map is needed",
      noCheck },
    { "FourDWithOneVolumeIsThreeD",
      [](const fs::path & d) {
        // The sparse sphere's pixels under a 4-D header whose last axis has size 1.
        const auto     s = SparseSphere();
        const auto     n = s->GetLargestPossibleRegion().GetNumberOfPixels();
        WriteText(d / "4d.nrrd",
                  "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 40 36 30 1\nspacings: 0.9 0.9 1.5 1\n"
                  "encoding: raw\n\n" +
                    std::string(reinterpret_cast<const char *>(s->GetBufferPointer()), n));
        Write(s.GetPointer(), d / "sparse.nrrd");
      },
      "4d.nrrd out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        ASSERT_EQ(std::system(("'" + std::string(DGI_CLI) + "' '" + (d / "sparse.nrrd").string() + "' '" +
                               (d / "ref.nrrd").string() + "'")
                                .c_str()),
                  0);
        EXPECT_TRUE(
          SamePixels(Read<LabelImage>(d / "out.nrrd").GetPointer(), Read<LabelImage>(d / "ref.nrrd").GetPointer()));
      } },
    // Pixel values.
    { "FloatNaNPixel",
      [](const fs::path & d) {
        auto           f = itk::Image<float, 3>::New();
        f->SetRegions(itk::Image<float, 3>::SizeType{ { 8, 8, 8 } });
        f->Allocate(true);
        f->SetPixel({ { 1, 2, 3 } }, std::numeric_limits<float>::quiet_NaN());
        Write(f.GetPointer(), d / "nan.nrrd");
      },
      "nan.nrrd out.nrrd",
      1,
      "pixels with value nan at [1, 2, 3]; a label map needs integer values",
      noCheck },
    { "FloatInfinitePixel",
      [](const fs::path & d) {
        auto           f = itk::Image<double, 3>::New();
        f->SetRegions(itk::Image<double, 3>::SizeType{ { 8, 8, 8 } });
        f->Allocate(true);
        f->SetPixel({ { 0, 0, 7 } }, -std::numeric_limits<double>::infinity());
        Write(f.GetPointer(), d / "inf.nrrd");
      },
      "inf.nrrd out.nrrd",
      1,
      "pixels with value -inf at [0, 0, 7]",
      noCheck },
    { "FloatIntegerValuesAreLabels",
      [](const fs::path & d) {
        const auto     s = SparseSphere();
        auto           f = itk::Image<float, 3>::New();
        f->CopyInformation(s);
        f->SetRegions(s->GetLargestPossibleRegion());
        f->Allocate();
        std::transform(s->GetBufferPointer(),
                       s->GetBufferPointer() + s->GetLargestPossibleRegion().GetNumberOfPixels(),
                       f->GetBufferPointer(),
                       [](unsigned char v) { return 3.0f * v; });
        Write(f.GetPointer(), d / "f.nrrd");
        Write(s.GetPointer(), d / "sparse.nrrd");
      },
      "f.nrrd out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        const auto     out = Read<itk::Image<float, 3>>(d / "out.nrrd");
        const auto     counts = Histogram(out.GetPointer());
        ASSERT_EQ(counts.size(), 2u);
        EXPECT_EQ(counts.begin()->first, 0);
        EXPECT_EQ(counts.rbegin()->first, 3);
        EXPECT_GT(SliceCount(out.GetPointer(), 14), 100u); // between annotated slices
      } },
    { "Label255InUnsignedChar",
      [](const fs::path & d) { Write(SphereOfLabel<unsigned char>(255, 254).GetPointer(), d / "l.nrrd"); },
      "l.nrrd out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        const auto     counts = Histogram(Read<itk::Image<unsigned char, 3>>(d / "out.nrrd").GetPointer());
        EXPECT_EQ(counts.size(), 3u);
        EXPECT_GT(counts.count(255) ? counts.at(255) : 0, 2000u);
        EXPECT_GT(counts.count(254) ? counts.at(254) : 0, 2000u);
      } },
    { "Label65535InUnsignedShort",
      [](const fs::path & d) { Write(SphereOfLabel<unsigned short>(65535).GetPointer(), d / "l.nrrd"); },
      "l.nrrd out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        const auto     counts = Histogram(Read<itk::Image<unsigned short, 3>>(d / "out.nrrd").GetPointer());
        ASSERT_EQ(counts.size(), 2u);
        EXPECT_GT(counts.at(65535), 4000u);
      } },
    { "LabelMinus128InSignedChar",
      [](const fs::path & d) { Write(SphereOfLabel<signed char>(-128, 127).GetPointer(), d / "l.nrrd"); },
      "l.nrrd out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        const auto     counts = Histogram(Read<itk::Image<signed char, 3>>(d / "out.nrrd").GetPointer());
        EXPECT_EQ(counts.size(), 3u);
        EXPECT_GT(counts.count(-128) ? counts.at(-128) : 0, 2000u);
        EXPECT_GT(counts.count(127) ? counts.at(127) : 0, 2000u);
      } },
    { "NegativeLabelOfShortSelected",
      [](const fs::path & d) { Write(SphereOfLabel<short>(-7, 9).GetPointer(), d / "l.nrrd"); },
      "--labels -7 l.nrrd out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        const auto     out = Read<itk::Image<short, 3>>(d / "out.nrrd");
        const auto     counts = Histogram(out.GetPointer());
        EXPECT_GT(counts.count(-7) ? counts.at(-7) : 0, 2000u);
        // Label 9 is not interpolated: only its annotated voxels remain.
        const auto     in = Histogram(Read<itk::Image<short, 3>>(d / "l.nrrd").GetPointer());
        EXPECT_EQ(counts.count(9) ? counts.at(9) : 0, in.at(9));
      } },
    // Slices.
    { "EverySliceAnnotatedIsReturnedUnchanged",
      [](const fs::path & d) {
        Write(dgi::phantom::Rasterise(Shape::TwoBodiesTwoLabels, 32).GetPointer(), d / "full.nrrd");
      },
      "full.nrrd out.nrrd --axis 2",
      0,
      "warning: every slice from 6 to 25 along axis 2 is annotated, so nothing was interpolated",
      [](const fs::path & d) {
        EXPECT_TRUE(
          SamePixels(Read<LabelImage>(d / "out.nrrd").GetPointer(), Read<LabelImage>(d / "full.nrrd").GetPointer()));
      } },
    { "ExtremeAnisotropy",
      [](const fs::path & d) {
        // A cylinder of radius 3 mm, 0.1 x 0.1 mm pixels, slices 20 mm apart, every 2nd annotated,
        // its radius growing from 2 to 4 mm between the annotated slices 0 and 4.
        auto           image = LabelImage::New();
        image->SetRegions(LabelImage::SizeType{ { 100, 100, 5 } });
        image->SetSpacing(itk::Vector<double, 3>(std::array<double, 3>{ { 0.1, 0.1, 20.0 } }.data()));
        image->Allocate(true);
        for (const int k : { 0, 4 })
        {
          const double r = k == 0 ? 2.0 : 4.0;
          for (int j = 0; j < 100; ++j)
          {
            for (int i = 0; i < 100; ++i)
            {
              if (std::hypot((i - 49.5) * 0.1, (j - 49.5) * 0.1) < r)
              {
                image->SetPixel({ { i, j, k } }, 1);
              }
            }
          }
        }
        Write(image.GetPointer(), d / "a.nrrd");
      },
      "a.nrrd out.nrrd --surface s.vtk --surface-spacing 0.5",
      0,
      "",
      [](const fs::path & d) {
        const auto     out = Read<LabelImage>(d / "out.nrrd");
        // The middle slice's disc has a radius near 3 mm: about pi 9 mm^2 / 0.01 mm^2 pixels.
        const double   middle = static_cast<double>(SliceCount(out.GetPointer(), 2));
        EXPECT_NEAR(middle, Pi * 900.0, 0.1 * Pi * 900.0);
        EXPECT_LT(SliceCount(out.GetPointer(), 1), SliceCount(out.GetPointer(), 2));
        EXPECT_LT(SliceCount(out.GetPointer(), 2), SliceCount(out.GetPointer(), 3));
        EXPECT_GT(fs::file_size(d / "s.vtk"), 1000u);
      } },
    // Headers announcing enormous images, and the memory limit.
    { "EnormousNrrdHeader",
      [](const fs::path & d) {
        WriteNrrd(d / "huge.nrrd", "type: uchar\ndimension: 3\nsizes: 100000 100000 100000\n", 16);
      },
      "huge.nrrd out.nrrd",
      1,
      "announces 100000 x 100000 x 100000 voxels of unsigned_char: this run needs about",
      noCheck },
    { "HeaderAboveTheMemoryLimit",
      [](const fs::path & d) { WriteNrrd(d / "big.nrrd", "type: ushort\ndimension: 3\nsizes: 1024 1024 512\n", 16); },
      "big.nrrd out.nrrd --memory-limit 1000",
      1,
      // 2 GiB of image and output, and the program's own resident memory (more under the
      // sanitizers, with DCMTK and GDCM loaded): 2.0 or 2.1 GB.
      "announces 1024 x 1024 x 512 voxels of unsigned_short: this run needs about 2.{*} GB, above the memory limit of "
      "1000 MB (--memory-limit MB)",
      noCheck },
    { "RunAboveTheMemoryLimit",
      [](const fs::path & d) {
        // 24 annotated slices of 512 x 512: about 110 MB of correspondence fields, far above the
        // limit, in an image whose header check (the image and its output, 24 MB, plus the
        // program's resident memory: about 27 MB, 44 MB more under AddressSanitizer) stays well
        // below it, so that the filter's estimate is the one that refuses.
        auto           image = dgi::phantom::Rasterise(Shape::Sphere, { 512, 512, 48 }, { 0.25, 0.25, 2.0 });
        dgi::phantom::KeepEveryKthSlice(image.GetPointer(), 2, 2);
        Write(image.GetPointer(), d / "s.nrrd");
      },
      "s.nrrd out.nrrd --memory-limit 120",
      1,
      "correspondence fields",
      noCheck },
    { "SurfaceLatticeAboveTheMemoryLimit",
      [](const fs::path & d) {
        auto           image = dgi::phantom::Rasterise(Shape::Sphere, 128);
        dgi::phantom::KeepEveryKthSlice(image.GetPointer(), 2, 8);
        Write(image.GetPointer(), d / "s.nrrd");
      },
      // Refused for memory; which estimate crosses the limit depends on the program's own resident
      // memory (about 44 MB more under AddressSanitizer, where the run itself is refused first);
      // the filter case MemoryBudgetBelowTheSurfaceLattice checks the lattice's own refusal.
      "s.nrrd out.nrrd --surface s.vtk --memory-limit 60",
      1,
      "above the memory limit of 60.0 MB (--memory-limit MB)",
      noCheck },
    // Options: every option's out-of-range values.
    { "MemoryLimitNegative", sparse, "sparse.nrrd out.nrrd --memory-limit -5", 1, "--memory-limit must be", noCheck },
    { "MemoryLimitTooLarge",
      sparse,
      "sparse.nrrd out.nrrd --memory-limit 2000000000000",
      1,
      "--memory-limit must be",
      noCheck },
    { "MemoryLimitNotANumber", sparse, "sparse.nrrd out.nrrd --memory-limit lots", 1, "memory-limit", noCheck },
    { "SurfaceSpacingNaN",
      sparse,
      "sparse.nrrd out.nrrd --surface-spacing nan",
      1,
      "Couldn't read argument value from string 'nan' (Argument: (--surface-spacing))",
      noCheck },
    { "SurfaceSpacingInfinite",
      sparse,
      "sparse.nrrd out.nrrd --surface-spacing inf",
      1,
      "(Argument: (--surface-spacing))",
      noCheck },
    { "ThreadsAboveTheMaximum",
      sparse,
      "sparse.nrrd out.nrrd --threads 100000",
      1,
      "--threads must be between 1 and",
      noCheck },
    { "AxisMinusOne",
      sparse,
      "sparse.nrrd out.nrrd --axis -1",
      1,
      "--axis must be auto, 0, 1 or 2; got '-1'",
      noCheck },
    { "MethodEmpty", sparse, "sparse.nrrd out.nrrd --method ''", 1, "--method must be one of", noCheck },
    { "MethodWithoutAValue", sparse, "sparse.nrrd out.nrrd --method", 1, "method", noCheck },
    { "LabelZero", sparse, "sparse.nrrd out.nrrd --labels 0", 1, "label 0 is the background", noCheck },
    { "LabelNegativeInUnsignedChar",
      sparse,
      "sparse.nrrd out.nrrd --labels -1",
      1,
      "label -1 cannot occur in this image's pixel type",
      noCheck },
    { "LabelsWithAnEmptyItem",
      sparse,
      "sparse.nrrd out.nrrd --labels 1,,2",
      1,
      "--labels needs a comma-separated list of labels",
      noCheck },
    { "SliceNegative", sparse, "sparse.nrrd out.nrrd --axis 2 --slices -3,4", 1, "outside the image", noCheck },
    { "SlicesAlongAnAxisWithoutLabels",
      sparse,
      "sparse.nrrd out.nrrd --axis 2 --slices 0,29",
      1,
      "is absent from every annotated slice",
      noCheck },
    { "UnknownOptionWithAValue", sparse, "sparse.nrrd out.nrrd --frob=3", 1, "unknown option --frob", noCheck },
    { "UnknownShortOption", sparse, "sparse.nrrd out.nrrd -x", 1, "unknown option -x", noCheck },
    { "TooManyFiles", sparse, "sparse.nrrd out.nrrd more.nrrd", 1, "too many file arguments (3)", noCheck },
    // Outputs.
    { "OutputIsTheInputByAnotherPath",
      [](const fs::path & d) {
        WriteSparse(d);
        fs::create_directory(d / "sub");
      },
      "sparse.nrrd ./sub/../sparse.nrrd",
      1,
      "is the input file",
      noCheck },
    { "OutputIsALinkToTheInput",
      [](const fs::path & d) {
        WriteSparse(d);
        fs::create_symlink("sparse.nrrd", d / "link.nrrd");
      },
      "sparse.nrrd link.nrrd",
      1,
      "is the input file",
      noCheck },
    { "OutputIsAFolder",
      [](const fs::path & d) {
        WriteSparse(d);
        fs::create_directory(d / "out.nrrd");
      },
      "sparse.nrrd out.nrrd",
      1,
      "is a folder",
      noCheck },
    { "ReportInAMissingFolder",
      sparse,
      "sparse.nrrd out.nrrd --report none/r.json",
      1,
      "output folder does not exist: none",
      noCheck },
    // Oriented sections.
    { "SectionsCrossingAt70Degrees",
      [](const fs::path & d) { WriteSections(d, TwoPlanes(70.0)); },
      "--sections sections.txt --spacing 1 out.nrrd",
      1,
      "degrees apart; neighbouring oriented sections must be within 60 degrees",
      noCheck },
    { "SectionsNearlyParallel",
      [](const fs::path & d) {
        // Five planes 5 mm apart, each tilted 0.01 degrees more than the last.
        auto           planes = dgi::sections::ParallelStack({ { 20, 20, 20 } }, { { 0, 0, 1 } }, 5.0, 5, 44.0, 1.0);
        for (std::size_t k = 0; k < planes.size(); ++k)
        {
          const double a = 0.01 * Pi / 180.0 * static_cast<double>(k);
          planes[k].V = { { std::cos(a), 0.0, std::sin(a) } }; // U is along -y, V along x
        }
        WriteSections(d, planes);
      },
      "--sections sections.txt --spacing 1 out.nrrd",
      0,
      "",
      [](const fs::path & d) {
        const auto     counts = Histogram(Read<LabelImage>(d / "out.nrrd").GetPointer());
        // The phantom's sphere (radius 15 mm) between heights -10 and 10 mm: the frustums between
        // its circles hold 11730 mm^3, the voxels half a slice more at either end (measured 12236).
        ASSERT_EQ(counts.size(), 2u);
        EXPECT_NEAR(static_cast<double>(counts.at(1)), 11730.0, 800.0);
      } },
    { "SectionsOutsideTheReferenceGrid",
      [](const fs::path & d) {
        WriteSections(d, TwoPlanes(20.0));
        auto           far = LabelImage::New();
        far->SetRegions(LabelImage::SizeType{ { 10, 10, 10 } });
        far->SetOrigin(itk::Point<double, 3>(std::array<double, 3>{ { 500.0, 500.0, 500.0 } }.data()));
        far->Allocate(true);
        Write(far.GetPointer(), d / "far.nrrd");
      },
      "--sections sections.txt --reference far.nrrd out.nrrd",
      1,
      "do not overlap the output grid",
      noCheck },
    { "TruncatedSequence",
      [](const fs::path & d) {
        std::vector<LabelImage::Pointer>frames;
        for (const auto & p : TwoPlanes(20.0))
        {
          frames.push_back(dgi::sections::CutPhantom(Shape::Sphere, 40, 1.0, p));
        }
        dgi::sections::WriteTrackedSequence((d / "full.seq.mha").string(), frames);
        fs::resize_file(d / "full.seq.mha", fs::file_size(d / "full.seq.mha") - 500);
        fs::rename(d / "full.seq.mha", d / "t.seq.mha");
      },
      "--sections t.seq.mha --spacing 1 out.nrrd",
      1,
      "t.seq.mha",
      noCheck },
    { "SequenceWithoutFrames",
      [](const fs::path & d) {
        WriteText(d / "e.seq.mha",
                  "ObjectType = Image\nNDims = 3\nDimSize = 4 4 0\nElementType = MET_UCHAR\n"
                  "ElementDataFile = LOCAL\n");
      },
      "--sections e.seq.mha --spacing 1 out.nrrd",
      1,
      "e.seq.mha",
      noCheck },
    { "ContourOfTwoPoints",
      [](const fs::path & d) {
        WriteContour(d / "c.vtk", { { { 0, 0, 0 } }, { { 10, 0, 0 } } }, 1);
      },
      "--sections c.vtk --spacing 1 out.nrrd",
      1,
      "contour 0",
      noCheck },
    { "ContourWithANaNPoint",
      [](const fs::path & d) {
        WriteContour(
          d / "c.vtk", { { { 0, 0, 0 } }, { { 10, 0, 0 } }, { { 10, std::nan(""), 0 } }, { { 0, 10, 0 } } }, 1);
      },
      "--sections c.vtk --spacing 1 out.nrrd",
      1,
      "or one that is not a number",
      noCheck },
  };
  return cases;
}

class BadInputCli : public ::testing::TestWithParam<CliCase>
{
protected:
  void
  SetUp() override
  {
    dir = fs::temp_directory_path() / ("dgi-catalogue-" + std::to_string(getpid()) + "-" + GetParam().Name);
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void
  TearDown() override
  {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path dir;
};

struct CliRun
{
  int         Status;
  std::string Err;
};

CliRun
RunCli(const fs::path & dir, const std::string & args)
{
  const fs::path    err = fs::temp_directory_path() / ("dgi-catalogue-stderr-" + std::to_string(getpid()));
  const std::string command =
    "cd '" + dir.string() + "' && '" + DGI_CLI + "' " + args + " 2> '" + err.string() + "' > /dev/null";
  const int raw = std::system(command.c_str());
  CliRun    r{ WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, dgi::test::ReadFile(err) };
  fs::remove(err);
  return r;
}

TEST_P(BadInputCli, ExpectedOutcome)
{
  const CliCase & c = GetParam();
  c.Setup(dir);
  const auto   before = Snapshot(dir);
  const CliRun r = RunCli(dir, c.Arguments);
  EXPECT_EQ(r.Status, c.Status) << c.Arguments << "\nstderr: " << r.Err;
  auto after = Snapshot(dir);
  if (c.Status != 0)
  {
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << r.Err;
    EXPECT_EQ(r.Err.rfind("DiscGuidedInterpolation: error: ", 0), 0u) << r.Err;
    EXPECT_TRUE(HasFragments(r.Err, c.Message)) << "expected '" << c.Message << "' in: " << r.Err;
    EXPECT_EQ(after, before) << "a refusal left a file behind or changed an input";
  }
  else
  {
    // A run that succeeds may warn (Message: a fragment of its stderr).
    EXPECT_TRUE(HasFragments(r.Err, c.Message)) << "expected '" << c.Message << "' in: " << r.Err;
    // The inputs are unchanged; only new files appeared.
    for (const auto & [name, hash] : before)
    {
      ASSERT_TRUE(after.count(name)) << name << " disappeared";
      EXPECT_EQ(after[name], hash) << name << " was modified";
    }
    c.Check(dir);
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue,
                         BadInputCli,
                         ::testing::ValuesIn(CliCases()),
                         [](const ::testing::TestParamInfo<CliCase> & info) { return info.param.Name; });

/** Every image format, raw and compressed, attached and detached, cut at several points:
 * refused as truncated (ITK's NIfTI and MetaImage readers read such files without complaint). */
std::vector<CliCase>
TruncatedFileCases()
{
  struct Format
  {
    const char * Name;
    const char * File;     // the image as named on the command line
    const char * DataFile; // the file that is cut (the header itself when attached)
    bool         Compressed;
  };
  const Format formats[] = {
    { "Nifti", "t.nii", "t.nii", false },
    { "GzippedNifti", "t.nii.gz", "t.nii.gz", true },
    { "Nrrd", "t.nrrd", "t.nrrd", false },
    { "GzippedNrrd", "t.nrrd", "t.nrrd", true },
    { "DetachedNrrd", "t.nhdr", "t.raw", false },
    { "DetachedGzippedNrrd", "t.nhdr", "t.raw.gz", true },
    { "MetaImage", "t.mha", "t.mha", false },
    { "CompressedMetaImage", "t.mha", "t.mha", true },
    { "DetachedMetaImage", "t.mhd", "t.raw", false },
    { "DetachedCompressedMetaImage", "t.mhd", "t.zraw", true },
  };
  // Where the data file is cut: a fraction of its bytes kept, or (negative) bytes removed from its end.
  const std::pair<const char *, double> cuts[] = {
    { "AtAQuarter", 0.25 }, { "AtHalf", 0.5 }, { "AtNineTenths", 0.9 }, { "FourBytesShort", -4.0 }
  };
  std::vector<CliCase> cases;
  for (const Format & f : formats)
  {
    for (const auto & cut : cuts)
    {
      const Format format = f;
      const double keep = cut.second;
      cases.push_back({ std::string("Truncated") + f.Name + cut.first,
                        [format, keep](const fs::path & d) {
                          // Labels at random: compressed, the data are far longer than the header,
                          // so every cut falls in the data.
                          const auto   image = SparseSphere();
                          std::mt19937 random(7);
                          std::generate(image->GetBufferPointer(),
                                        image->GetBufferPointer() +
                                          image->GetLargestPossibleRegion().GetNumberOfPixels(),
                                        [&random] { return static_cast<unsigned char>(random() % 4); });
                          Write(image.GetPointer(), d / format.File, format.Compressed);
                          const fs::path data = d / format.DataFile;
                          const auto     size = fs::file_size(data);
                          fs::resize_file(data,
                                          keep < 0 ? size - static_cast<std::uintmax_t>(-keep)
                                                   : static_cast<std::uintmax_t>(keep * static_cast<double>(size)));
                        },
                        std::string(f.File) + " out.nrrd",
                        1,
                        std::string(f.File) + " is truncated or corrupt",
                        [](const fs::path &) {} });
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Truncated,
                         BadInputCli,
                         ::testing::ValuesIn(TruncatedFileCases()),
                         [](const ::testing::TestParamInfo<CliCase> & info) { return info.param.Name; });


TEST(BadInputCliPermissions, OutputInAReadOnlyFolder)
{
  const fs::path dir = fs::temp_directory_path() / ("dgi-catalogue-ro-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "ro");
  WriteSparse(dir);
  fs::permissions(dir / "ro",
                  fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                    fs::perms::others_read | fs::perms::others_exec);
  if (geteuid() == 0)
  {
    fs::permissions(dir / "ro", fs::perms::all);
    fs::remove_all(dir);
    GTEST_SKIP() << "running as root: a read-only folder is writable for root, so this case cannot be checked";
  }
  const auto   before = Snapshot(dir);
  const CliRun r = RunCli(dir, "sparse.nrrd ro/out.nrrd --report ro/r.json");
  EXPECT_EQ(r.Status, 1);
  EXPECT_NE(r.Err.find("output folder is not writable: ro"), std::string::npos) << r.Err;
  EXPECT_EQ(Snapshot(dir), before);
  fs::permissions(dir / "ro", fs::perms::all);
  fs::remove_all(dir);
}

// --- Interruption --------------------------------------------------------------------------

/** SIGINT or SIGTERM 0.3 s into a run (after the tool has installed its handler) with a surface and a report: exit
 * status 128 + signal, the one line "interrupted", and no new file (no output, no temporary folder). */
void
ExpectInterrupted(int signal)
{
  const fs::path dir = fs::temp_directory_path() / ("dgi-catalogue-signal-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto image = dgi::phantom::Rasterise(Shape::Sphere, 160);
  dgi::phantom::KeepEveryKthSlice(image.GetPointer(), 2, 8);
  Write(image.GetPointer(), dir / "s.nrrd");
  const auto     before = Snapshot(dir);
  const fs::path err = dir / ".." / ("dgi-catalogue-signal-err-" + std::to_string(getpid()));
  const pid_t    child = fork();
  ASSERT_GE(child, 0);
  if (child == 0)
  {
    if (chdir(dir.c_str()) != 0 || !freopen(err.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout))
    {
      _exit(99);
    }
    execl(
      DGI_CLI, DGI_CLI, "s.nrrd", "d.nrrd", "--surface", "s.vtk", "--report", "r.json", static_cast<char *>(nullptr));
    _exit(98);
  }
  // Wait until the tool catches the signal (its handler is installed once its libraries have
  // loaded, which can take longer than any fixed delay on a loaded machine), then into the run.
  const auto bit = 1ull << (signal - 1);
  for (int tries = 0; tries < 2000; ++tries)
  {
    std::ifstream      status("/proc/" + std::to_string(child) + "/status");
    std::string        line;
    unsigned long long caught = 0;
    while (std::getline(status, line))
    {
      if (line.rfind("SigCgt:", 0) == 0)
      {
        caught = std::stoull(line.substr(7), nullptr, 16);
      }
    }
    if (caught & bit)
    {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(child, signal);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
  EXPECT_EQ(dgi::test::ReadFile(err), "DiscGuidedInterpolation: interrupted\n");
  EXPECT_EQ(Snapshot(dir), before) << "an interrupted run left a file behind";
  fs::remove(err);
  fs::remove_all(dir);
}

TEST(Interruption, SigintExits130AndLeavesNoFile)
{
  ExpectInterrupted(SIGINT);
}

TEST(Interruption, SigtermExits143AndLeavesNoFile)
{
  ExpectInterrupted(SIGTERM);
}

// --- The filter ----------------------------------------------------------------------------

using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;

struct FilterCase
{
  std::string           Name;
  std::function<void()> Run;     // sets up and updates a filter; checks a result itself
  std::string           Message; // a fragment of the itk::ExceptionObject's description; empty: no exception
};

std::ostream &
operator<<(std::ostream & os, const FilterCase & c)
{
  return os << c.Name;
}

template <typename TImage>
typename TImage::Pointer
Interpolate(const TImage * input, std::function<void(itk::DiscGuidedInterpolationImageFilter<TImage> *)> configure = {})
{
  auto filter = itk::DiscGuidedInterpolationImageFilter<TImage>::New();
  filter->SetInput(input);
  if (configure)
  {
    configure(filter);
  }
  filter->Update();
  return filter->GetOutput();
}

LabelImage::Pointer
WithSpacing(double s0)
{
  auto image = SparseSphere();
  auto spacing = image->GetSpacing();
  spacing[0] = s0;
  image->SetSpacing(spacing); // ITK accepts any value here; the filter must refuse it
  return image;
}

std::vector<LabelImage::Pointer>
Sections(const std::vector<dgi::sections::PlaneGrid> & planes)
{
  std::vector<LabelImage::Pointer> sections;
  for (const auto & p : planes)
  {
    sections.push_back(dgi::sections::CutPhantom(Shape::Sphere, 40, 1.0, p));
  }
  return sections;
}

LabelImage::Pointer
InterpolateSections(const std::vector<LabelImage::Pointer> & sections,
                    const LabelImage *                       reference,
                    double                                   spacing = 0.0)
{
  auto filter = Filter::New();
  for (const auto & s : sections)
  {
    filter->AddSection(s);
  }
  filter->SetReferenceImage(reference);
  filter->SetOutputSpacing(spacing);
  filter->Update();
  return filter->GetOutput();
}

/** The estimate of a run without surfaces (budget 0: no refusal). */
itk::SizeValueType
EstimateWithoutSurfaces(const LabelImage * image)
{
  auto filter = Filter::New();
  filter->SetInput(image);
  filter->Update();
  return filter->GetEstimatedMemory();
}

std::vector<FilterCase>
FilterCases()
{
  return {
    { "ZeroSpacing", [] { Interpolate(WithSpacing(0.0).GetPointer()); }, "A spacing of 0 is not allowed" },
    { "NegativeSpacing", [] { Interpolate(WithSpacing(-0.9).GetPointer()); }, "axis 0 has -0.9" },
    // NaN and infinite spacing cannot reach the filter: ITK 5.2's Image::SetSpacing (and so every
    // reader) aborts the process in VNL on them. The command line refuses them from the header
    // (CommandLineGTest HeaderWithInvalidSpacingIsRefusedBeforeReading) and Python before
    // building the image (test_bad_input_catalogue.py, test_discinterp.py).
    { "ShearedDirection",
      [] {
        auto                      image = SparseSphere();
        LabelImage::DirectionType direction;
        direction.SetIdentity();
        direction[0][1] = 0.5; // axis 1 leans towards x: sheared (ITK itself refuses a singular matrix)
        image->SetDirection(direction);
        Interpolate(image.GetPointer());
      },
      "Image direction matrix is not orthonormal" },
    { "EverySliceAnnotatedIsReturnedUnchangedByEveryMethod",
      [] {
        const auto full = dgi::phantom::Rasterise(Shape::TwoBodiesTwoLabels, 32);
        for (const auto method : { Filter::MethodEnum::ShapeBased,
                                   Filter::MethodEnum::CentroidGuided,
                                   Filter::MethodEnum::DiscGuided1999,
                                   Filter::MethodEnum::DiscGuided,
                                   Filter::MethodEnum::DiscGuidedAligned })
        {
          // The kept distance function makes the update compute every section, which must give
          // the input back too (without it the update copies the input: nothing to interpolate).
          const auto out = Interpolate<LabelImage>(full, [method](Filter * f) {
            f->SetMethod(method);
            f->SetSliceAxis(2);
            f->KeepDistanceFunctionOn();
          });
          EXPECT_TRUE(SamePixels(out.GetPointer(), full.GetPointer())) << method;
        }
      },
      "" },
    { "LabelsAtThePixelTypesLimits",
      [] {
        const auto uc = Interpolate(SphereOfLabel<unsigned char>(255).GetPointer());
        EXPECT_GT(Histogram(uc.GetPointer())[255], 4000u);
        const auto us = Interpolate(SphereOfLabel<unsigned short>(65535, 1).GetPointer());
        EXPECT_GT(Histogram(us.GetPointer())[65535], 2000u);
        const auto sc = Interpolate(SphereOfLabel<signed char>(-128, 127).GetPointer());
        EXPECT_GT(Histogram(sc.GetPointer())[-128], 2000u);
        EXPECT_GT(Histogram(sc.GetPointer())[127], 2000u);
        const auto ll = Interpolate(SphereOfLabel<long long>(std::numeric_limits<long long>::min()).GetPointer());
        EXPECT_GT(Histogram(ll.GetPointer())[std::numeric_limits<long long>::min()], 4000u);
      },
      "" },
    { "MemoryBudgetBelowTheRun",
      [] {
        const auto sparse = SparseSphere();
        Interpolate<LabelImage>(sparse, [](Filter * f) { f->SetMemoryBudget(100000); });
      },
      "above the memory budget of 97.7 KB." },
    { "MemoryBudgetBelowTheSurfaceLattice",
      [] {
        const auto sparse = SparseSphere();
        const auto run = EstimateWithoutSurfaces(sparse);
        auto       filter = Filter::New();
        filter->SetInput(sparse);
        filter->KeepDistanceFunctionOn();
        filter->SetMemoryBudget(run + 1000);
        auto surfaces = itk::DiscGuidedInterpolationSurfaceFilter<LabelImage>::New();
        surfaces->SetInput(filter->GetOutput());
        surfaces->SetDistance(filter->GetDistanceOutput());
        surfaces->SetMemoryBudget(run + 1000);
        surfaces->Update();
      },
      "the surface lattice of label 1" },
    { "MemoryBudgetRefusalIsAMemoryAllocationError",
      [] {
        const auto sparse = SparseSphere();
        EXPECT_THROW(Interpolate<LabelImage>(sparse, [](Filter * f) { f->SetMemoryBudget(1); }),
                     itk::MemoryAllocationError);
      },
      "" },
    { "SectionsOutsideTheReferenceGrid",
      [] {
        auto far = LabelImage::New();
        far->SetRegions(LabelImage::SizeType{ { 10, 10, 10 } });
        far->SetOrigin(itk::Point<double, 3>(std::array<double, 3>{ { -500.0, 0.0, 0.0 } }.data()));
        InterpolateSections(Sections(TwoPlanes(20.0)), far);
      },
      "the oriented sections do not overlap the output grid" },
    { "SectionsCrossingAt65Degrees",
      [] { InterpolateSections(Sections(TwoPlanes(65.0)), nullptr, 1.0); },
      "degrees apart" },
    { "SectionsNearlyParallel",
      [] {
        auto planes = dgi::sections::ParallelStack({ { 20, 20, 20 } }, { { 0, 0, 1 } }, 5.0, 5, 44.0, 1.0);
        planes[2].V = { { std::cos(1e-7), 0.0, std::sin(1e-7) } }; // U is along -y; within rounding of parallel
        const auto out = InterpolateSections(Sections(planes), nullptr, 1.0);
        EXPECT_NEAR(static_cast<double>(Histogram(out.GetPointer())[1]), 11730.0, 800.0); // measured 12258
      },
      "" },
  };
}

class BadInputFilter : public ::testing::TestWithParam<FilterCase>
{};

TEST_P(BadInputFilter, ExpectedOutcome)
{
  const FilterCase & c = GetParam();
  if (c.Message.empty())
  {
    EXPECT_NO_THROW(c.Run());
    return;
  }
  try
  {
    c.Run();
    ADD_FAILURE() << "no exception; expected: " << c.Message;
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find(c.Message), std::string::npos) << e.GetDescription();
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue,
                         BadInputFilter,
                         ::testing::ValuesIn(FilterCases()),
                         [](const ::testing::TestParamInfo<FilterCase> & info) { return info.param.Name; });
} // namespace
