// DiscGuidedInterpolationEvaluate: measures the interpolation methods against a dense truth.
// The truth is sparsified (every k-th slice kept along an axis), each method interpolates the
// sparse map, and the result is compared with the truth inside the span of the kept slices:
// Dice, 95% Hausdorff distance, volume error and connected components, per label, for all
// labels together and (with several labels) their mean.
//
//   DiscGuidedInterpolationEvaluate --truth seg.nii.gz --every 4 --methods shape --tsv out.tsv
#include "dgiEvaluation.h"
#include "dgiCommandLine.h"
#include "dgiImageIO.h"
#include "dgiPhantoms.h"
#include "dgiToolSupport.h"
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

using dgi::tools::Fixed;
using dgi::tools::Join;
using dgi::tools::MethodNames;
using dgi::tools::SplitList;

using ImageType = dgi::tools::LabelImage;
using FilterType = itk::DiscGuidedInterpolationImageFilter<ImageType>;
using MethodEnum = FilterType::MethodEnum;

/** A method that failed: reported on one line naming the method, exit status 1. */
class MethodError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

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

std::vector<std::vector<std::string>>
Cells(const std::vector<Row> & rows)
{
  std::vector<std::vector<std::string>> cells;
  for (const auto & row : rows)
  {
    cells.push_back(row.Cells());
  }
  return cells;
}

void
PrintTable(std::ostream & out, const std::vector<Row> & rows)
{
  // Label and method left-aligned, numbers right-aligned.
  dgi::tools::PrintTable(out, Header(), Cells(rows), { true, true });
}

void
WriteTsv(const std::string & path, const std::vector<Row> & rows)
{
  dgi::tools::WriteTsv(path, Header(), Cells(rows));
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
    dgi::tools::CheckTsvPath(tsvPath, truthPath);
  }

  // The truth, restricted to the requested labels.
  const dgi::ImageHeader header = dgi::ReadLabelMapHeader(truthPath, "truth");
  ImageType::Pointer     truth = dgi::tools::ReadTruth(header);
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
  const auto sparsified =
    dgi::tools::Sparsify(truth.GetPointer(), labels, static_cast<unsigned int>(axis), static_cast<unsigned int>(every));
  const ImageType::Pointer sparse = sparsified.Image;
  const auto &             kept = sparsified.Kept;
  if (kept.size() < 2)
  {
    std::ostringstream m;
    m << "keeping every " << every << " slices along axis " << axis << " leaves " << kept.size()
      << " labelled slice(s) of truth " << truthPath << "; interpolation needs at least two (use a smaller --every)";
    throw dgi::InputError(m.str());
  }
  // The annotated slices: every k-th from the first labelled slice to the last kept one that
  // holds a label, including those left empty (the annotator saw no label there).
  const FilterType::SliceListType annotated = sparsified.Annotated;
  // Kept slices holding each label.
  const auto & labelKept = sparsified.LabelKept;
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
  return dgi::RunCommandLineTool(ToolName, [&] { return Run(argc, argv); });
}
