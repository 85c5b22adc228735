// DICOM RT structure sets in and out (issue 23): structure sets written from phantoms whose
// truth is exact (contours every 5 mm of spheres, an enclosing cylinder), read in every DICOM
// encoding, interpolated with ROI names, numbers and colours kept, overlapping structures in
// layers, written back out and read again; the real pydicom file; and the defects real structure
// sets carry, each refused with one line naming the ROI and the contour.
#include "dgiContourTracing.h"
#include "dgiStructureSetIO.h"
#include "dgiTestFiles.h"

#include "itkImage.h"
#include "itkGDCMImageIO.h"
#include "itkImageFileReader.h"
#include "itkImageSeriesWriter.h"
#include "itkMetaDataObject.h"
#include "itkVectorImage.h"
#include "itkImageRegionConstIteratorWithIndex.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmrt/drtstrct.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <sys/wait.h>

namespace fs = std::filesystem;

namespace
{
constexpr double Pi = 3.14159265358979323846;
using Image = itk::Image<unsigned short, 3>;

struct Sphere
{
  double Centre[3];
  double Radius;
};

/** Circles of the sphere on the axial planes z = centre + 5 k mm, 96 points each. */
std::vector<dgi::Contour3D>
SphereContours(const Sphere & s)
{
  std::vector<dgi::Contour3D> contours;
  for (int k = -10; k <= 10; ++k)
  {
    const double h = 5.0 * k;
    if (std::abs(h) >= s.Radius)
    {
      continue;
    }
    const double   r = std::sqrt(s.Radius * s.Radius - h * h);
    dgi::Contour3D c;
    for (int a = 0; a < 96; ++a)
    {
      c.push_back(
        { s.Centre[0] + r * std::cos(2 * Pi * a / 96), s.Centre[1] + r * std::sin(2 * Pi * a / 96), s.Centre[2] + h });
    }
    contours.push_back(c);
  }
  return contours;
}

/** A structure of the phantom set. */
dgi::StructureContours
Structure(const std::string &         number,
          const std::string &         name,
          std::array<double, 3>       colour,
          std::vector<dgi::Contour3D> contours)
{
  dgi::StructureContours s;
  s.Structure.Id = number;
  s.Structure.Name = name;
  s.Structure.Colour = colour;
  s.Structure.HasColour = true;
  s.Structure.Fields["RTROIInterpretedType"] = "ORGAN";
  s.Contours = std::move(contours);
  return s;
}

const Sphere Left{ { -20.0, 0.0, 0.0 }, 16.0 }, Right{ { 20.0, 0.0, 0.0 }, 12.0 };

/** The phantom set: two spheres (ROI numbers 7 and 3, on the same planes) and, first, a body
 * cylinder of radius 45 around both from z = -15 to 15 that overlaps them. */
std::vector<dgi::StructureContours>
PhantomStructures(bool body)
{
  std::vector<dgi::StructureContours> structures;
  if (body)
  {
    std::vector<dgi::Contour3D> cylinder;
    for (int k = -3; k <= 3; ++k)
    {
      dgi::Contour3D c;
      for (int a = 0; a < 96; ++a)
      {
        c.push_back({ 45.0 * std::cos(2 * Pi * a / 96), 45.0 * std::sin(2 * Pi * a / 96), 5.0 * k });
      }
      cylinder.push_back(c);
    }
    structures.push_back(Structure("1", "Body", { 0.9, 0.7, 0.5 }, cylinder));
    structures.back().Structure.Fields["RTROIInterpretedType"] = "EXTERNAL";
  }
  structures.push_back(Structure("7", "Left lung", { 1.0, 0.0, 0.0 }, SphereContours(Left)));
  structures.push_back(Structure("3", "Heart", { 0.0, 0.5, 1.0 }, SphereContours(Right)));
  return structures;
}

std::map<std::string, std::string>
PhantomSource()
{
  return { { "PatientName", "Phantom^Spheres" },
           { "PatientID", "DGI-0001" },
           { "StudyInstanceUID", "1.2.826.0.1.3680043.9.7433.1.1" },
           { "FrameOfReferenceUID", "1.2.826.0.1.3680043.9.7433.1.2" },
           { "ReferencedStudySOPInstanceUID", "1.2.826.0.1.3680043.9.7433.1.1" },
           { "ReferencedSeriesInstanceUID", "1.2.826.0.1.3680043.9.7433.1.3" } };
}

struct Result
{
  int         Status;
  std::string Err;
};

class StructureSets : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir = fs::temp_directory_path() / ("dgi-rt-" + std::to_string(::getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void
  TearDown() override
  {
    if (!std::getenv("DGI_KEEP_TEST_FILES")) // set it to look at a failed test's files
    {
      fs::remove_all(dir);
    }
  }
  Result
  Run(const std::string & args) const
  {
    const fs::path    err = dir / "stderr.txt";
    const std::string command = "cd " + dgi::test::ShellQuote(dir.string()) + " && " + dgi::test::ShellQuote(DGI_CLI) +
                                " " + args + " 2> stderr.txt > /dev/null";
    const int raw = std::system(command.c_str());
    Result    r{ WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, dgi::test::ReadFile(err) };
    fs::remove(err);
    return r;
  }
  nlohmann::json
  Report(const std::string & name) const
  {
    std::ifstream in(dir / name);
    return nlohmann::json::parse(in);
  }
  fs::path dir;
};

/** The voxels of `label` in the image, and the Dice coefficient against the truth predicate. */
double
Dice(const Image * image, unsigned short label, const std::function<bool(const Image::PointType &)> & truth)
{
  std::size_t                                   both = 0, a = 0, b = 0;
  itk::ImageRegionConstIteratorWithIndex<Image> it(image, image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    Image::PointType p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const bool in = it.Get() == label, t = truth(p);
    both += in && t;
    a += in;
    b += t;
  }
  return a + b == 0 ? 1.0 : 2.0 * static_cast<double>(both) / static_cast<double>(a + b);
}

std::function<bool(const Image::PointType &)>
InSphere(const Sphere & s, double zmin, double zmax)
{
  return [s, zmin, zmax](const Image::PointType & p) {
    const double dx = p[0] - s.Centre[0], dy = p[1] - s.Centre[1], dz = p[2] - s.Centre[2];
    return p[2] >= zmin && p[2] <= zmax && dx * dx + dy * dy + dz * dz <= s.Radius * s.Radius;
  };
}
} // namespace

TEST_F(StructureSets, PhantomSpheresInterpolatedWithTheirNames)
{
  dgi::WriteStructureSet((dir / "rt.dcm").string(), PhantomSource(), PhantomStructures(false));
  ASSERT_EQ(Run("--sections rt.dcm --spacing 1 out.nrrd --report report.json").Status, 0);
  const auto report = Report("report.json");
  ASSERT_EQ(report["labels"].size(), 2u);
  EXPECT_EQ(report["labels"][0]["name"], "Left lung");
  EXPECT_EQ(report["labels"][0]["id"], "7");
  EXPECT_EQ(report["labels"][0]["label"], 1);
  EXPECT_EQ(report["labels"][1]["name"], "Heart");
  EXPECT_EQ(report["labels"][1]["colour"][2], 1.0);
  EXPECT_FALSE(report.contains("layers")); // the spheres do not overlap: one layer
  const auto out = itk::ReadImage<Image>((dir / "out.nrrd").string());
  // The truth: each sphere between its outermost contour planes (the dense map ends there).
  const double left = Dice(out, 1, InSphere(Left, -15.0, 15.0)), right = Dice(out, 2, InSphere(Right, -10.0, 10.0));
  EXPECT_GT(left, 0.95) << left;
  EXPECT_GT(right, 0.93) << right;
}

TEST_F(StructureSets, EveryEncodingReadsTheSame)
{
  dgi::WriteStructureSet((dir / "explicit.dcm").string(), PhantomSource(), PhantomStructures(false));
  dgi::WriteStructureSet((dir / "implicit.dcm").string(), PhantomSource(), PhantomStructures(false), { true, true });
  dgi::WriteStructureSet((dir / "bare.dcm").string(), PhantomSource(), PhantomStructures(false), { true, false });
  dgi::WriteStructureSet(
    (dir / "bare-explicit.dcm").string(), PhantomSource(), PhantomStructures(false), { false, false });
  ASSERT_EQ(Run("--sections explicit.dcm --spacing 1.5 a.nrrd").Status, 0);
  const auto a = itk::ReadImage<Image>((dir / "a.nrrd").string());
  for (const char * name : { "implicit", "bare", "bare-explicit" })
  {
    ASSERT_EQ(Run(std::string("--sections ") + name + ".dcm --spacing 1.5 b.nrrd").Status, 0) << name;
    const auto b = itk::ReadImage<Image>((dir / "b.nrrd").string());
    ASSERT_EQ(a->GetLargestPossibleRegion(), b->GetLargestPossibleRegion()) << name;
    EXPECT_TRUE(std::equal(a->GetBufferPointer(),
                           a->GetBufferPointer() + a->GetLargestPossibleRegion().GetNumberOfPixels(),
                           b->GetBufferPointer()))
      << name;
  }
  // The file without a meta header: recognised by its extension, its SOP class read from the data set.
  DcmFileFormat check;
  ASSERT_TRUE(
    check.loadFile((dir / "bare.dcm").c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_autoDetect).good());
  EXPECT_EQ(check.getDataset()->getOriginalXfer(), EXS_LittleEndianImplicit);
}

TEST_F(StructureSets, OverlappingStructuresInLayersAndBackOut)
{
  dgi::WriteStructureSet((dir / "rt.dcm").string(), PhantomSource(), PhantomStructures(true));
  ASSERT_EQ(
    Run("--sections rt.dcm --spacing 1 out.nrrd --report report.json --rtstruct-out interpolated.dcm --surface s.vtk")
      .Status,
    0);
  const auto report = Report("report.json");
  EXPECT_EQ(report["layers"], 2);
  ASSERT_EQ(report["labels"].size(), 3u);
  EXPECT_EQ(report["labels"][0]["name"], "Body");
  EXPECT_EQ(report["labels"][0]["layer"], 0);
  EXPECT_EQ(report["labels"][1]["layer"], 1);
  // The body keeps its own volume (a cylinder of radius 45 from z = -15 to 15), organs inside it.
  const double body = report["labels"][0]["voxel_volume_mm3"], cylinder = Pi * 45.0 * 45.0 * 31.0;
  EXPECT_NEAR(body, cylinder, 0.02 * cylinder);
  EXPECT_TRUE(report["labels"][0]["closed_manifold"]);
  // The dense map: the organs (the later layer) over the body.
  const auto out = itk::ReadImage<Image>((dir / "out.nrrd").string());
  EXPECT_GT(Dice(out, 2, InSphere(Left, -15.0, 15.0)), 0.95);
  // As a Slicer segmentation: the ROIs as named segments, the layers kept apart.
  ASSERT_EQ(Run("--sections rt.dcm --spacing 1 out.seg.nrrd").Status, 0);
  auto segReader = itk::ImageFileReader<itk::VectorImage<unsigned short, 3>>::New();
  segReader->SetFileName((dir / "out.seg.nrrd").string());
  segReader->Update();
  EXPECT_EQ(segReader->GetOutput()->GetNumberOfComponentsPerPixel(), 2u);
  std::string segmentName, segmentLayer;
  itk::ExposeMetaData<std::string>(segReader->GetMetaDataDictionary(), "Segment1_Name", segmentName);
  itk::ExposeMetaData<std::string>(segReader->GetMetaDataDictionary(), "Segment1_Layer", segmentLayer);
  EXPECT_EQ(segmentName, "Left lung");
  EXPECT_EQ(segmentLayer, "1");
  // The structure set out: valid for DCMTK's RT module (dcmrt), same ROIs, frame of reference and
  // patient, a new instance.
  DcmFileFormat file;
  ASSERT_TRUE(file.loadFile((dir / "interpolated.dcm").c_str()).good());
  DRTStructureSetIOD iod;
  ASSERT_TRUE(iod.read(*file.getDataset()).good());
  EXPECT_TRUE(iod.isValid());
  OFString value;
  file.getDataset()->findAndGetOFString(DCM_PatientID, value);
  EXPECT_EQ(std::string(value.c_str()), "DGI-0001");
  file.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, value);
  EXPECT_NE(std::string(value.c_str()), "");
  const dgi::StructureSet back = dgi::ReadStructureSet((dir / "interpolated.dcm").string(), 1.0, false);
  ASSERT_EQ(back.Structures.size(), 3u);
  EXPECT_EQ(back.Structures[1].Name, "Left lung");
  EXPECT_EQ(back.Structures[1].Id, "7");
  EXPECT_EQ(back.Structures[2].Colour[2], 1.0);
  EXPECT_EQ(back.Source.at("FrameOfReferenceUID"), "1.2.826.0.1.3680043.9.7433.1.2");
  EXPECT_EQ(back.Structures[0].Fields.at("RTROIInterpretedType"), "EXTERNAL");
  // Contours on every slice of the output grid (31 planes of the body, not the 7 drawn), and
  // read back they give the dense map's labels on those planes: each voxel centre inside a
  // structure's contours (even-odd) where the map holds it (the body: where the map holds any
  // label, the organs lying inside it).
  EXPECT_EQ(back.Sections.size(), 31u);
  std::size_t voxels = 0, disagree = 0;
  for (const auto & section : back.Sections)
  {
    itk::ImageRegionConstIteratorWithIndex<Image> it(out, out->GetLargestPossibleRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      Image::PointType p;
      out->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      double r[3], off = 0.0, u = 0.0, v = 0.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        r[d] = p[d] - section.Origin[d];
        u += r[d] * section.U[d];
        v += r[d] * section.V[d];
      }
      off = r[0] * (section.U[1] * section.V[2] - section.U[2] * section.V[1]) +
            r[1] * (section.U[2] * section.V[0] - section.U[0] * section.V[2]) +
            r[2] * (section.U[0] * section.V[1] - section.U[1] * section.V[0]);
      if (std::abs(off) > 0.25)
      {
        continue; // another plane
      }
      for (unsigned long label = 1; label <= 3; ++label)
      {
        bool inside = false;
        for (std::size_t c = 0; c < section.Contours.size(); ++c)
        {
          const auto & poly = section.Contours[c];
          for (std::size_t a = 0, b = poly.size() - 1; a < poly.size() && section.Labels[c] == label; b = a++)
          {
            if ((poly[a][1] > v) != (poly[b][1] > v) &&
                u < (poly[b][0] - poly[a][0]) * (v - poly[a][1]) / (poly[b][1] - poly[a][1]) + poly[a][0])
            {
              inside = !inside;
            }
          }
        }
        const bool inMap = label == 1 ? it.Get() != 0 : it.Get() == label;
        voxels += inMap;
        disagree += inMap != inside;
      }
    }
  }
  EXPECT_GT(voxels, 200000u);
  EXPECT_LT(static_cast<double>(disagree), 0.0005 * static_cast<double>(voxels)) << disagree << " of " << voxels;
  // Interpolated again from those contours (rasterised on the sections' own pixel grids, then
  // resampled onto the same output grid), the volumes stay within 2%.
  ASSERT_EQ(Run("--sections interpolated.dcm --reference out.nrrd again.nrrd --report again.json").Status, 0);
  const auto again = Report("again.json");
  for (int l = 0; l < 3; ++l)
  {
    const double first = report["labels"][l]["voxels"], second = again["labels"][l]["voxels"];
    EXPECT_NEAR(second, first, 0.02 * first) << report["labels"][l]["name"];
  }
}

