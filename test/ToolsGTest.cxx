// End-to-end tests of the command-line tools: DiscGuidedInterpolationPhantom and
// DiscGuidedInterpolationEvaluate run as separate processes in a fresh temporary folder.
#include "dgiImageIO.h"
#include "dgiTestFiles.h"

#include "itkImageRegionConstIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace
{
struct Outcome
{
  int         Status = -1;
  std::string Out;
  std::string Err;
};

std::vector<std::vector<std::string>>
ReadTsv(const fs::path & path)
{
  std::vector<std::vector<std::string>> rows;
  std::ifstream                         in(path);
  std::string                           line;
  while (std::getline(in, line))
  {
    std::vector<std::string> cells;
    std::stringstream        l(line);
    std::string              cell;
    while (std::getline(l, cell, '\t'))
    {
      cells.push_back(cell);
    }
    rows.push_back(cells);
  }
  return rows;
}

/** The cell of column `column` in the row of `label` and `method`; empty if none. */
std::string
Cell(const std::vector<std::vector<std::string>> & table,
     const std::string &                           label,
     const std::string &                           method,
     const std::string &                           column)
{
  if (table.empty())
  {
    return "";
  }
  const auto & header = table[0];
  const auto   c = std::find(header.begin(), header.end(), column) - header.begin();
  for (std::size_t r = 1; r < table.size(); ++r)
  {
    if (table[r].size() == header.size() && table[r][0] == label && table[r][1] == method)
    {
      return table[r][c];
    }
  }
  return "";
}

bool
IsOneLine(const std::string & s)
{
  return s.size() > 1 && s.back() == '\n' && std::count(s.begin(), s.end(), '\n') == 1;
}

class Tools : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    std::string pattern = (fs::temp_directory_path() / "dgi-tools-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    m_Folder = pattern;
  }

  void
  TearDown() override
  {
    std::error_code ec;
    fs::remove_all(m_Folder, ec);
  }

  fs::path
  Path(const std::string & name) const
  {
    return m_Folder / name;
  }

  /** Runs `tool` with `arguments` (already quoted where needed) in the temporary folder. */
  Outcome
  Run(const std::string & tool, const std::string & arguments) const
  {
    const fs::path    out = Path("stdout.txt");
    const fs::path    err = Path("stderr.txt");
    const std::string command = "cd " + dgi::test::ShellQuote(m_Folder.string()) + " && " +
                                dgi::test::ShellQuote(tool) + " " + arguments + " >" +
                                dgi::test::ShellQuote(out.string()) + " 2>" + dgi::test::ShellQuote(err.string());
    const int status = std::system(command.c_str());
    Outcome   o;
    o.Status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.Out = dgi::test::ReadFile(out);
    o.Err = dgi::test::ReadFile(err);
    fs::remove(out);
    fs::remove(err);
    return o;
  }

  /** Writes a sphere phantom of `size` voxels to `name` in the temporary folder. */
  void
  WriteSphere(const std::string & name, int size) const
  {
    const Outcome o = Run(DGI_PHANTOM_TOOL, "--shape sphere --size " + std::to_string(size) + " " + name);
    ASSERT_EQ(o.Status, 0) << o.Err;
  }

  /** Expects the evaluate tool to fail cleanly: status 1, one line on stderr, no table file. */
  void
  ExpectEvaluateError(const std::string & arguments, const std::string & expected) const
  {
    const Outcome o = Run(DGI_EVALUATE_TOOL, arguments + " --tsv table.tsv");
    EXPECT_EQ(o.Status, 1) << arguments;
    EXPECT_TRUE(IsOneLine(o.Err)) << arguments << ": stderr '" << o.Err << "'";
    EXPECT_NE(o.Err.find(expected), std::string::npos) << arguments << ": stderr '" << o.Err << "'";
    EXPECT_FALSE(fs::exists(Path("table.tsv"))) << arguments;
    // Nor a temporary folder of the atomic writer.
    for (const auto & entry : fs::directory_iterator(m_Folder))
    {
      EXPECT_EQ(entry.path().filename().string().rfind(".dgi-tmp-", 0), std::string::npos) << entry.path();
    }
  }

  fs::path m_Folder;
};

