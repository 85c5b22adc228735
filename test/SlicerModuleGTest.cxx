// DiscGuidedInterpolation as a 3D Slicer CLI module: the --xml description (structure, flags,
// indices, types, defaults, enumerations against the values the tool accepts, completeness
// against the tool's options) and the tool's handling of Slicer's spellings and arguments. The
// runs with the command line Slicer's CLI runner builds are in test/slicer/test_cli_modes.py.
#include "dgiPhantoms.h"
#include "dgiTestFiles.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageRegionConstIterator.h"

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUtilities.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
using LabelImage = dgi::phantom::LabelImage;

struct Result
{
  int         status;
  std::string out;
  std::string err;
};

bool
IsVariableName(const std::string & s)
{
  return std::regex_match(s, std::regex("[_A-Za-z][_A-Za-z0-9]*"));
}

bool
ParseLong(const std::string & s, long long & v)
{
  char * end = nullptr;
  errno = 0;
  v = std::strtoll(s.c_str(), &end, 10);
  return !s.empty() && end && *end == '\0' && errno == 0;
}

bool
ParseDouble(const std::string & s, double & v)
{
  char * end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && errno == 0;
}

/** Text of the first child element called `name`, trimmed, or "" (and `found` false). */
std::string
ChildText(vtkXMLDataElement * e, const std::string & name, bool * found = nullptr)
{
  vtkXMLDataElement * c = e->FindNestedElementWithName(name.c_str());
  if (found)
  {
    *found = c != nullptr;
  }
  if (!c || !c->GetCharacterData())
  {
    return "";
  }
  std::string t = c->GetCharacterData();
  const auto  first = t.find_first_not_of(" \t\r\n");
  const auto  last = t.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : t.substr(first, last - first + 1);
}

std::vector<std::string>
ChildTexts(vtkXMLDataElement * e, const std::string & name)
{
  std::vector<std::string> texts;
  for (int i = 0; i < e->GetNumberOfNestedElements(); ++i)
  {
    vtkXMLDataElement * c = e->GetNestedElement(i);
    if (name == c->GetName())
    {
      texts.push_back(c->GetCharacterData() ? c->GetCharacterData() : "");
    }
  }
  return texts;
}

/** The parameters of a description, in document order. */
std::vector<vtkXMLDataElement *>
Parameters(vtkXMLDataElement * root)
{
  std::vector<vtkXMLDataElement *> parameters;
  for (int g = 0; g < root->GetNumberOfNestedElements(); ++g)
  {
    vtkXMLDataElement * group = root->GetNestedElement(g);
    if (std::string(group->GetName()) != "parameters")
    {
      continue;
    }
    for (int i = 0; i < group->GetNumberOfNestedElements(); ++i)
    {
      vtkXMLDataElement * p = group->GetNestedElement(i);
      const std::string   tag = p->GetName();
      if (tag != "label" && tag != "description")
      {
        parameters.push_back(p);
      }
    }
  }
  return parameters;
}

vtkXMLDataElement *
ParameterNamed(vtkXMLDataElement * root, const std::string & name)
{
  for (vtkXMLDataElement * p : Parameters(root))
  {
    if (ChildText(p, "name") == name)
    {
      return p;
    }
  }
  return nullptr;
}

