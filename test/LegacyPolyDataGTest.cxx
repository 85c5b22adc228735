// The legacy VTK polydata parser (SlicerModule/dgiLegacyPolyData.h) and the contour reader on
// top of it: ASCII and BINARY, the cell layouts before 5.0 and of 5.1, attributes skipped or
// kept, and malformed files (a lying FIELD block, truncations, counts larger than the file),
// each an InputError naming the file, never a crash. Files written by VTK's own writer are
// compared with what VTK's reader makes of them.
#include "dgiContourIO.h"
#include "dgiImageIO.h"
#include "dgiLegacyPolyData.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkPolyDataWriter.h>
#include <vtkStringArray.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
std::string
Float(float f)
{
  std::uint32_t u = 0;
  std::memcpy(&u, &f, 4);
  return { static_cast<char>(u >> 24), static_cast<char>(u >> 16), static_cast<char>(u >> 8), static_cast<char>(u) };
}
std::string
Int32(std::int32_t v)
{
  const auto u = static_cast<std::uint32_t>(v);
  return { static_cast<char>(u >> 24), static_cast<char>(u >> 16), static_cast<char>(u >> 8), static_cast<char>(u) };
}
std::string
Int64(std::int64_t v)
{
  const auto u = static_cast<std::uint64_t>(v);
  return Int32(static_cast<std::int32_t>(u >> 32)) + Int32(static_cast<std::int32_t>(u & 0xffffffffu));
}