using LabelImage = itk::Image<unsigned char, 3>;

TEST_F(Tools, PhantomWritesTruthAndSparse)
{
  const Outcome o =
    Run(DGI_PHANTOM_TOOL, "--shape sphere --size 32 --spacing 1.5 --every 4 --axis 0 truth.nrrd sparse.nii.gz");
  ASSERT_EQ(o.Status, 0) << o.Err;
  EXPECT_TRUE(IsOneLine(o.Out)) << o.Out;
  EXPECT_NE(o.Out.find("kept"), std::string::npos) << o.Out;
  EXPECT_TRUE(o.Err.empty()) << o.Err;

  const auto truthHeader = dgi::ReadLabelMapHeader(Path("truth.nrrd").string());
  const auto sparseHeader = dgi::ReadLabelMapHeader(Path("sparse.nii.gz").string());
  for (unsigned int d = 0; d < 3; ++d)
  {
    EXPECT_EQ(truthHeader.Size[d], 32u);
    EXPECT_EQ(sparseHeader.Size[d], 32u);
    EXPECT_NEAR(truthHeader.Spacing[d], 1.5, 1e-6);
    EXPECT_NEAR(sparseHeader.Spacing[d], 1.5, 1e-6);
  }
  const auto truth = dgi::ReadImage<LabelImage>(truthHeader);
  const auto sparse = dgi::ReadImage<LabelImage>(sparseHeader);

  // The sparse map is the truth on every 4th slice along x from the first labelled one, empty elsewhere.
  itk::IndexValueType                                first = 32;
  std::size_t                                        truthCount = 0, sparseCount = 0;
  itk::ImageRegionConstIteratorWithIndex<LabelImage> it(truth, truth->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get())
    {
      first = std::min(first, it.GetIndex()[0]);
      ++truthCount;
    }
  }
  ASSERT_LT(first, 32);
  for (it.GoToBegin(); !it.IsAtEnd(); ++it)
  {
    const auto idx = it.GetIndex();
    const bool keptSlice = idx[0] >= first && (idx[0] - first) % 4 == 0;
    ASSERT_EQ(sparse->GetPixel(idx), keptSlice ? it.Get() : 0) << idx;
    sparseCount += sparse->GetPixel(idx) != 0;
  }
  EXPECT_GT(truthCount, 0u);
  EXPECT_GT(sparseCount, 0u);
  EXPECT_LT(sparseCount, truthCount / 2);
}

TEST_F(Tools, PhantomTruthOnlyWithDefaultSize)
{
  const Outcome o = Run(DGI_PHANTOM_TOOL, "--shape torus-lying truth.mha");
  ASSERT_EQ(o.Status, 0) << o.Err;
  EXPECT_TRUE(IsOneLine(o.Out)) << o.Out;
  const auto header = dgi::ReadLabelMapHeader(Path("truth.mha").string());
  for (unsigned int d = 0; d < 3; ++d)
  {
    EXPECT_EQ(header.Size[d], 96u);
    EXPECT_NEAR(header.Spacing[d], 1.0, 1e-9);
  }
}

TEST_F(Tools, PhantomRejectsBadInput)
{
  struct Case
  {
    std::string Arguments;
    std::string Expected;
  };
  const std::vector<Case> cases = {
    { "--shape cube truth.nrrd", "sphere" }, // the valid names are listed
    { "--shape sphere --every 1 truth.nrrd sparse.nrrd", "--every" },
    { "--shape sphere --every 4 truth.nrrd", "SPARSE" },
    { "--shape sphere --size 1 truth.nrrd", "--size" },
    { "--shape sphere --axis 3 --every 4 truth.nrrd sparse.nrrd", "--axis" },
    { "--shape sphere truth.txt", "extension" },
    { "--size 8 truth.nrrd", "shape" }, // a required option missing
  };
  for (const auto & c : cases)
  {
    const Outcome o = Run(DGI_PHANTOM_TOOL, c.Arguments);
    EXPECT_EQ(o.Status, 1) << c.Arguments;
    EXPECT_TRUE(IsOneLine(o.Err)) << c.Arguments << ": stderr '" << o.Err << "'";
    EXPECT_NE(o.Err.find(c.Expected), std::string::npos) << c.Arguments << ": stderr '" << o.Err << "'";
    EXPECT_FALSE(fs::exists(Path("truth.nrrd"))) << c.Arguments;
    EXPECT_FALSE(fs::exists(Path("sparse.nrrd"))) << c.Arguments;
  }
}