class SlicerModule : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    const fs::path    out = fs::temp_directory_path() / ("dgi-slicer-xml-" + std::to_string(getpid()) + ".xml");
    const std::string command =
      dgi::test::ShellQuote(DGI_CLI) + " --xml > " + dgi::test::ShellQuote(out.string()) + " 2>/dev/null";
    const int raw = std::system(command.c_str());
    s_XmlStatus = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    s_Xml = new std::string(dgi::test::ReadFile(out));
    fs::remove(out);
    s_Root = vtkXMLUtilities::ReadElementFromString(s_Xml->c_str());
  }
  static void
  TearDownTestSuite()
  {
    if (s_Root)
    {
      s_Root->Delete();
      s_Root = nullptr;
    }
    delete s_Xml;
    s_Xml = nullptr;
  }

  void
  SetUp() override
  {
    ASSERT_NE(s_Root, nullptr) << "--xml output does not parse";
    dir = fs::temp_directory_path() / ("dgi-slicer-" + std::to_string(getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void
  TearDown() override
  {
    fs::remove_all(dir);
  }

  /** Runs the tool with already quoted arguments in the test folder. */
  Result
  Run(const std::string & args) const
  {
    const fs::path    outFile = dir / "stdout.txt", errFile = dir / "stderr.txt";
    const std::string command = "cd " + dgi::test::ShellQuote(dir.string()) + " && " + dgi::test::ShellQuote(DGI_CLI) +
                                " " + args + " > " + dgi::test::ShellQuote(outFile.string()) + " 2> " +
                                dgi::test::ShellQuote(errFile.string());
    const int raw = std::system(command.c_str());
    Result    r{ WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, dgi::test::ReadFile(outFile), dgi::test::ReadFile(errFile) };
    fs::remove(outFile);
    fs::remove(errFile);
    return r;
  }

  /** Writes a small sparse label map (a sphere kept on every 4th axial slice) and returns its path. */
  std::string
  WriteSparse(const std::string &                name,
              dgi::phantom::Shape                shape = dgi::phantom::Shape::Sphere,
              std::vector<itk::IndexValueType> * kept = nullptr) const
  {
    auto       image = dgi::phantom::Rasterise(shape, { 28, 26, 24 }, { 1.0, 1.0, 1.5 });
    const auto slices = dgi::phantom::KeepEveryKthSlice(image.GetPointer(), 2, 4);
    if (kept)
    {
      *kept = slices;
    }
    auto writer = itk::ImageFileWriter<LabelImage>::New();
    writer->SetFileName((dir / name).string());
    writer->SetInput(image);
    writer->Update();
    return (dir / name).string();
  }

  LabelImage::Pointer
  Read(const std::string & path) const
  {
    auto reader = itk::ImageFileReader<LabelImage>::New();
    reader->SetFileName(path);
    reader->Update();
    return reader->GetOutput();
  }

  static int                 s_XmlStatus;
  static std::string *       s_Xml;
  static vtkXMLDataElement * s_Root;
  fs::path                   dir;
};
int                 SlicerModule::s_XmlStatus = -1;
std::string *       SlicerModule::s_Xml = nullptr;
vtkXMLDataElement * SlicerModule::s_Root = nullptr;

/** The values the tool lists in its refusal of a wrong value, e.g. "--axis must be auto, 0, 1
 * or 2; got 'x'" or "--method must be one of a, b; got 'x'". */
std::set<std::string>
ListedValues(const std::string & message)
{
  std::set<std::string> values;
  const auto            at = message.find(" must be ");
  const auto            got = message.find("; got");
  if (at == std::string::npos || got == std::string::npos)
  {
    return values;
  }
  std::string list = message.substr(at + 9, got - at - 9);
  if (list.rfind("one of ", 0) == 0)
  {
    list = list.substr(7);
  }
  list = std::regex_replace(list, std::regex(" or "), ", ");
  std::stringstream ss(list);
  std::string       item;
  while (std::getline(ss, item, ','))
  {
    item.erase(0, item.find_first_not_of(' '));
    values.insert(item);
  }
  return values;
}
} // namespace

TEST_F(SlicerModule, XmlIsPrintedOnStdoutWithStatus0)
{
  EXPECT_EQ(s_XmlStatus, 0);
  // Slicer's parser requires this first line.
  EXPECT_EQ(s_Xml->rfind("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n", 0), 0u) << s_Xml->substr(0, 80);
  EXPECT_STREQ(s_Root->GetName(), "executable");
  // The execution model's order: the module's text, then the parameter groups.
  const std::vector<std::string> head = { "category",          "title",   "description", "version",
                                          "documentation-url", "license", "contributor", "acknowledgements" };
  ASSERT_GT(s_Root->GetNumberOfNestedElements(), static_cast<int>(head.size()));
  for (std::size_t i = 0; i < head.size(); ++i)
  {
    EXPECT_EQ(s_Root->GetNestedElement(static_cast<int>(i))->GetName(), head[i]);
  }
  for (int i = static_cast<int>(head.size()); i < s_Root->GetNumberOfNestedElements(); ++i)
  {
    EXPECT_STREQ(s_Root->GetNestedElement(i)->GetName(), "parameters");
  }
  for (const char * text : { "category", "title", "description", "license", "contributor", "acknowledgements" })
  {
    EXPECT_FALSE(ChildText(s_Root, text).empty()) << text;
  }
  EXPECT_EQ(ChildText(s_Root, "version"), DGI_VERSION);
  // --xml wins over any other argument, as for Slicer's own CLIs.
  const auto r = Run("--xml --method nonsense");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, *s_Xml);
}

