// DiscGuidedInterpolationEvaluate: measures the interpolation methods against a dense truth.
// The truth is sparsified (every k-th slice kept along an axis), each method interpolates the
// sparse map, and the result is compared with the truth inside the span of the kept slices:
// Dice, 95% Hausdorff distance, volume error and connected components, per label, for all
// labels together and (with several labels) their mean.
//
//   DiscGuidedInterpolationEvaluate --truth seg.nii.gz --every 4 --methods shape --tsv out.tsv
//   DiscGuidedInterpolationEvaluate --truth seg.nii.gz --fan 10 --methods shape,disc-aligned
//
// With --fan N the truth is cut instead by N oblique planes of a fan (as a rocked ultrasound
// probe gives), rotating about a line along index axis 1 outside the labelled box on the side
// of axis 0, spanning the labelled box along axis 2; the sections are interpolated onto the
// truth's grid and compared inside the fan's span.
#include "dgiEvaluation.h"
#include "dgiCommandLine.h"
#include "dgiImageIO.h"
#include "dgiInterpolationRequest.h"
#include "dgiPhantoms.h"
#include "dgiSections.h"
#include "dgiToolSupport.h"
#include "itkDiscGuidedInterpolationImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkContinuousIndex.h"
#include "itkImageRegionIteratorWithIndex.h"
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
  static const std::vector<std::string> header = { "label",   "method",      "kept",       "dice",
                                                   "hd95_mm", "vol_err_pct", "components", "seconds" };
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

/** Runs one method's filter and returns its wall time; a failure becomes a MethodError naming
 * the method. */
double
TimedUpdate(FilterType * filter, const std::string & method)
{
  try
  {
    const auto start = std::chrono::steady_clock::now();
    filter->Update();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw MethodError("method " + method + " failed: " + dgi::OneLine(e.GetDescription()));
  }
  catch (const std::exception & e)
  {
    throw MethodError("method " + method + " failed: " + dgi::OneLine(e.what()));
  }
}

/** Scores of every label, all labels and their mean, as rows. */
void
AddRows(std::vector<Row> &               rows,
        const ImageType *                result,
        const ImageType *                truth,
        const std::vector<int> &         labels,
        const itk::ImageRegion<3> &      region,
        const std::string &              method,
        const std::vector<std::size_t> & kept,
        std::size_t                      allKept,
        double                           seconds)
{
  auto makeRow = [&](const std::string & label, const std::string & nKept, const dgi::evaluation::Scores & s) {
    Row row;
    row.Label = label;
    row.Method = method;
    row.Kept = nKept;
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
    const auto s = dgi::evaluation::Compare(result, truth, labels[l], region);
    rows.push_back(makeRow(std::to_string(labels[l]), std::to_string(kept[l]), s));
    dice += s.Dice;
    hd95 += s.Hausdorff95;
    volume += s.VolumeErrorPercent;
  }
  rows.push_back(makeRow("all", std::to_string(allKept), dgi::evaluation::Compare(result, truth, 0, region)));
  if (labels.size() > 1)
  {
    const double n = static_cast<double>(labels.size());
    Row          mean;
    mean.Label = "mean";
    mean.Method = method;
    mean.Kept = "-";
    mean.Dice = Fixed(dice / n, 4);
    mean.Hausdorff95 = Fixed(hd95 / n, 2);
    mean.VolumeError = Fixed(volume / n, 2);
    mean.Components = "-";
    mean.Seconds = Fixed(seconds, 3);
    rows.push_back(mean);
  }
}

/** --fan N: oblique sections of a fan cut from the truth, interpolated onto its grid, scored
 * inside the fan's span (both maps cleared outside it). */