TEST_F(Tools, EvaluateSphere)
{
  WriteSphere("sphere.nrrd", 64);
  const Outcome o = Run(DGI_EVALUATE_TOOL, "--truth sphere.nrrd --every 4 --tsv table.tsv");
  ASSERT_EQ(o.Status, 0) << o.Err;
  EXPECT_TRUE(o.Err.empty()) << o.Err;
  EXPECT_EQ(o.Out.rfind("label", 0), 0u) << o.Out;
  std::cout << o.Out;

  const auto table = ReadTsv(Path("table.tsv"));
  ASSERT_EQ(table.size(), 3u); // header, label 1, all (one label: no mean)
  EXPECT_EQ(
    table[0],
    (std::vector<std::string>{ "label", "method", "kept", "dice", "hd95_mm", "vol_err_pct", "components", "seconds" }));
  const std::string dice = Cell(table, "1", "shape", "dice");
  ASSERT_FALSE(dice.empty());
  EXPECT_GE(std::stod(dice), 0.98);
  EXPECT_EQ(Cell(table, "1", "shape", "components"), "1->1");
  EXPECT_EQ(Cell(table, "all", "shape", "dice"), dice);
  EXPECT_EQ(Cell(table, "1", "shape", "dice").find('.'), 1u);
  EXPECT_EQ(dice.size(), 6u);                                  // 4 decimals
  EXPECT_EQ(std::stoi(Cell(table, "1", "shape", "kept")), 12); // the sphere spans 48 slices of 64
}

TEST_F(Tools, EvaluateAnnotatesEmptyKeptSlices)
{
  // Two bodies with a gap between them along z: the kept slices in the gap are empty, and the
  // result keeps the bodies apart.
  const Outcome p = Run(DGI_PHANTOM_TOOL, "--shape two-bodies --size 64 bodies.nrrd");
  ASSERT_EQ(p.Status, 0) << p.Err;
  const Outcome o = Run(DGI_EVALUATE_TOOL, "--truth bodies.nrrd --every 4 --tsv table.tsv");
  ASSERT_EQ(o.Status, 0) << o.Err;
  std::cout << o.Out;
  const auto table = ReadTsv(Path("table.tsv"));
  EXPECT_EQ(Cell(table, "1", "shape", "components"), "2->2");
  EXPECT_LT(std::stoi(Cell(table, "1", "shape", "kept")), std::stoi(Cell(table, "all", "shape", "kept")));
}

TEST_F(Tools, EvaluateRejectsBadInput)
{
  WriteSphere("sphere.nrrd", 32);
  ExpectEvaluateError("--truth missing.nrrd --every 4", "missing.nrrd");
  ExpectEvaluateError("--truth sphere.nrrd --every 1", "--every");
  ExpectEvaluateError("--truth sphere.nrrd --every 4 --methods nonsense", "nonsense");
  ExpectEvaluateError("--truth sphere.nrrd --every 4 --methods shape,", "method");
  ExpectEvaluateError("--truth sphere.nrrd --every 4 --labels 2", "label 2");
  ExpectEvaluateError("--truth sphere.nrrd --every 4 --axis 5", "--axis");
  ExpectEvaluateError("--truth sphere.nrrd --every 4 --threads 0", "--threads");
  ExpectEvaluateError("--truth sphere.nrrd --every 40", "at least two");
  ExpectEvaluateError("--truth sphere.nrrd", "every"); // a required option missing
}