TEST_F(SlicerModule, EveryParameterHasAFlagOrAnIndex)
{
  std::set<std::string> names, longflags;
  std::set<long long>   indices;
  for (int g = 0; g < s_Root->GetNumberOfNestedElements(); ++g)
  {
    vtkXMLDataElement * group = s_Root->GetNestedElement(g);
    if (std::string(group->GetName()) == "parameters")
    {
      EXPECT_FALSE(ChildText(group, "label").empty()) << "a parameter group without a label";
      EXPECT_FALSE(ChildText(group, "description").empty()) << ChildText(group, "label");
    }
  }
  const auto parameters = Parameters(s_Root);
  ASSERT_FALSE(parameters.empty());
  for (vtkXMLDataElement * p : parameters)
  {
    const std::string name = ChildText(p, "name");
    EXPECT_TRUE(IsVariableName(name)) << "name '" << name << "'";
    EXPECT_TRUE(names.insert(name).second) << "duplicate name " << name;
    EXPECT_FALSE(ChildText(p, "label").empty()) << name;
    EXPECT_FALSE(ChildText(p, "description").empty()) << name;
    bool              hasIndex = false, hasLongflag = false, hasFlag = false;
    const std::string index = ChildText(p, "index", &hasIndex);
    const std::string longflag = ChildText(p, "longflag", &hasLongflag);
    const std::string flag = ChildText(p, "flag", &hasFlag);
    // Slicer's parser refuses an index together with a flag; a parameter with neither would
    // be a return parameter (channel output), which this module does not declare.
    EXPECT_NE(hasIndex, hasLongflag || hasFlag) << name << ": needs exactly one of an index or a flag";
    if (hasLongflag)
    {
      EXPECT_TRUE(IsVariableName(longflag)) << name << ": longflag '" << longflag << "'";
      EXPECT_TRUE(longflags.insert(longflag).second) << "duplicate longflag " << longflag;
    }
    if (hasFlag)
    {
      EXPECT_EQ(flag.size(), 1u) << name;
    }
    if (hasIndex)
    {
      long long i = -1;
      EXPECT_TRUE(ParseLong(index, i) && i >= 0) << name << ": index '" << index << "'";
      EXPECT_TRUE(indices.insert(i).second) << "duplicate index " << i;
    }
  }
  // The one index argument is the tool's positional OUTPUT: Slicer requires every index
  // argument, and the sparse label map is not given in the oriented-sections modes, so it is
  // the flag --input (test/slicer/test_cli_modes.py runs every mode as Slicer does).
  EXPECT_EQ(indices, (std::set<long long>{ 0 }));
  EXPECT_EQ(ChildText(ParameterNamed(s_Root, "outputVolume"), "index"), "0");
  EXPECT_EQ(ChildText(ParameterNamed(s_Root, "inputVolume"), "longflag"), "input");
}