/** Expects InputError whose one-line message names the file and holds `part`. */
void
ExpectRefused(const std::string & text, const std::string & part, const std::string & name = "mem.vtk")
{
  try
  {
    dgi::ParseLegacyPolyData(text, name);
    ADD_FAILURE() << "accepted; expected: " << part;
  }
  catch (const dgi::InputError & e)
  {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(name + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(part), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

// Two squares, z = 0 and z = 4, as polylines (closed by repeating the first point).
const char * asciiPoints = "POINTS 8 float\n0 0 0 10 0 0 10 10 0 0 10 0\n0 0 4 8 0 4 8 8 4 0 8 4\n";

class LegacyPolyData : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir = fs::temp_directory_path() / ("dgi-legacy-" + std::to_string(getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void
  TearDown() override
  {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string
  Write(const std::string & name, const std::string & text) const
  {
    std::ofstream out(dir / name, std::ios::binary);
    out << text;
    return (dir / name).string();
  }
  fs::path dir;
};
} // namespace

TEST_F(LegacyPolyData, AsciiOldLayout)
{
  // Point data (skipped): two-component scalars with a named table, the table, 2-D texture
  // coordinates.
  const std::string good = std::string("# vtk DataFile Version 3.0\ncontours\nASCII\nDATASET POLYDATA\n") +
                           asciiPoints +
                           "VERTICES 1 2\n1 0\nLINES 2 12\n5 0 1 2 3 0\n5 4 5 6 7 4\n"
                           "POLYGONS 1 4\n3 0 1 2\nCELL_DATA 4\nSCALARS Label int 1\nLOOKUP_TABLE default\n9 3 5 9\n"
                           "POINT_DATA 8\nSCALARS s double 2\nLOOKUP_TABLE t\n1 2 1 2 1 2 1 2 1 2 1 2 1 2 1 2\n"
                           "LOOKUP_TABLE t 2\n0 0 0 1 1 1 1 1\n"
                           "TEXTURE_COORDINATES tc 2 float\n0 0 1 0 1 1 0 1 0 0 1 0 1 1 0 1\n";
  const auto d = dgi::ParseLegacyPolyData(good, "mem.vtk");
  ASSERT_EQ(d.Points.size(), 8u);
  EXPECT_EQ(d.Points[5][0], 8.0);
  EXPECT_EQ(d.Points[5][2], 4.0);
  EXPECT_EQ(d.Vertices.Count(), 1u);
  ASSERT_EQ(d.Lines.Count(), 2u);
  EXPECT_EQ(d.Lines.Offsets, (std::vector<std::int64_t>{ 0, 5, 10 }));
  EXPECT_EQ(d.Lines.Connectivity, (std::vector<std::int64_t>{ 0, 1, 2, 3, 0, 4, 5, 6, 7, 4 }));
  EXPECT_EQ(d.Polygons.Count(), 1u);
  ASSERT_EQ(d.CellData.size(), 1u); // point data is not kept
  EXPECT_EQ(d.CellData[0].Name, "Label");
  EXPECT_EQ(d.CellData[0].Values, (std::vector<double>{ 9, 3, 5, 9 }));

  // Through the contour reader: the labels of the lines come after the vertex's.
  const auto sections = dgi::ReadContourSections(Write("c.vtk", good), 1.0);
  ASSERT_EQ(sections.size(), 2u);
  EXPECT_EQ(sections[0].Labels, (std::vector<unsigned long>{ 3 }));
  EXPECT_EQ(sections[1].Labels, (std::vector<unsigned long>{ 5 }));
}

TEST_F(LegacyPolyData, BinaryOldLayout)
{
  std::string text = "# vtk DataFile Version 3.0\ncontours\nBINARY\nDATASET POLYDATA\nPOINTS 4 float\n";
  for (const float v : { 0.f, 0.f, 0.f, 10.f, 0.f, 0.f, 10.f, 10.f, 0.f, 0.f, 10.f, 0.f })
  {
    text += Float(v);
  }
  text += "\nLINES 1 6\n";
  for (const int v : { 5, 0, 1, 2, 3, 0 })
  {
    text += Int32(v);
  }
  text += "\nCELL_DATA 1\nSCALARS Label unsigned_short\nLOOKUP_TABLE default\n";
  text += std::string("\x01\x2c", 2) + "\n"; // 300
  const auto d = dgi::ParseLegacyPolyData(text, "mem.vtk");
  ASSERT_EQ(d.Points.size(), 4u);
  EXPECT_EQ(d.Points[2][1], 10.0);
  EXPECT_EQ(d.Lines.Connectivity, (std::vector<std::int64_t>{ 0, 1, 2, 3, 0 }));
  ASSERT_EQ(d.CellData.size(), 1u);
  EXPECT_EQ(d.CellData[0].Values, (std::vector<double>{ 300 }));
  const auto sections = dgi::ReadContourSections(Write("b.vtk", text), 1.0);
  ASSERT_EQ(sections.size(), 1u);
  EXPECT_EQ(sections[0].Labels, (std::vector<unsigned long>{ 300 }));
  EXPECT_EQ(sections[0].Contours[0].size(), 4u);
}

TEST_F(LegacyPolyData, NewLayoutAsciiAndBinary)
{
  // 5.1: OFFSETS and CONNECTIVITY, METADATA after an array, the label in a FIELD of the cell data.
  const std::string ascii = std::string("# vtk DataFile Version 5.1\ncontours\nASCII\nDATASET POLYDATA\n") +
                            asciiPoints +
                            "METADATA\nINFORMATION 0\n\n"
                            "LINES 3 10\nOFFSETS vtktypeint64\n0 5 10\nCONNECTIVITY vtktypeint64\n0 1 2 3 0 4 5 6 7 4\n"
                            "CELL_DATA 2\nFIELD FieldData 2\nnames 1 2 string\nfirst\nsecond\n"
                            "Label 1 2 double\n7 8\nMETADATA\nCOMPONENT_NAMES\nL\n\n";
  const auto a = dgi::ParseLegacyPolyData(ascii, "mem.vtk");
  EXPECT_EQ(a.Lines.Offsets, (std::vector<std::int64_t>{ 0, 5, 10 }));
  ASSERT_EQ(a.CellData.size(), 2u);
  EXPECT_FALSE(a.CellData[0].Numeric);
  EXPECT_EQ(a.CellData[1].Values, (std::vector<double>{ 7, 8 }));
  const auto sections = dgi::ReadContourSections(Write("a.vtk", ascii), 1.0);
  ASSERT_EQ(sections.size(), 2u);
  EXPECT_EQ(sections[1].Labels, (std::vector<unsigned long>{ 8 }));

  std::string binary = "# vtk DataFile Version 5.1\ncontours\nBINARY\nDATASET POLYDATA\nPOINTS 4 double\n";
  for (const double v : { 0.0, 0.0, 2.0, 10.0, 0.0, 2.0, 10.0, 10.0, 2.0, 0.0, 10.0, 2.0 })
  {
    std::uint64_t u = 0;
    std::memcpy(&u, &v, 8);
    binary += Int64(static_cast<std::int64_t>(u));
  }
  binary += "\nLINES 2 4\nOFFSETS vtktypeint32\n" + Int32(0) + Int32(4) + "\nCONNECTIVITY vtktypeint32\n" + Int32(0) +
            Int32(1) + Int32(2) + Int32(3) + "\nCELL_DATA 1\nSCALARS Label vtktypeint64 1\nLOOKUP_TABLE default\n" +
            Int64(12) + "\n";
  const auto b = dgi::ParseLegacyPolyData(binary, "mem.vtk");
  ASSERT_EQ(b.Points.size(), 4u);
  EXPECT_EQ(b.Points[3][2], 2.0);
  EXPECT_EQ(b.Lines.Connectivity, (std::vector<std::int64_t>{ 0, 1, 2, 3 }));
  ASSERT_EQ(b.CellData.size(), 1u);
  EXPECT_EQ(b.CellData[0].Values, (std::vector<double>{ 12 }));
}

TEST_F(LegacyPolyData, AgreesWithVTKsReaderOnVTKsOwnFiles)
{
  vtkNew<vtkPoints> points;
  for (int k = 0; k < 8; ++k)
  {
    points->InsertNextPoint(k % 4 == 1 || k % 4 == 2 ? 10.0 : 0.0, k % 4 >= 2 ? 10.0 : 0.0, k < 4 ? 0.0 : 3.0);
  }
  vtkNew<vtkPolyData> polydata;
  polydata->SetPoints(points);
  vtkNew<vtkCellArray> verts, lines, polys;
  const vtkIdType      v[1] = { 2 }, l1[5] = { 0, 1, 2, 3, 0 }, l2[5] = { 4, 5, 6, 7, 4 }, p[3] = { 0, 1, 2 };
  verts->InsertNextCell(1, v);
  lines->InsertNextCell(5, l1);
  lines->InsertNextCell(5, l2);
  polys->InsertNextCell(3, p);
  polydata->SetVerts(verts);
  polydata->SetLines(lines);
  polydata->SetPolys(polys);
  vtkNew<vtkIntArray> label;
  label->SetName("Label");
  for (const int value : { 1, 4, 6, 2 })
  {
    label->InsertNextValue(value);
  }
  vtkNew<vtkFloatArray> weight; // with component names: VTK writes METADATA after it
  weight->SetName("weight");
  weight->SetNumberOfComponents(2);
  weight->SetComponentName(0, "a");
  weight->SetComponentName(1, "b");
  for (int k = 0; k < 4; ++k)
  {
    weight->InsertNextTuple2(0.5 * k, k);
  }
  polydata->GetCellData()->AddArray(label);
  polydata->GetCellData()->SetScalars(weight);
  vtkNew<vtkFloatArray> normals;
  normals->SetNumberOfComponents(3);
  normals->SetName("normals");
  for (int k = 0; k < 8; ++k)
  {
    normals->InsertNextTuple3(0, 0, 1);
  }
  polydata->GetPointData()->SetNormals(normals);
  for (const int version : { 42, 51 })
  {
    for (const bool binary : { false, true })
    {
      const std::string path = (dir / ("vtk-" + std::to_string(version) + (binary ? "-binary" : "") + ".vtk")).string();
      if (!binary)
      {
        vtkNew<vtkStringArray> names; // strings: ASCII only (this reader refuses them in BINARY)
        names->SetName("names");
        names->InsertNextValue("first point");
        for (int k = 1; k < 8; ++k)
        {
          names->InsertNextValue("p");
        }
        polydata->GetPointData()->AddArray(names);
      }
      else
      {
        polydata->GetPointData()->RemoveArray("names");
      }
      vtkNew<vtkPolyDataWriter> writer;
      writer->SetInputData(polydata);
      writer->SetFileName(path.c_str());
      writer->SetFileVersion(version);
      if (binary)
      {
        writer->SetFileTypeToBinary();
      }
      ASSERT_EQ(writer->Write(), 1);
      vtkNew<vtkPolyDataReader> reader;
      reader->SetFileName(path.c_str());
      reader->Update();
      vtkPolyData * expected = reader->GetOutput();
      const auto    d = dgi::ReadLegacyPolyData(path);
      SCOPED_TRACE(path);
      ASSERT_EQ(static_cast<vtkIdType>(d.Points.size()), expected->GetNumberOfPoints());
      for (vtkIdType k = 0; k < expected->GetNumberOfPoints(); ++k)
      {
        for (int c = 0; c < 3; ++c)
        {
          EXPECT_EQ(d.Points[static_cast<std::size_t>(k)][c], expected->GetPoint(k)[c]);
        }
      }
      EXPECT_EQ(static_cast<vtkIdType>(d.Vertices.Count()), expected->GetNumberOfVerts());
      EXPECT_EQ(static_cast<vtkIdType>(d.Polygons.Count()), expected->GetNumberOfPolys());
      ASSERT_EQ(static_cast<vtkIdType>(d.Lines.Count()), expected->GetNumberOfLines());
      vtkNew<vtkIdList> ids;
      expected->GetLines()->InitTraversal();
      for (std::size_t c = 0; expected->GetLines()->GetNextCell(ids); ++c)
      {
        ASSERT_EQ(d.Lines.Offsets[c + 1] - d.Lines.Offsets[c], ids->GetNumberOfIds());
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
        {
          EXPECT_EQ(d.Lines.Connectivity[static_cast<std::size_t>(d.Lines.Offsets[c] + k)], ids->GetId(k));
        }
      }
      vtkCellData * cd = expected->GetCellData();
      ASSERT_EQ(d.CellData.size(), static_cast<std::size_t>(cd->GetNumberOfArrays()));
      for (const auto & a : d.CellData)
      {
        vtkDataArray * e = cd->GetArray(a.Name.c_str());
        ASSERT_NE(e, nullptr) << a.Name;
        ASSERT_EQ(static_cast<vtkIdType>(a.Values.size()), e->GetNumberOfTuples());
        EXPECT_EQ(static_cast<int>(a.Components), e->GetNumberOfComponents());
        for (vtkIdType k = 0; k < e->GetNumberOfTuples(); ++k)
        {
          EXPECT_EQ(a.Values[static_cast<std::size_t>(k)], e->GetComponent(k, 0));
        }
      }
      const auto sections = dgi::ReadContourSections(path, 1.0);
      ASSERT_EQ(sections.size(), 2u);
      EXPECT_EQ(sections[0].Labels, (std::vector<unsigned long>{ 4 }));
      EXPECT_EQ(sections[1].Labels, (std::vector<unsigned long>{ 6 }));
    }
  }
}

// The case the old pre-check left to VTK (whose reader crashed on a version 6.0 file with a
// malformed FIELD block): FIELD arrays whose headers lie, as in the constructed regression inputs
// test/fuzz/regressions/FuzzContours/v60-*field-*. Of those, VTK 9.1's reader (under
// AddressSanitizer) fails on v60-binary-field-array-claims-4e9-tuples (it allocates the 32 GB
// the header declares) and v60-binary-field-string-length-header (a string length read from the
// data); this parser refuses both before allocating.
TEST_F(LegacyPolyData, MalformedFieldBlock)
{
  const std::string head = std::string("# vtk DataFile Version 6.0\nc\nASCII\nDATASET POLYDATA\n") + asciiPoints +
                           "LINES 3 10\nOFFSETS vtktypeint64\n0 5 10\nCONNECTIVITY vtktypeint64\n0 1 2 3 0 4 5 6 7 4\n";
  ExpectRefused(head + "CELL_DATA 2\nFIELD FieldData 1\nLabel 1 40 int\n1 2\n",
                "a FIELD block's array 0 (\"Label\") holds fewer than its 40 x 1 integers");
  ExpectRefused(head + "CELL_DATA 2\nFIELD FieldData 1\nLabel 1 4000000000 int\n1 2\n", "(the file ends first)");
  ExpectRefused(head + "CELL_DATA 2\nFIELD FieldData 3\nLabel 1 2 int\n1 2\n",
                "declares 3 arrays but the file ends after 1");
  ExpectRefused(head + "CELL_DATA 2\nFIELD FieldData 1\nLabel 1 2 int\n1 x\n", "or one that is not an integer");
  ExpectRefused(head + "CELL_DATA 2\nFIELD FieldData 1\nLabel -1 2 int\n1 2\n",
                "component count is not a non-negative");
  ExpectRefused(head + "CELL_DATA 2\nFIELD FieldData 1\nLabel 1 2 quaternion\n1 2\n",
                "is not a type this reader takes");
  ExpectRefused(head + "FIELD FieldData x\n", "the FIELD block's array count is not a non-negative integer");
  // BINARY: the array's bytes run past the end.
  std::string binary = "# vtk DataFile Version 6.0\nc\nBINARY\nDATASET POLYDATA\nPOINTS 1 float\n" + Float(0) +
                       Float(0) + Float(0) + "\nCELL_DATA 1\nFIELD FieldData 1\nLabel 1 3 double\n" +
                       std::string(16, '\0');
  ExpectRefused(binary, "a FIELD block's array 0 (\"Label\") is shorter than its 3 x 1 values");
  std::string second = "# vtk DataFile Version 6.0\nc\nBINARY\nDATASET POLYDATA\nPOINTS 1 float\n" + Float(0) +
                       Float(0) + Float(0) + "\nCELL_DATA 1\nFIELD FieldData 2\nLabel 1 1 int\n" + Int32(1) +
                       "\nw 1 4000000000 double\n" + std::string(8, '\0');
  ExpectRefused(second, "a FIELD block's array 1 (\"w\") is shorter than its 4000000000 x 1 values");
}

TEST_F(LegacyPolyData, CountsLargerThanTheFile)
{
  const std::string ascii = "# vtk DataFile Version 3.0\nc\nASCII\nDATASET POLYDATA\n";
  ExpectRefused(ascii + "POINTS 4000000000000 float\n0 0 0\n",
                "a POINTS block holds fewer than its 12000000000000 numbers (the file ends first)");
  ExpectRefused(ascii + "POINTS 9223372036854775807 double\n0 0 0\n", "(the file ends first)");
  ExpectRefused(ascii + "POINTS 99999999999999999999 double\n",
                "the POINTS block's point count is not a non-negative integer");
  ExpectRefused(ascii + "LINES 1 5000000000\n5 0 1 2 3 0\n",
                "the lines block holds fewer than its size of 5000000000 integers");
  ExpectRefused(ascii + "LINES 3000000000 5\n", "(the file ends first)");
  ExpectRefused(ascii + "LINES 2 3000000000\nOFFSETS vtktypeint64\n0 3000000000\nCONNECTIVITY vtktypeint64\n0 1\n",
                "the lines block's CONNECTIVITY holds fewer than its 3000000000 integers (the file ends first)");
  ExpectRefused(ascii + "POINT_DATA 1000000000\nSCALARS s float\nLOOKUP_TABLE default\n1 2\n", "(the file ends first)");
  ExpectRefused(ascii + "CELL_DATA 3\nLOOKUP_TABLE t 1000000000000000000\n", "(the file ends first)");
  const std::string binary = "# vtk DataFile Version 3.0\nc\nBINARY\nDATASET POLYDATA\n";
  ExpectRefused(binary + "POINTS 1000 float\n" + std::string(100, '\0'),
                "a POINTS block is shorter than its 3000 numbers");
  ExpectRefused(binary + "POLYGONS 1 1000\n" + Int32(3),
                "the polygons block is shorter than its size of 1000 integers");
}

TEST_F(LegacyPolyData, TruncatedFilesAreRefused)
{
  const std::string ascii = std::string("# vtk DataFile Version 5.1\nc\nASCII\nDATASET POLYDATA\n") + asciiPoints +
                            "LINES 3 10\nOFFSETS vtktypeint64\n0 5 10\nCONNECTIVITY vtktypeint64\n0 1 2 3 0 4 5 6 7 4\n"
                            "CELL_DATA 2\nSCALARS Label int 1\nLOOKUP_TABLE default\n1 2\n";
  std::string binary = "# vtk DataFile Version 3.0\nc\nBINARY\nDATASET POLYDATA\nPOINTS 4 float\n";
  for (int k = 0; k < 12; ++k)
  {
    binary += Float(static_cast<float>(k % 3 == 2 ? 0 : (k * 7) % 11));
  }
  binary += "\nLINES 1 6\n" + Int32(5) + Int32(0) + Int32(1) + Int32(2) + Int32(3) + Int32(0) +
            "\nCELL_DATA 1\nSCALARS Label int\nLOOKUP_TABLE default\n" + Int32(2) + "\n";
  ASSERT_NO_THROW(dgi::ParseLegacyPolyData(ascii, "a.vtk"));
  ASSERT_NO_THROW(dgi::ParseLegacyPolyData(binary, "b.vtk"));
  // Every prefix either parses (a cut between blocks or inside a trailing number) or is refused
  // with a message naming the file; none crashes (the sanitizer build checks that too).
  for (const std::string * text : { &ascii, static_cast<const std::string *>(&binary) })
  {
    std::size_t refused = 0;
    for (std::size_t n = 0; n < text->size(); ++n)
    {
      try
      {
        dgi::ParseLegacyPolyData(text->substr(0, n), "t.vtk");
      }
      catch (const dgi::InputError & e)
      {
        EXPECT_EQ(std::string(e.what()).rfind("t.vtk: ", 0), 0u) << e.what();
        ++refused;
      }
    }
    EXPECT_GT(refused, text->size() / 2);
  }
  // A cut inside the LINES block, through the contour reader: named with the file.
  const std::string path = Write("cut.vtk", ascii.substr(0, ascii.find("4 5 6 7")));
  try
  {
    dgi::ReadContourSections(path, 1.0);
    ADD_FAILURE() << "accepted";
  }
  catch (const dgi::InputError & e)
  {
    EXPECT_NE(std::string(e.what()).find(path + ": the lines block's CONNECTIVITY holds fewer than its 10 integers"),
              std::string::npos)
      << e.what();
  }
}

TEST_F(LegacyPolyData, MalformedFilesAreRefused)
{
  const std::string ascii = "# vtk DataFile Version 3.0\nc\nASCII\nDATASET POLYDATA\n";
  ExpectRefused("not a VTK file\n", "not a legacy VTK file");
  ExpectRefused("", "not a legacy VTK file");
  ExpectRefused("# vtk DataFile Version 3.0\nc\nTEXT\n", "the third line must be ASCII or BINARY");
  ExpectRefused("# vtk DataFile Version 3.0\nc\nASCII\nDATASET UNSTRUCTURED_GRID\n", "not POLYDATA");
  ExpectRefused(ascii + "POINTSX 1 float\n0 0 0\n", "unknown keyword \"POINTSX\"");
  ExpectRefused(ascii + "POINTS 1 floaty\n0 0 0\n",
                "the POINTS block's type \"floaty\" is not a type this reader takes");
  ExpectRefused(ascii + "POINTS 1 float\n0 nan 0\n",
                "a POINTS block holds fewer than its 3 numbers, or one that is not a number");
  ExpectRefused(ascii + "POINTS 1 float\n0 0 0\nPOINTS 1 float\n0 0 0\n", "a second POINTS block");
  ExpectRefused(ascii + "LINES 1 3\n5 0 1\n", "cell 0 has more points than the block holds");
  ExpectRefused(ascii + "LINES 1 6\n2 0 1 2 0 1\n", "declares 1 cells but holds more");
  ExpectRefused(ascii + "LINES 3 6\n2 0 1 2 0 1\n", "declares 3 cells but holds 2");
  ExpectRefused(ascii + "LINES 2 2\nOFFSETS float\n0 2\n", "is not an integer type");
  ExpectRefused(ascii + "LINES 2 2\nOFFSETS vtktypeint64\n0 2\nCONNECT vtktypeint64\n0 1\n", "expects CONNECTIVITY");
  ExpectRefused(ascii + "LINES 3 2\nOFFSETS vtktypeint64\n0 3 2\nCONNECTIVITY vtktypeint64\n0 1\n",
                "not decrease (offset 2 is 2)");
  ExpectRefused(ascii + "LINES 2 2\nOFFSETS vtktypeint64\n1 2\nCONNECTIVITY vtktypeint64\n0 1\n", "must start at 0");
  ExpectRefused(ascii + "LINES 2 3\nOFFSETS vtktypeint64\n0 2\nCONNECTIVITY vtktypeint64\n0 1 2\n",
                "last offset is 2, not its 3");
  ExpectRefused(ascii + "CELL_DATA 1\nSCALARS Label int 7\nLOOKUP_TABLE default\n1\n", "not 1 to 4");
  ExpectRefused(ascii + "CELL_DATA 1\nSCALARS Label int\n1\n", "expects LOOKUP_TABLE");
  ExpectRefused(ascii + "CELL_DATA 1\nSCALARS Label\n", "needs a name and a type");
  ExpectRefused(ascii + "CELL_DATA 1\nVECTORZ v float\n1 2 3\n", "unknown keyword \"VECTORZ\" in the CELL_DATA");
  ExpectRefused(ascii + "CELL_DATA 1\nTEXTURE_COORDINATES t 4 float\n1 2 3 4\n", "dimension 4 is not 1 to 3");
  ExpectRefused("# vtk DataFile Version 3.0\nc\nBINARY\nDATASET POLYDATA\nCELL_DATA 1\nFIELD f 1\ns 1 1 string\n\x01x",
                "holds strings, which this reader does not take in BINARY files");
  // A file name in the message, through the contour reader too.
  const std::string path = Write("bad.vtk", ascii + "POINTS 1 float\n0 nan 0\n");
  try
  {
    dgi::ReadContourSections(path, 1.0);
    ADD_FAILURE() << "accepted";
  }
  catch (const dgi::InputError & e)
  {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
  }
}

TEST_F(LegacyPolyData, AttributesAsVTKKeepsThem)
{
  // The first SCALARS is kept, a second is not; FIELD arrays are all kept, and one of an
  // existing name replaces it; point data and the dataset's FIELD are left out; CRLF line ends.
  const std::string        text = "# vtk DataFile Version 3.0\r\nc\r\nASCII\r\nDATASET POLYDATA\r\n"
                                  "FIELD FieldData 1\r\nTIME 1 1 double\r\n3.5\r\n"
                                  "POINTS 1 float\r\n0 0 0\r\nVERTICES 1 2\r\n1 0\r\n"
                                  "POINT_DATA 1\r\nVECTORS v double\r\n1 2 3\r\n"
                                  "CELL_DATA 1\r\nSCALARS first float\r\nLOOKUP_TABLE default\r\n1.5\r\n"
                                  "SCALARS second float\r\nLOOKUP_TABLE default\r\n2.5\r\n"
                                  "COLOR_SCALARS rgb 3\r\n1 0 0.5\r\n"
                                  "NORMALS n float\r\n0 0 1\r\nTENSORS t float\r\n1 0 0 0 1 0 0 0 1\r\n"
                                  "GLOBAL_IDS g vtkIdType\r\n17\r\nPEDIGREE_IDS p string\r\nname\r\n"
                                  "FIELD FieldData 3\r\nx 1 1 bit\r\n1\r\nNULL_ARRAY\r\nfirst 2 1 int\r\n9 8\r\n";
  const auto               d = dgi::ParseLegacyPolyData(text, "mem.vtk");
  std::vector<std::string> names;
  for (const auto & a : d.CellData)
  {
    names.push_back(a.Name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{ "first", "n", "t", "g", "p", "x" }));
  EXPECT_EQ(d.CellData[0].Values, (std::vector<double>{ 9 }));
  EXPECT_EQ(d.CellData[0].Components, 2u);
  EXPECT_EQ(d.CellData[3].Values, (std::vector<double>{ 17 }));
  EXPECT_FALSE(d.CellData[4].Numeric);
  EXPECT_EQ(d.CellData[5].Values, (std::vector<double>{ 1 }));
}

// .vtp files go through VTK's XML reader, which crashed (a fuzzing find,
// test/fuzz/regressions/FuzzContours/vtp-cell-data-two-arrays-of-one-name) on two arrays of one
// name in a piece's CellData or cell block: refused first.
TEST_F(LegacyPolyData, XMLArraysOfOneNameAreRefused)
{
  const std::string head =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    "<PolyData><Piece NumberOfPoints=\"4\" NumberOfVerts=\"0\" NumberOfLines=\"1\" NumberOfStrips=\"0\" "
    "NumberOfPolys=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
    "format=\"ascii\">0 0 1 5 0 1 5 5 1 0 5 1</DataArray></Points>\n";
  const std::string connectivity =
    "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 0</DataArray>\n";
  const std::string lines =
    "<Lines>" + connectivity + "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">5</DataArray></Lines>\n";
  const std::string label = "<DataArray type=\"Int32\" Name=\"Label\" format=\"ascii\">3</DataArray>\n";
  const std::string tail = "</Piece></PolyData></VTKFile>\n";
  const auto        sections =
    dgi::ReadContourSections(Write("good.vtp", head + lines + "<CellData>" + label + "</CellData>" + tail), 1.0);
  ASSERT_EQ(sections.size(), 1u);
  EXPECT_EQ(sections[0].Labels, (std::vector<unsigned long>{ 3 }));
  const std::string twoLabels = Write("labels.vtp", head + lines + "<CellData>" + label + label + "</CellData>" + tail);
  EXPECT_THROW(
    {
      try
      {
        dgi::ReadContourSections(twoLabels, 1.0);
      }
      catch (const dgi::InputError & e)
      {
        EXPECT_EQ(std::string(e.what()), twoLabels + ": its <CellData> element holds two arrays named \"Label\"");
        throw;
      }
    },
    dgi::InputError);
  const std::string twoConnectivity =
    Write("lines.vtp",
          head + "<Lines>" + connectivity + connectivity +
            "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">5</DataArray></Lines>\n" + tail);
  EXPECT_THROW(dgi::ReadContourSections(twoConnectivity, 1.0), dgi::InputError);
}