TEST_F(Tools, EvaluateRejectsNonIntegerFloatLabels)
{
  using FloatImage = itk::Image<float, 3>;
  auto image = FloatImage::New();
  image->SetRegions(FloatImage::SizeType{ { 8, 8, 8 } });
  image->Allocate(true);
  image->SetPixel({ { 4, 4, 2 } }, 1.0f);
  image->SetPixel({ { 4, 4, 6 } }, 1.5f);
  dgi::WriteImage(image.GetPointer(), Path("float.nrrd").string());
  ExpectEvaluateError("--truth float.nrrd --every 2", "non-integer");

  // Integer values in a float file are labels.
  image->SetPixel({ { 4, 4, 6 } }, 1.0f);
  dgi::WriteImage(image.GetPointer(), Path("integral.nrrd").string());
  const Outcome o = Run(DGI_EVALUATE_TOOL, "--truth integral.nrrd --every 2");
  EXPECT_EQ(o.Status, 0) << o.Err;
}

TEST_F(Tools, EvaluateFailsCleanlyOnMethodsNotImplemented)
{
  WriteSphere("sphere.nrrd", 32);
  for (const std::string method : { "centroid", "disc-1999", "disc" })
  {
    const Outcome o =
      Run(DGI_EVALUATE_TOOL, "--truth sphere.nrrd --every 4 --methods shape," + method + " --tsv table.tsv");
    if (o.Status == 0)
    {
      continue; // implemented by now
    }
    EXPECT_EQ(o.Status, 1) << method;
    EXPECT_TRUE(IsOneLine(o.Err)) << method << ": stderr '" << o.Err << "'";
    EXPECT_NE(o.Err.find("method " + method), std::string::npos) << o.Err;
    EXPECT_FALSE(fs::exists(Path("table.tsv"))) << method;
  }
}

TEST_F(Tools, EvaluateMRIcropAllLabels)
{
  const std::string truth = dgi::test::ShellQuote(std::string(DGI_TEST_DATA_DIR) + "/MRIcrop-seg.nii.gz");
  const Outcome     o = Run(DGI_EVALUATE_TOOL, "--truth " + truth + " --every 4 --axis 2 --tsv table.tsv");
  ASSERT_EQ(o.Status, 0) << o.Err;
  std::cout << o.Out;
  const auto        table = ReadTsv(Path("table.tsv"));
  const std::string dice = Cell(table, "all", "shape", "dice");
  ASSERT_FALSE(dice.empty());
  EXPECT_GE(std::stod(dice), 0.90);
  EXPECT_FALSE(Cell(table, "mean", "shape", "dice").empty());
}

TEST_F(Tools, EvaluateFanOfObliqueSectionsOfARealMap)
{
  // The brain segmentation cut by a fan of 16 planes (4 to 9 mm apart across it): the table has
  // the same form as for parallel slices; measured 0.852 / 0.854 all-label Dice (shape /
  // disc-aligned), 0.733 / 0.750 mean per-label.
  const std::string truth = dgi::test::ShellQuote(std::string(DGI_TEST_DATA_DIR) + "/MRIcrop-seg.nii.gz");
  const Outcome     o =
    Run(DGI_EVALUATE_TOOL, "--truth " + truth + " --fan 16 --methods shape,disc-aligned --tsv table.tsv");
  ASSERT_EQ(o.Status, 0) << o.Err;
  std::cout << o.Out;
  EXPECT_NE(o.Out.find("fan of 16 planes"), std::string::npos);
  const auto table = ReadTsv(Path("table.tsv"));
  EXPECT_GE(std::stod(Cell(table, "all", "shape", "dice")), 0.84);
  EXPECT_GE(std::stod(Cell(table, "all", "disc-aligned", "dice")), 0.845);
  EXPECT_GE(std::stod(Cell(table, "mean", "disc-aligned", "dice")), 0.74);
  EXPECT_GE(std::stod(Cell(table, "mean", "disc-aligned", "dice")), std::stod(Cell(table, "mean", "shape", "dice")));
  fs::remove(Path("table.tsv"));
  ExpectEvaluateError("--truth " + truth + " --fan 1", "--fan");
  ExpectEvaluateError("--truth " + truth + " --fan 8 --every 4", "give one of --every K");
}

} // namespace