TEST_F(StructureSets, RealFileWithPointRois)
{
  const std::string file = std::string(DGI_TEST_DATA_DIR) + "/pydicom-rtstruct.dcm";
  const Result      r = Run("--sections " + dgi::test::ShellQuote(file) + " --spacing 2 out.nrrd --report r.json");
  ASSERT_EQ(r.Status, 0) << r.Err;
  EXPECT_NE(r.Err.find("ROI 'Isocenter 1' (number 2): 1 POINT contour left out"), std::string::npos) << r.Err;
  const auto report = Report("r.json");
  ASSERT_EQ(report["labels"].size(), 1u);
  EXPECT_EQ(report["labels"][0]["name"], "patient");
  EXPECT_EQ(report["section_order"].size(), 3u);
  // 400 x 300 mm outlines 10 mm apart from z = -200 to -180, the dense map half a voxel beyond.
  const double volume = report["labels"][0]["voxel_volume_mm3"], box = 400.0 * 300.0 * 22.0;
  EXPECT_NEAR(volume, box, 0.02 * box);
  // --labels takes ROI names.
  EXPECT_EQ(Run("--sections " + dgi::test::ShellQuote(file) + " --spacing 2 --labels patient named.nrrd").Status, 0);
  const Result unknown = Run("--sections " + dgi::test::ShellQuote(file) + " --spacing 2 --labels liver no.nrrd");
  EXPECT_EQ(unknown.Status, 1);
  EXPECT_NE(unknown.Err.find("no structure named or numbered 'liver' (it has 1 'patient')"), std::string::npos)
    << unknown.Err;
}

