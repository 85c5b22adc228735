// DiscGuidedInterpolationEvaluate: measures the interpolation methods against a dense truth.
// The truth is sparsified (every k-th slice kept along an axis), each method interpolates the
// sparse map, and the result is compared with the truth inside the span of the kept slices:
// Dice, 95% Hausdorff distance, volume error and connected components, per label, for all
// labels together and (with several labels) their mean.
//
//   DiscGuidedInterpolationEvaluate --truth seg.nii.gz --every 4 --methods shape --tsv out.tsv
#include "dgiEvaluation.h"
#include "dgiImageIO.h"
#include "dgiPhantoms.h"
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"

#include <tclap/CmdLine.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace
{
const char * const ToolName = "DiscGuidedInterpolationEvaluate";

/** TCLAP's error on one line, naming the option where TCLAP knows it. */
std::string
ArgumentErrorLine(const TCLAP::ArgException & e)
{
  const std::string id = dgi::OneLine(e.argId());
  return dgi::OneLine(e.error()) + (id.empty() ? std::string() : " (" + id + ")");
}

using ImageType = itk::Image<int, 3>;
using FilterType = itk::DiscGuidedInterpolationImageFilter<ImageType>;
using MethodEnum = FilterType::MethodEnum;

/** A method that failed: reported on one line naming the method, exit status 1. */
class MethodError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

const std::vector<std::string> &
MethodNames()
{
  static const std::vector<std::string> names = { "shape", "centroid", "disc-1999", "disc", "disc-aligned" };
  return names;
}

std::string
Join(const std::vector<std::string> & items, const std::string & separator)
{
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
  {
    s += (i ? separator : "") + items[i];
  }
  return s;
}

std::vector<std::string>
SplitList(const std::string & text)
{
  std::vector<std::string> items;
  std::stringstream        in(text);
  std::string              item;
  while (std::getline(in, item, ','))
  {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    items.push_back(first == std::string::npos ? std::string() : item.substr(first, last - first + 1));
  }
  if (!text.empty() && text.back() == ',')
  {
    items.emplace_back();
  }
  return items;
}

std::string
Fixed(double value, int decimals)
{
  if (std::isinf(value))
  {
    return value > 0 ? "inf" : "-inf";
  }
  if (std::isnan(value))
  {
    return "nan";
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

/** Reads a label map whose pixels are not all representable as int (float, double, wide
 * integers) and converts it, refusing non-integer values and values out of int's range. */
ImageType::Pointer
ReadConverted(const dgi::ImageHeader & header)
{
  using DoubleImage = itk::Image<double, 3>;
  const auto source = dgi::ReadImage<DoubleImage>(header);
  auto       image = ImageType::New();
  image->SetRegions(source->GetLargestPossibleRegion());
  image->CopyInformation(source);
  image->Allocate();
  const bool                                          isFloat = !dgi::IsIntegerComponent(header.ComponentType);
  itk::ImageRegionConstIteratorWithIndex<DoubleImage> it(source, source->GetLargestPossibleRegion());
  int *                                               out = image->GetBufferPointer();
  for (; !it.IsAtEnd(); ++it, ++out)
  {
    const double v = it.Get();
    if (std::floor(v) != v)
    {
      std::ostringstream m;
      m << "truth " << header.Path << " has " << dgi::ComponentName(header.ComponentType)
        << " pixels and a non-integer value " << std::setprecision(17) << v << " at voxel " << it.GetIndex()
        << "; a label map needs integer labels";
      throw dgi::InputError(m.str());
    }
    if (v < static_cast<double>(INT_MIN) || v > static_cast<double>(INT_MAX))
    {
      std::ostringstream m;
      m << "truth " << header.Path << " has the value " << std::setprecision(17) << v << " at voxel "
        << it.GetIndex() << ", outside the range of " << (isFloat ? "" : "32-bit ") << "integer labels";
      throw dgi::InputError(m.str());
    }
    *out = static_cast<int>(v);
  }
  return image;
}

ImageType::Pointer
ReadTruth(const dgi::ImageHeader & header)
{
  using C = itk::IOComponentEnum;
  switch (header.ComponentType)
  {
    case C::UCHAR:
    case C::CHAR:
    case C::USHORT:
    case C::SHORT:
    case C::INT:
      return dgi::ReadImage<ImageType>(header);
    default:
      return ReadConverted(header);
  }
}

/** One row of the table; the numbers are already formatted. */
struct Row
{
  std::string Label;
  std::string Method;
  std::string Kept;
  std::string Dice;
  std::string Hausdorff95;
  std::string VolumeError;
  std::string Components;
  std::string Seconds;

  std::vector<std::string>
  Cells() const
  {
    return { Label, Method, Kept, Dice, Hausdorff95, VolumeError, Components, Seconds };
  }
};

const std::vector<std::string> &
Header()
{
  static const std::vector<std::string> header = { "label",       "method",     "kept",   "dice", "hd95_mm",
                                                   "vol_err_pct", "components", "seconds" };
  return header;
}

void
PrintTable(std::ostream & out, const std::vector<Row> & rows)
{
  std::vector<std::size_t> width;
  for (const auto & h : Header())
  {
    width.push_back(h.size());
  }
  for (const auto & row : rows)
  {
    const auto cells = row.Cells();
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
      width[c] = std::max(width[c], cells[c].size());
    }
  }
  auto print = [&out, &width](const std::vector<std::string> & cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
      const std::string pad(width[c] - cells[c].size(), ' ');
      // Label and method left-aligned, numbers right-aligned.
      line += (c ? "  " : "") + (c < 2 ? cells[c] + pad : pad + cells[c]);
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << '\n';
  };
  print(Header());
  for (const auto & row : rows)
  {
    print(row.Cells());
  }
  out.flush();
}

void
WriteTsv(const std::string & path, const std::vector<Row> & rows)
{
  dgi::WriteAtomically(path, [&rows](const std::string & tmp) {
    std::ofstream out(tmp);
    out << Join(Header(), "\t") << '\n';
    for (const auto & row : rows)
    {
      out << Join(row.Cells(), "\t") << '\n';
    }
    out.close();
    if (!out)
    {
      throw std::runtime_error("writing the table failed");
    }
  });
}

/** Checks that the table can be written to `path` before any work is done. */
void
CheckTsvPath(const std::string & path, const std::string & truth)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path        parent = fs::path(path).parent_path();
  if (parent.empty())
  {
    parent = ".";
  }
  if (!fs::is_directory(parent, ec))
  {
    throw dgi::InputError("--tsv folder does not exist: " + parent.string());
  }
  if (access(parent.c_str(), W_OK) != 0)
  {
    throw dgi::InputError("--tsv folder is not writable: " + parent.string());
  }
  if (fs::is_directory(path, ec))
  {
    throw dgi::InputError("--tsv " + path + " is a folder");
  }
  if (fs::exists(path, ec) && fs::exists(truth, ec) && fs::equivalent(path, truth, ec))
  {
    throw dgi::InputError("--tsv " + path + " is the truth file; choose another name");
  }
}

int
Run(int argc, char * argv[])
{
  TCLAP::CmdLine cmd("Keeps every K-th slice of a dense truth label map, interpolates it with each method and "
                     "prints Dice, 95% Hausdorff distance (mm), volume error (%), connected components "
                     "(truth->result) and the interpolation's wall time, per label, for all labels together "
                     "(\"all\") and their mean (\"mean\"), inside the span of the kept slices. Column kept: the kept "
                     "slices holding the label; for all, every kept slice of the span, empty ones included.",
                     ' ',
                     "0.1.0");
  cmd.setExceptionHandling(false);
  TCLAP::ValueArg<std::string> truthArg("", "truth", "Dense truth label map (NRRD, NIfTI or MetaImage).", true, "",
                                        "FILE", cmd);
  TCLAP::ValueArg<std::string> axisArg(
    "", "axis", "Axis of the kept slices: 0, 1, 2 or auto (default auto, which is axis 2).", false, "auto", "A|auto",
    cmd);
  TCLAP::ValueArg<int> everyArg(
    "", "every", "Keep every K-th slice (K >= 2), starting at the first labelled one.", true, 0, "K", cmd);
  TCLAP::ValueArg<std::string> methodsArg("",
                                          "methods",
                                          "Comma-separated methods: " + Join(MethodNames(), ", ") +
                                            " (default shape).",
                                          false,
                                          "shape",
                                          "m,..",
                                          cmd);
  TCLAP::ValueArg<std::string> labelsArg(
    "", "labels", "Comma-separated labels to evaluate; the other labels are removed from the truth first (default: "
                  "all labels of the truth).",
    false, "", "L,..", cmd);
  TCLAP::ValueArg<std::string> tsvArg("", "tsv", "Also write the table, tab-separated with a header line, to FILE.",
                                      false, "", "FILE", cmd);
  TCLAP::ValueArg<int> threadsArg("", "threads", "Threads for ITK (default: ITK's default).", false, 0, "N", cmd);
  cmd.parse(argc, argv);

  // Options first, then the files.
  const int every = everyArg.getValue();
  if (every < 2)
  {
    throw dgi::InputError("--every must be at least 2 (1 would keep every slice, leaving nothing to interpolate); got " +
                          std::to_string(every));
  }
  int axis = 2;
  const std::string axisText = axisArg.getValue();
  if (axisText == "0" || axisText == "1" || axisText == "2")
  {
    axis = axisText[0] - '0';
  }
  else if (axisText != "auto")
  {
    throw dgi::InputError("--axis must be 0, 1, 2 or auto; got '" + axisText + "'");
  }
  std::vector<std::string> methodNames;
  std::vector<MethodEnum>  methods;
  for (const auto & name : SplitList(methodsArg.getValue()))
  {
    MethodEnum method;
    if (!FilterType::MethodFromString(name, method))
    {
      throw dgi::InputError("unknown method '" + name + "' in --methods; valid methods: " + Join(MethodNames(), ", "));
    }
    if (std::find(methodNames.begin(), methodNames.end(), name) == methodNames.end())
    {
      methodNames.push_back(name);
      methods.push_back(method);
    }
  }
  if (methods.empty())
  {
    throw dgi::InputError("--methods is empty; valid methods: " + Join(MethodNames(), ", "));
  }
  std::vector<long long> requested;
  if (labelsArg.isSet())
  {
    requested = dgi::ParseIntegerList(labelsArg.getValue(), "--labels");
    for (const auto label : requested)
    {
      if (label == 0)
      {
        throw dgi::InputError("--labels: 0 is the background, not a label");
      }
      if (label < INT_MIN || label > INT_MAX)
      {
        throw dgi::InputError("--labels: " + std::to_string(label) + " is out of the range of labels");
      }
    }
  }
  if (threadsArg.isSet())
  {
    if (threadsArg.getValue() < 1)
    {
      throw dgi::InputError("--threads must be at least 1; got " + std::to_string(threadsArg.getValue()));
    }
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(static_cast<itk::ThreadIdType>(threadsArg.getValue()));
  }
  const std::string truthPath = truthArg.getValue();
  const std::string tsvPath = tsvArg.getValue();
  if (tsvArg.isSet())
  {
    if (tsvPath.empty())
    {
      throw dgi::InputError("--tsv needs a file name");
    }
    CheckTsvPath(tsvPath, truthPath);
  }

  // The truth, restricted to the requested labels.
  const dgi::ImageHeader header = dgi::ReadLabelMapHeader(truthPath, "truth");
  ImageType::Pointer     truth = ReadTruth(header);
  const std::size_t      nPixels = truth->GetBufferedRegion().GetNumberOfPixels();
  int *                  t = truth->GetBufferPointer();
  const std::set<int>    present(t, t + nPixels);
  std::vector<int>       labels;
  for (const int v : present)
  {
    if (v != 0)
    {
      labels.push_back(v);
    }
  }
  if (labels.empty())
  {
    throw dgi::InputError("truth " + truthPath + " is empty: no voxel has a non-zero label");
  }
  if (!requested.empty())
  {
    std::vector<std::string> available;
    for (const int v : labels)
    {
      available.push_back(std::to_string(v));
    }
    std::vector<int> chosen;
    for (const auto label : requested)
    {
      if (!present.count(static_cast<int>(label)))
      {
        throw dgi::InputError("--labels: label " + std::to_string(label) + " does not occur in truth " + truthPath +
                              " (its labels: " + Join(available, ", ") + ")");
      }
      chosen.push_back(static_cast<int>(label));
    }
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
    labels = chosen;
    for (std::size_t i = 0; i < nPixels; ++i)
    {
      if (t[i] != 0 && !std::binary_search(labels.begin(), labels.end(), t[i]))
      {
        t[i] = 0;
      }
    }
  }

  // The sparse map: every k-th slice along the axis.
  auto sparse = ImageType::New();
  sparse->SetRegions(truth->GetLargestPossibleRegion());
  sparse->CopyInformation(truth);
  sparse->Allocate();
  std::copy(t, t + nPixels, sparse->GetBufferPointer());
  const auto kept =
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), static_cast<unsigned int>(axis), static_cast<unsigned int>(every));
  if (kept.size() < 2)
  {
    std::ostringstream m;
    m << "keeping every " << every << " slices along axis " << axis << " leaves " << kept.size()
      << " labelled slice(s) of truth " << truthPath << "; interpolation needs at least two (use a smaller --every)";
    throw dgi::InputError(m.str());
  }
  // The annotated slices: every k-th from the first labelled slice to the last kept one that
  // holds a label, including those left empty (the annotator saw no label there).
  FilterType::SliceListType annotated;
  for (itk::IndexValueType s = kept.front(); s <= kept.back(); s += every)
  {
    annotated.push_back(s);
  }
  // Kept slices holding each label.
  std::vector<std::set<itk::IndexValueType>> labelKept(labels.size());
  {
    const auto keptSet = std::set<itk::IndexValueType>(kept.begin(), kept.end());
    itk::ImageRegionConstIteratorWithIndex<ImageType> it(sparse, sparse->GetLargestPossibleRegion());
    for (; !it.IsAtEnd(); ++it)
    {
      const int v = it.Get();
      if (v == 0)
      {
        continue;
      }
      const auto l = std::lower_bound(labels.begin(), labels.end(), v) - labels.begin();
      labelKept[l].insert(it.GetIndex()[axis]);
    }
  }
  const auto slab = dgi::evaluation::Slab(truth.GetPointer(), static_cast<unsigned int>(axis), kept.front(), kept.back());

  std::vector<Row> rows;
  for (std::size_t m = 0; m < methods.size(); ++m)
  {
    auto filter = FilterType::New();
    filter->SetInput(sparse);
    filter->SetMethod(methods[m]);
    filter->SetSliceAxis(axis);
    // Every label was outlined on every annotated slice: a label absent there ends before it.
    filter->SetAnnotatedSlices(annotated);
    if (threadsArg.isSet())
    {
      filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(threadsArg.getValue()));
    }
    double seconds = 0.0;
    try
    {
      const auto start = std::chrono::steady_clock::now();
      filter->Update();
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    catch (const itk::ExceptionObject & e)
    {
      throw MethodError("method " + methodNames[m] + " failed: " + dgi::OneLine(e.GetDescription()));
    }
    catch (const std::exception & e)
    {
      throw MethodError("method " + methodNames[m] + " failed: " + dgi::OneLine(e.what()));
    }
    const ImageType * result = filter->GetOutput();

    auto makeRow = [&](const std::string & label, std::size_t nKept, const dgi::evaluation::Scores & s) {
      Row row;
      row.Label = label;
      row.Method = methodNames[m];
      row.Kept = std::to_string(nKept);
      row.Dice = Fixed(s.Dice, 4);
      row.Hausdorff95 = Fixed(s.Hausdorff95, 2);
      row.VolumeError = Fixed(s.VolumeErrorPercent, 2);
      row.Components = std::to_string(s.TruthComponents) + "->" + std::to_string(s.ResultComponents);
      row.Seconds = Fixed(seconds, 3);
      return row;
    };
    double dice = 0.0, hd95 = 0.0, volume = 0.0;
    for (std::size_t l = 0; l < labels.size(); ++l)
    {
      const auto s = dgi::evaluation::Compare(result, truth.GetPointer(), labels[l], slab);
      rows.push_back(makeRow(std::to_string(labels[l]), labelKept[l].size(), s));
      dice += s.Dice;
      hd95 += s.Hausdorff95;
      volume += s.VolumeErrorPercent;
    }
    rows.push_back(makeRow("all", annotated.size(), dgi::evaluation::Compare(result, truth.GetPointer(), 0, slab)));
    if (labels.size() > 1)
    {
      const double n = static_cast<double>(labels.size());
      Row          mean;
      mean.Label = "mean";
      mean.Method = methodNames[m];
      mean.Kept = "-";
      mean.Dice = Fixed(dice / n, 4);
      mean.Hausdorff95 = Fixed(hd95 / n, 2);
      mean.VolumeError = Fixed(volume / n, 2);
      mean.Components = "-";
      mean.Seconds = Fixed(seconds, 3);
      rows.push_back(mean);
    }
  }

  PrintTable(std::cout, rows);
  if (tsvArg.isSet())
  {
    WriteTsv(tsvPath, rows);
  }
  return 0;
}
} // namespace

int
main(int argc, char * argv[])
{
  try
  {
    return Run(argc, argv);
  }
  catch (const TCLAP::ArgException & e)
  {
    std::cerr << ToolName << ": " << ArgumentErrorLine(e) << std::endl;
    return 1;
  }
  catch (const TCLAP::ExitException & e)
  {
    return e.getExitStatus();
  }
  catch (const MethodError & e)
  {
    std::cerr << ToolName << ": " << e.what() << std::endl;
    return 1;
  }
  catch (const dgi::InputError & e)
  {
    std::cerr << ToolName << ": " << dgi::OneLine(e.what()) << std::endl;
    return 1;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << ToolName << ": " << dgi::OneLine(e.GetDescription()) << std::endl;
    return 1;
  }
  catch (const std::exception & e)
  {
    std::cerr << ToolName << ": " << dgi::OneLine(e.what()) << std::endl;
    return 1;
  }
}