TEST_F(SlicerModule, TypesAndDefaultsAreValid)
{
  const std::set<std::string> known = { "integer", "integer-vector", "boolean", "double",  "string-enumeration",
                                        "file",    "directory",      "image",   "geometry" };
  for (vtkXMLDataElement * p : Parameters(s_Root))
  {
    const std::string tag = p->GetName();
    const std::string name = ChildText(p, "name");
    EXPECT_TRUE(known.count(tag)) << name << ": unexpected type " << tag;
    bool              hasDefault = false;
    const std::string def = ChildText(p, "default", &hasDefault);
    if (tag == "integer" || tag == "double")
    {
      double v = 0, lo = 0, hi = 0, step = 0;
      ASSERT_TRUE(hasDefault) << name;
      if (tag == "integer")
      {
        long long i = 0;
        EXPECT_TRUE(ParseLong(def, i)) << name << ": default '" << def << "'";
      }
      EXPECT_TRUE(ParseDouble(def, v)) << name << ": default '" << def << "'";
      vtkXMLDataElement * c = p->FindNestedElementWithName("constraints");
      ASSERT_NE(c, nullptr) << name << ": no constraints";
      ASSERT_TRUE(ParseDouble(ChildText(c, "minimum"), lo) && ParseDouble(ChildText(c, "maximum"), hi) &&
                  ParseDouble(ChildText(c, "step"), step))
        << name;
      EXPECT_LE(lo, v) << name;
      EXPECT_LE(v, hi) << name;
      EXPECT_GT(step, 0.0) << name;
    }
    else if (tag == "boolean")
    {
      EXPECT_TRUE(def == "true" || def == "false") << name << ": default '" << def << "'";
    }
    else if (tag == "string-enumeration")
    {
      const auto            elements = ChildTexts(p, "element");
      std::set<std::string> unique(elements.begin(), elements.end());
      EXPECT_EQ(unique.size(), elements.size()) << name << ": repeated element";
      EXPECT_TRUE(unique.count(def)) << name << ": default '" << def << "' is not an element";
    }
    else if (tag == "integer-vector")
    {
      EXPECT_TRUE(def.empty()) << name << ": an integer-vector default other than empty would always be passed";
    }
    else if (tag == "image")
    {
      // Label maps in and out; the reference grid of oriented sections may be any volume.
      const std::string type = p->GetAttribute("type") ? p->GetAttribute("type") : "";
      EXPECT_EQ(type, name == "reference" ? "scalar" : "label") << name;
    }
    else if (tag == "geometry")
    {
      EXPECT_STREQ(p->GetAttribute("type"), "model") << name;
    }
    if (tag == "image" || tag == "geometry" || tag == "file")
    {
      const std::string channel = ChildText(p, "channel");
      EXPECT_TRUE(channel == "input" || channel == "output") << name << ": channel '" << channel << "'";
    }
  }
  EXPECT_EQ(ChildText(ParameterNamed(s_Root, "method"), "default"), "disc-aligned");
  EXPECT_STREQ(ParameterNamed(s_Root, "report")->GetAttribute("fileExtensions"), ".json");
  EXPECT_EQ(ChildText(ParameterNamed(s_Root, "surface"), "channel"), "output");
  // The XML's bounds for threads and surface spacing are values the tool accepts.
  WriteSparse("sparse.nrrd");
  for (const char * name : { "threads", "surfaceSpacing" })
  {
    vtkXMLDataElement * c = ParameterNamed(s_Root, name)->FindNestedElementWithName("constraints");
    for (const char * bound : { "minimum", "maximum" })
    {
      const auto r = Run("--" + ChildText(ParameterNamed(s_Root, name), "longflag") + " " + ChildText(c, bound) +
                         " sparse.nrrd out.nrrd");
      EXPECT_EQ(r.status, 0) << name << " " << bound << ": " << r.err;
    }
  }
}

TEST_F(SlicerModule, DescribesEveryOptionOfTheToolAndNoOther)
{
  // The tool's options from its --help, in the XML's spelling (underscores).
  const auto help = Run("--help");
  ASSERT_EQ(help.status, 0);
  std::set<std::string> options;
  const std::regex      option("--([a-z][a-z0-9_-]*)");
  for (auto it = std::sregex_iterator(help.out.begin(), help.out.end(), option); it != std::sregex_iterator(); ++it)
  {
    std::string o = (*it)[1].str();
    if (o == "help" || o == "version" || o == "ignore_rest")
    {
      continue;
    }
    std::replace(o.begin(), o.end(), '-', '_');
    options.insert(o);
  }
  std::set<std::string> longflags;
  for (vtkXMLDataElement * p : Parameters(s_Root))
  {
    if (p->FindNestedElementWithName("longflag"))
    {
      longflags.insert(ChildText(p, "longflag"));
    }
  }
  EXPECT_EQ(longflags, options) << "the XML's longflags and the tool's options differ";
  ASSERT_FALSE(options.empty());
}