namespace
{
/** The phantom set with one edit of its data set (DCMTK), written as `name`. */
void
WriteEdited(const fs::path & path, const std::function<void(DcmDataset *)> & edit)
{
  const fs::path plain = path.string() + ".plain.dcm";
  dgi::WriteStructureSet(plain.string(), PhantomSource(), PhantomStructures(false));
  DcmFileFormat file;
  ASSERT_TRUE(file.loadFile(plain.c_str()).good());
  edit(file.getDataset());
  ASSERT_TRUE(file.saveFile(path.c_str(), EXS_LittleEndianExplicit).good());
  fs::remove(plain);
}

/** Item `k` of ROI `roi`'s ContourSequence. */
DcmItem *
ContourItem(DcmDataset * data, int roi, int k)
{
  DcmItem * roiItem = nullptr;
  data->findAndGetSequenceItem(DCM_ROIContourSequence, roiItem, roi);
  DcmItem * contour = nullptr;
  roiItem->findAndGetSequenceItem(DCM_ContourSequence, contour, k);
  return contour;
}

std::string
FirstPoints(DcmItem * contour, std::size_t numbers)
{
  OFString data;
  contour->findAndGetOFStringArray(DCM_ContourData, data);
  std::string text(data.c_str()), kept;
  std::size_t at = 0;
  for (std::size_t n = 0; n < numbers; ++n)
  {
    const std::size_t next = text.find('\\', at);
    kept += (n ? "\\" : "") + text.substr(at, next - at);
    at = next + 1;
  }
  return kept;
}

struct BadCase
{
  std::string                       Name;
  std::function<void(DcmDataset *)> Edit;
  std::string                       Message;
};
} // namespace