int
EvaluateFan(ImageType *                      truth,
            const std::vector<int> &         labels,
            const std::vector<MethodEnum> &  methods,
            const std::vector<std::string> & methodNames,
            int                              count,
            const std::string &              tsvPath,
            int                              threads)
{
  using Vec3 = dgi::sections::Vec3;
  // The labelled box in index space.
  const auto & region = truth->GetLargestPossibleRegion();
  long         lo[3] = { LONG_MAX, LONG_MAX, LONG_MAX }, hi[3] = { LONG_MIN, LONG_MIN, LONG_MIN };
  itk::ImageRegionConstIteratorWithIndex<ImageType> it(truth, region);
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0)
    {
      for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::min<long>(lo[d], it.GetIndex()[d]);
        hi[d] = std::max<long>(hi[d], it.GetIndex()[d]);
      }
    }
  }
  auto physical = [&](double i, double j, double k) {
    itk::ContinuousIndex<double, 3> index;
    index[0] = i;
    index[1] = j;
    index[2] = k;
    ImageType::PointType x;
    truth->TransformContinuousIndexToPhysicalPoint(index, x);
    return Vec3{ { x[0], x[1], x[2] } };
  };
  const auto & direction = truth->GetDirection();
  const auto & spacing = truth->GetSpacing();
  Vec3         e[3];
  for (unsigned int d = 0; d < 3; ++d)
  {
    for (unsigned int r = 0; r < 3; ++r)
    {
      e[d][r] = direction[r][d];
    }
  }
  // The fan's axis: along index axis 1, outside the box on the low side of axis 0 by 0.6 of the
  // box's extent along axis 0 (and 5 voxels), at the box's middle along axis 2.
  const double extent0 = (hi[0] - lo[0] + 1) * spacing[0];
  const Vec3   axisPoint =
    physical(lo[0] - 5.0 - 0.6 * extent0 / spacing[0], 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]));
  // Plane k leaves the axis along cos(a) e0 + sin(a) e2 (dgi::sections::Fan with zero
  // direction e0: its w = e1 x e0 = -e2): the box corners' angles give the span.
  double first = 1e9, last = -1e9, nearest = 1e9, farthest = 0.0;
  for (int c = 0; c < 8; ++c)
  {
    const Vec3 x =
      physical(c & 1 ? hi[0] + 0.5 : lo[0] - 0.5, c & 2 ? hi[1] + 0.5 : lo[1] - 0.5, c & 4 ? hi[2] + 0.5 : lo[2] - 0.5);
    const Vec3   r{ { x[0] - axisPoint[0], x[1] - axisPoint[1], x[2] - axisPoint[2] } };
    const double u = r[0] * e[0][0] + r[1] * e[0][1] + r[2] * e[0][2];
    const double w = r[0] * e[2][0] + r[1] * e[2][1] + r[2] * e[2][2];
    const double a = std::atan2(w, u);
    first = std::min(first, a);
    last = std::max(last, a);
    nearest = std::min(nearest, std::hypot(u, w));
    farthest = std::max(farthest, std::hypot(u, w));
  }
  // Keep the outermost planes a little inside the box's corners (they would cut nothing).
  const double inset = 0.05 * (last - first);
  first += inset;
  last -= inset;
  const double                    pixel = std::min({ spacing[0], spacing[1], spacing[2] });
  const double                    halfLength = 0.5 * (hi[1] - lo[1] + 1) * spacing[1] + 2.0 * pixel;
  const auto                      planes = dgi::sections::Fan(axisPoint,
                                         e[1],
                                         e[0],
                                         -last,
                                         -first,
                                         static_cast<unsigned int>(count),
                                         halfLength,
                                         std::max(0.0, nearest - 2.0 * pixel),
                                         farthest + 2.0 * pixel,
                                         pixel);
  std::vector<ImageType::Pointer> sections;
  std::vector<std::size_t>        kept(labels.size(), 0);
  std::size_t                     nonEmpty = 0;
  for (const auto & plane : planes)
  {
    sections.push_back(dgi::sections::CutSection(truth, plane));
    const int *         p = sections.back()->GetBufferPointer();
    const std::set<int> present(p, p + sections.back()->GetBufferedRegion().GetNumberOfPixels());
    for (std::size_t l = 0; l < labels.size(); ++l)
    {
      kept[l] += present.count(labels[l]);
    }
    nonEmpty += present.size() > 1 || (present.size() == 1 && !present.count(0));
  }
  // The span: angles between the outermost planes, on the object's side of the axis.
  auto inSpan = [&](const itk::Index<3> & index) {
    ImageType::PointType x;
    truth->TransformIndexToPhysicalPoint(index, x);
    const Vec3   r{ { x[0] - axisPoint[0], x[1] - axisPoint[1], x[2] - axisPoint[2] } };
    const double u = r[0] * e[0][0] + r[1] * e[0][1] + r[2] * e[0][2];
    const double w = r[0] * e[2][0] + r[1] * e[2][1] + r[2] * e[2][2];
    const double a = std::atan2(w, u);
    return u > 0.0 && a >= first && a <= last;
  };
  auto clip = [&](ImageType * image) {
    itk::ImageRegionIteratorWithIndex<ImageType> c(image, region);
    for (; !c.IsAtEnd(); ++c)
    {
      if (!inSpan(c.GetIndex()))
      {
        c.Set(0);
      }
    }
  };
  auto clippedTruth = dgi::phantom::DeepCopy(truth);
  clip(clippedTruth);
  std::cout << "fan of " << count << " planes about a line along axis 1, "
            << (last - first) * 180.0 / 3.14159265358979323846 << " degrees in all; " << nonEmpty
            << " sections hold a label; plane spacing across the labelled box "
            << Fixed(nearest * (last - first) / (count - 1), 2) << " to "
            << Fixed(farthest * (last - first) / (count - 1), 2) << " mm" << std::endl;
  std::vector<Row> rows;
  for (std::size_t m = 0; m < methods.size(); ++m)
  {
    auto filter = FilterType::New();
    filter->SetMethod(methods[m]);
    for (const auto & s : sections)
    {
      filter->AddSection(s);
    }
    filter->SetReferenceImage(truth);
    if (threads > 0)
    {
      filter->SetNumberOfWorkUnits(static_cast<itk::ThreadIdType>(threads));
    }
    const double       seconds = TimedUpdate(filter, methodNames[m]);
    ImageType::Pointer result = filter->GetOutput();
    result->DisconnectPipeline();
    clip(result);
    AddRows(rows, result, clippedTruth, labels, region, methodNames[m], kept, nonEmpty, seconds);
  }
  PrintTable(std::cout, rows);
  if (!tsvPath.empty())
  {
    WriteTsv(tsvPath, rows);
  }
  return 0;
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
  TCLAP::ValueArg<std::string> truthArg(
    "", "truth", "Dense truth label map (NRRD, NIfTI or MetaImage).", true, "", "FILE", cmd);
  TCLAP::ValueArg<std::string> axisArg("",
                                       "axis",
                                       "Axis of the kept slices: 0, 1, 2 or auto (default auto, which is axis 2).",
                                       false,
                                       "auto",
                                       "A|auto",
                                       cmd);
  TCLAP::ValueArg<int>         everyArg(
    "", "every", "Keep every K-th slice (K >= 2), starting at the first labelled one.", false, 0, "K", cmd);
  TCLAP::ValueArg<int> fanArg(
    "",
    "fan",
    "Instead of --every: cut the truth with a fan of N >= 2 oblique planes about a line along "
    "axis 1 outside the labelled box, and interpolate those oriented sections.",
    false,
    0,
    "N",
    cmd);
  TCLAP::ValueArg<std::string> methodsArg("",
                                          "methods",
                                          "Comma-separated methods: " + Join(MethodNames(), ", ") + " (default shape).",
                                          false,
                                          "shape",
                                          "m,..",
                                          cmd);
  TCLAP::ValueArg<std::string> labelsArg(
    "",
    "labels",
    "Comma-separated labels to evaluate; the other labels are removed from the truth first (default: "
    "all labels of the truth).",
    false,
    "",
    "L,..",
    cmd);
  TCLAP::ValueArg<std::string> tsvArg(
    "", "tsv", "Also write the table, tab-separated with a header line, to FILE.", false, "", "FILE", cmd);
  TCLAP::ValueArg<int> threadsArg("", "threads", "Threads for ITK (default: ITK's default).", false, 0, "N", cmd);
  cmd.parse(argc, argv);

  // Options first, then the files.
  if (everyArg.isSet() == fanArg.isSet())
  {
    throw dgi::InputError("give one of --every K (parallel slices) and --fan N (oblique sections)");
  }
  if (fanArg.isSet() && (fanArg.getValue() < 2 || fanArg.getValue() > 500))
  {
    throw dgi::InputError("--fan must be between 2 and 500 planes; got " + std::to_string(fanArg.getValue()));
  }
  const int every = fanArg.isSet() ? 2 : everyArg.getValue();
  if (every < 2)
  {
    throw dgi::InputError(
      "--every must be at least 2 (1 would keep every slice, leaving nothing to interpolate); got " +
      std::to_string(every));
  }
  int               axis = 2;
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
    if (!dgi::MethodFromName(name, method))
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

  if (fanArg.isSet())
  {
    return EvaluateFan(truth.GetPointer(),
                       labels,
                       methods,
                       methodNames,
                       fanArg.getValue(),
                       tsvArg.isSet() ? tsvPath : "",
                       threadsArg.isSet() ? threadsArg.getValue() : 0);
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
  const auto   slab =
    dgi::evaluation::Slab(truth.GetPointer(), static_cast<unsigned int>(axis), kept.front(), kept.back());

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
    const double             seconds = TimedUpdate(filter, methodNames[m]);
    std::vector<std::size_t> keptCount;
    for (const auto & list : labelKept)
    {
      keptCount.push_back(list.size());
    }
    AddRows(rows,
            filter->GetOutput(),
            truth.GetPointer(),
            labels,
            slab,
            methodNames[m],
            keptCount,
            annotated.size(),
            seconds);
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