TEST_F(SlicerModule, EnumerationsAreExactlyTheValuesTheToolAccepts)
{
  const std::string sparse = WriteSparse("sparse.nrrd");
  for (const char * name : { "method", "axis" })
  {
    vtkXMLDataElement * p = ParameterNamed(s_Root, name);
    ASSERT_NE(p, nullptr) << name;
    ASSERT_STREQ(p->GetName(), "string-enumeration");
    const std::string     flag = "--" + ChildText(p, "longflag");
    std::set<std::string> elements;
    for (const auto & e : ChildTexts(p, "element"))
    {
      elements.insert(e);
      const auto r = Run(flag + " " + dgi::test::ShellQuote(e) + " sparse.nrrd out.nrrd");
      EXPECT_EQ(r.status, 0) << flag << " " << e << ": " << r.err;
    }
    // A wrong value is refused with the list of accepted values: exactly the elements.
    const auto r = Run(flag + " bogus sparse.nrrd out.nrrd");
    EXPECT_EQ(r.status, 1) << flag;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
    EXPECT_EQ(ListedValues(r.err), elements) << r.err;
  }
  (void)sparse;
}

TEST_F(SlicerModule, IntegerVectorsInSlicersCommaForm)
{
  std::vector<itk::IndexValueType> kept;
  WriteSparse("two.nrrd", dgi::phantom::Shape::TwoBodiesTwoLabels, &kept);
  std::string list;
  for (const auto k : kept)
  {
    list += (list.empty() ? "" : ",") + std::to_string(k);
  }
  for (const std::string & args :
       std::vector<std::string>{ "--labels 1,2", "--labels '1, 2'", "--labels 1", "--axis 2 --slices " + list })
  {
    const auto r = Run(args + " two.nrrd out.nrrd");
    EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  }
  const auto r = Run("--labels 1,,2 two.nrrd e.nrrd");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--labels"), std::string::npos) << r.err;
}

TEST_F(SlicerModule, SlicerSpellingsAndArguments)
{
  WriteSparse("sparse.nrrd");
  // Underscore spellings of the hyphenated options mean the same.
  ASSERT_EQ(Run("--surface_spacing 1.5 --plain_surface --surface a.vtk --debug_dir pics sparse.nrrd a.nrrd").status, 0);
  ASSERT_EQ(Run("--surface-spacing 1.5 --plain-surface --surface b.vtk sparse.nrrd b.nrrd").status, 0);
  EXPECT_TRUE(fs::is_directory(dir / "pics"));
  vtkNew<vtkPolyDataReader> ra, rb;
  ra->SetFileName((dir / "a.vtk").string().c_str());
  rb->SetFileName((dir / "b.vtk").string().c_str());
  ra->Update();
  rb->Update();
  EXPECT_GT(ra->GetOutput()->GetNumberOfPolys(), 0);
  EXPECT_EQ(ra->GetOutput()->GetNumberOfPolys(), rb->GetOutput()->GetNumberOfPolys());
  EXPECT_EQ(ra->GetOutput()->GetNumberOfPoints(), rb->GetOutput()->GetNumberOfPoints());
  // The XML's defaults are values the tool accepts.
  EXPECT_EQ(Run("--threads 0 --surface-spacing 0 sparse.nrrd c.nrrd").status, 0);
  // Return parameter file and process information address: --flag=value too.
  EXPECT_EQ(Run("--returnparameterfile=r.params --processinformationaddress=0x1 sparse.nrrd d.nrrd").status, 0);
  EXPECT_TRUE(fs::exists(dir / "r.params"));
  // Their errors: one line, status 1, nothing written.
  for (const auto & [args, part] : std::vector<std::pair<std::string, std::string>>{
         { "sparse.nrrd e.nrrd --returnparameterfile", "--returnparameterfile needs a value" },
         { "--returnparameterfile= sparse.nrrd e.nrrd", "--returnparameterfile needs a value" },
         { "--returnparameterfile nowhere/r.params sparse.nrrd e.nrrd", "output folder does not exist" },
         { "sparse.nrrd e.nrrd --processinformationaddress", "--processinformationaddress needs a value" },
         { "--threads -1 sparse.nrrd e.nrrd", "--threads" },
         { "--surface_spacing -1 sparse.nrrd e.nrrd", "--surface-spacing" },
         { "--not_an_option 1 sparse.nrrd e.nrrd", "unknown option --not-an-option" } })
  {
    const auto r = Run(args);
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "e.nrrd")) << args;
  }
  // An underscore in a file name is not an option spelling.
  fs::copy_file(dir / "sparse.nrrd", dir / "my_sparse.nrrd");
  EXPECT_EQ(Run("my_sparse.nrrd my_dense.nrrd").status, 0);
  EXPECT_TRUE(fs::exists(dir / "my_dense.nrrd"));
}