// The defects real structure sets carry, and files that are not what they claim: one line,
// exit status 1, nothing written. --skip-invalid-contours leaves a defective contour out instead.
TEST_F(StructureSets, DefectsAreRefusedWithTheRoiAndContour)
{
  const std::vector<BadCase> cases = {
    { "no-contours",
      [](DcmDataset * d) { delete d->remove(DCM_ROIContourSequence); },
      "holds no CLOSED_PLANAR contour" },
    { "points-only",
      [](DcmDataset * d) {
        for (int roi = 0; roi < 2; ++roi)
        {
          for (int k = 0; ContourItem(d, roi, k); ++k)
          {
            ContourItem(d, roi, k)->putAndInsertString(DCM_ContourGeometricType, "POINT");
          }
        }
      },
      "holds no CLOSED_PLANAR contour" },
    { "ct-image",
      [](DcmDataset * d) { d->putAndInsertString(DCM_SOPClassUID, UID_CTImageStorage); },
      "is a DICOM CTImageStorage file, not an RT structure set" },
    { "two-points",
      [](DcmDataset * d) {
        DcmItem *            c = ContourItem(d, 0, 2);
        c->putAndInsertString(DCM_ContourData, FirstPoints(c, 6).c_str());
        c->putAndInsertString(DCM_NumberOfContourPoints, "2");
      },
      "ROI 'Left lung' (number 7), contour 2 has 2 points; a closed planar contour needs at least three" },
    { "not-triples",
      [](DcmDataset * d) {
        ContourItem(d, 1, 0)->putAndInsertString(DCM_ContourData, FirstPoints(ContourItem(d, 1, 0), 7).c_str());
      },
      "ROI 'Heart' (number 3), contour 0: its ContourData hold 7 numbers, not three a point" },
    { "huge-count",
      [](DcmDataset * d) { ContourItem(d, 0, 1)->putAndInsertString(DCM_NumberOfContourPoints, "2147483648"); },
      "contour 1: NumberOfContourPoints is 2147483648 but its ContourData hold 96 points" },
    { "thirteen-planes",
      [](DcmDataset * d) {
        // A CLOSED_PLANAR contour whose points climb through 13 planes 1 mm apart.
        std::string          values;
        for (int a = 0; a < 13; ++a)
        {
          values += (a ? "\\" : "") + std::to_string(10.0 * std::cos(2 * Pi * a / 13)) + "\\" +
                    std::to_string(10.0 * std::sin(2 * Pi * a / 13)) + "\\" + std::to_string(1.0 * a);
        }
        ContourItem(d, 0, 3)->putAndInsertString(DCM_ContourData, values.c_str());
        ContourItem(d, 0, 3)->putAndInsertString(DCM_NumberOfContourPoints, "13");
      },
      "ROI 'Left lung' (number 7), contour 3 is not planar" },
    { "undeclared-roi",
      [](DcmDataset * d) {
        DcmItem *            roi = nullptr;
        d->findAndGetSequenceItem(DCM_ROIContourSequence, roi, 1);
        roi->putAndInsertString(DCM_ReferencedROINumber, "99");
      },
      "ROIContourSequence item 1 refers to ROI number '99', which the StructureSetROISequence does not declare" },
  };
  for (const BadCase & c : cases)
  {
    WriteEdited(dir / (c.Name + ".dcm"), c.Edit);
    const Result r = Run("--sections " + c.Name + ".dcm --spacing 1 out.nrrd --report r.json --rtstruct-out o.dcm");
    EXPECT_EQ(r.Status, 1) << c.Name;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << c.Name << ": " << r.Err;
    EXPECT_NE(r.Err.find(c.Message), std::string::npos) << c.Name << ": " << r.Err;
    for (const char * output : { "out.nrrd", "r.json", "o.dcm" })
    {
      EXPECT_FALSE(fs::exists(dir / output)) << c.Name << " left " << output;
    }
  }
  // A broken sequence (the file cut inside the ROI contours) and a file that is not DICOM.
  dgi::WriteStructureSet((dir / "full.dcm").string(), PhantomSource(), PhantomStructures(false));
  const std::string bytes = dgi::test::ReadFile(dir / "full.dcm");
  std::ofstream((dir / "cut.dcm").string(), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream((dir / "text.dcm").string()) << "not a DICOM file\n";
  for (const char * name : { "cut.dcm", "text.dcm" })
  {
    const Result r = Run(std::string("--sections ") + name + " --spacing 1 out.nrrd");
    EXPECT_EQ(r.Status, 1) << name;
    EXPECT_EQ(std::count(r.Err.begin(), r.Err.end(), '\n'), 1) << r.Err;
    EXPECT_NE(r.Err.find(std::string("cannot read ") + name + " as DICOM"), std::string::npos) << r.Err;
    EXPECT_FALSE(fs::exists(dir / "out.nrrd"));
  }
  // Skipped on request, with a note naming them; the rest interpolated.
  const Result skipped = Run("--sections two-points.dcm --spacing 1 --skip-invalid-contours out.nrrd");
  EXPECT_EQ(skipped.Status, 0) << skipped.Err;
  EXPECT_NE(skipped.Err.find("note: skipped two-points.dcm: ROI 'Left lung' (number 7), contour 2 has 2 points"),
            std::string::npos)
    << skipped.Err;
  EXPECT_TRUE(fs::exists(dir / "out.nrrd"));
}

namespace
{
/** A CT series of 2-D DICOM files (ITK's GDCM writer, one file a slice with its position), in
 * the study, series and frame of reference the phantom set references (or another frame). */
void
WriteCtSeries(const fs::path & folder, const std::string & frame)
{
  using Volume = itk::Image<short, 3>;
  using Slice = itk::Image<short, 2>;
  auto volume = Volume::New();
  volume->SetRegions(Volume::SizeType{ { 48, 40, 12 } });
  const double spacing[3] = { 2.0, 2.5, 3.0 }, origin[3] = { -47.0, -50.0, -16.5 };
  volume->SetSpacing(spacing);
  volume->SetOrigin(origin);
  volume->Allocate(true);
  fs::create_directories(folder);
  auto io = itk::GDCMImageIO::New();
  io->KeepOriginalUIDOn();
  auto writer = itk::ImageSeriesWriter<Volume, Slice>::New();
  writer->SetInput(volume);
  writer->SetImageIO(io);
  std::vector<std::string>                                   files;
  itk::ImageSeriesWriter<Volume, Slice>::DictionaryArrayType dictionaries;
  std::vector<itk::MetaDataDictionary>                       storage(12);
  for (unsigned int k = 0; k < 12; ++k)
  {
    itk::MetaDataDictionary & d = storage[k];
    itk::EncapsulateMetaData<std::string>(d, "0008|0060", "CT");
    itk::EncapsulateMetaData<std::string>(d, "0008|0016", "1.2.840.10008.5.1.4.1.1.2");
    itk::EncapsulateMetaData<std::string>(d, "0008|0018", "1.2.826.0.1.3680043.9.7433.1.4." + std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(d, "0020|000d", "1.2.826.0.1.3680043.9.7433.1.1");
    itk::EncapsulateMetaData<std::string>(d, "0020|000e", "1.2.826.0.1.3680043.9.7433.1.3");
    itk::EncapsulateMetaData<std::string>(d, "0020|0052", frame);
    itk::EncapsulateMetaData<std::string>(d, "0020|0013", std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(d, "0020|0037", "1\\0\\0\\0\\1\\0");
    itk::EncapsulateMetaData<std::string>(d,
                                          "0020|0032",
                                          std::to_string(origin[0]) + "\\" + std::to_string(origin[1]) + "\\" +
                                            std::to_string(origin[2] + spacing[2] * k));
    itk::EncapsulateMetaData<std::string>(d, "0028|0030", "2.5\\2");
    itk::EncapsulateMetaData<std::string>(d, "0018|0050", "3");
    itk::EncapsulateMetaData<std::string>(d, "0028|0004", "MONOCHROME2");
    dictionaries.push_back(&d);
    files.push_back((folder / ("ct" + std::to_string(k) + ".dcm")).string());
  }
  writer->SetFileNames(files);
  writer->SetMetaDataDictionaryArray(&dictionaries);
  writer->Update();
}
} // namespace

// The output grid from the CT series the structures were drawn on: a folder, read with ITK's
// GDCM reader; a series in another frame of reference is refused.
TEST_F(StructureSets, ReferenceGridFromACtSeriesFolder)
{
  dgi::WriteStructureSet((dir / "rt.dcm").string(), PhantomSource(), PhantomStructures(false));
  WriteCtSeries(dir / "ct", PhantomSource().at("FrameOfReferenceUID"));
  const Result r = Run("--sections rt.dcm --reference ct out.nrrd --report r.json");
  ASSERT_EQ(r.Status, 0) << r.Err;
  const auto out = itk::ReadImage<Image>((dir / "out.nrrd").string());
  EXPECT_EQ(out->GetLargestPossibleRegion().GetSize(), (Image::SizeType{ { 48, 40, 12 } }));
  EXPECT_NEAR(out->GetSpacing()[0], 2.0, 1e-6);
  EXPECT_NEAR(out->GetSpacing()[1], 2.5, 1e-6);
  EXPECT_NEAR(out->GetSpacing()[2], 3.0, 1e-6);
  EXPECT_NEAR(out->GetOrigin()[2], -16.5, 1e-4);
  const auto   report = Report("r.json");
  const double left = report["labels"][0]["voxel_volume_mm3"], sphere = 4.0 / 3.0 * Pi * 16.0 * 16.0 * 16.0;
  EXPECT_NEAR(left, 0.93 * sphere, 0.08 * sphere); // the sphere between z = -15 and 15, on a coarse grid
  // The structure set out references the CT images: all of them in the referenced series, and
  // each contour the image in its plane.
  const Result onCt = Run("--sections rt.dcm --reference ct out2.nrrd --rtstruct-out onct.dcm");
  ASSERT_EQ(onCt.Status, 0) << onCt.Err;
  DcmFileFormat file;
  ASSERT_TRUE(file.loadFile((dir / "onct.dcm").c_str()).good());
  DcmItem * item = nullptr;
  ASSERT_TRUE(file.getDataset()->findAndGetSequenceItem(DCM_ReferencedFrameOfReferenceSequence, item, 0).good());
  ASSERT_TRUE(item->findAndGetSequenceItem(DCM_RTReferencedStudySequence, item, 0).good());
  ASSERT_TRUE(item->findAndGetSequenceItem(DCM_RTReferencedSeriesSequence, item, 0).good());
  OFString series;
  item->findAndGetOFString(DCM_SeriesInstanceUID, series);
  EXPECT_EQ(std::string(series.c_str()), "1.2.826.0.1.3680043.9.7433.1.3");
  DcmSequenceOfItems * images = nullptr;
  ASSERT_TRUE(item->findAndGetSequence(DCM_ContourImageSequence, images).good());
  EXPECT_EQ(images->card(), 12u);
  DcmItem * roi = nullptr;
  ASSERT_TRUE(file.getDataset()->findAndGetSequenceItem(DCM_ROIContourSequence, roi, 0).good());
  DcmSequenceOfItems * contours = nullptr;
  ASSERT_TRUE(roi->findAndGetSequence(DCM_ContourSequence, contours).good());
  ASSERT_GT(contours->card(), 5u);
  for (unsigned long c = 0; c < contours->card(); ++c)
  {
    Float64 z = 0.0;
    contours->getItem(c)->findAndGetFloat64(DCM_ContourData, z, 2);
    DcmItem * image = nullptr;
    ASSERT_TRUE(contours->getItem(c)->findAndGetSequenceItem(DCM_ContourImageSequence, image, 0).good()) << c;
    OFString uid;
    image->findAndGetOFString(DCM_ReferencedSOPInstanceUID, uid);
    EXPECT_EQ(std::string(uid.c_str()),
              "1.2.826.0.1.3680043.9.7433.1.4." + std::to_string(std::lround((z + 16.5) / 3.0) + 1))
      << "contour " << c << " at z " << z;
  }
  WriteCtSeries(dir / "other", "1.2.826.0.1.3680043.9.7433.9.9");
  const Result other = Run("--sections rt.dcm --reference other o.nrrd");
  EXPECT_EQ(other.Status, 1);
  EXPECT_NE(other.Err.find("they are not in one patient coordinate system"), std::string::npos) << other.Err;
  fs::create_directories(dir / "empty");
  const Result empty = Run("--sections rt.dcm --reference empty o.nrrd");
  EXPECT_EQ(empty.Status, 1);
  EXPECT_NE(empty.Err.find("holds no DICOM image series"), std::string::npos) << empty.Err;
}

// Contours on tilted planes (a structure set drawn on an oblique reformat): the output grid's
// axes are LPS, so the structure set out is traced on planes across the contours' normal, every
// --contour-spacing mm; read back, it gives the same volume.
TEST_F(StructureSets, TiltedPlanesTracedAcrossTheirNormal)
{
  const double                c = std::cos(0.35), s = std::sin(0.35);
  std::vector<dgi::Contour3D> tilted;
  for (int k = -2; k <= 2; ++k)
  {
    const double   h = 5.0 * k, r = std::sqrt(144.0 - h * h);
    dgi::Contour3D contour;
    for (int a = 0; a < 72; ++a)
    {
      const double x = r * std::cos(2 * Pi * a / 72), y = r * std::sin(2 * Pi * a / 72);
      contour.push_back({ x, c * y - s * h, s * y + c * h });
    }
    tilted.push_back(contour);
  }
  dgi::WriteStructureSet(
    (dir / "tilted.dcm").string(), PhantomSource(), { Structure("4", "Ball", { 1, 1, 0 }, tilted) });
  ASSERT_EQ(
    Run("--sections tilted.dcm --spacing 1 out.nrrd --report r.json --rtstruct-out back.dcm --contour-spacing 2")
      .Status,
    0);
  const dgi::StructureSet back = dgi::ReadStructureSet((dir / "back.dcm").string(), 1.0, false);
  ASSERT_EQ(back.Structures.size(), 1u);
  // Planes 2 mm apart across the 20 mm the contours span (5 drawn, about 10 traced).
  EXPECT_GE(back.Sections.size(), 9u);
  EXPECT_LE(back.Sections.size(), 12u);
  const auto & first = back.Sections.front();
  const double nz = first.U[0] * first.V[1] - first.U[1] * first.V[0];
  EXPECT_NEAR(std::abs(nz), c, 1e-6); // the planes are the drawn planes' orientation
  ASSERT_EQ(Run("--sections back.dcm --reference out.nrrd again.nrrd --report again.json").Status, 0);
  const double first_volume = Report("r.json")["labels"][0]["voxel_volume_mm3"];
  const double again = Report("again.json")["labels"][0]["voxel_volume_mm3"];
  // The drawn contours cut a ball of radius 12 at heights -10..10: pi (2880 - 2000 / 3) mm^3.
  // The curvature term bends the first interpolation's chords between the 5 mm planes outwards
  // (6490 -> 6638, nearer the ball); between the traced planes, 2 mm apart, it is too small to
  // act, so the round trip keeps the linear blend's shortfall there: measured 6489 against
  // 6638 (2.2%; linear both times: 6434 against 6490).
  EXPECT_GT(first_volume, 0.94 * Pi * (2880.0 - 2000.0 / 3.0)); // measured 0.955 of it
  EXPECT_NEAR(again, first_volume, 0.025 * first_volume);
}
