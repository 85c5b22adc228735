// DiscGuidedInterpolationPhantom: rasterises one of the analytic phantoms (dgiPhantoms.h) into
// a label map, and optionally a sparse copy of it that keeps every k-th slice, for trying the
// interpolation methods on shapes with a known truth.
//
//   DiscGuidedInterpolationPhantom --shape sphere --size 64 --every 4 truth.nrrd sparse.nrrd
//   DiscGuidedInterpolationPhantom --shape sphere --size 96 --fan 10 truth.nrrd DIR
//
// With --fan N it cuts the phantom exactly with a fan of N planes about an axis outside the
// object (as a rocked ultrasound probe gives) and writes them into DIR as single-slice images
// section00.nrrd ... with a list, sections.txt, and as one tracked sequence, fan.seq.mha.
#include "dgiCommandLine.h"
#include "dgiImageIO.h"
#include "dgiPhantoms.h"
#include "dgiSections.h"

#include <tclap/CmdLine.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const char * const ToolName = "DiscGuidedInterpolationPhantom";

/** TCLAP's error on one line, naming the option where TCLAP knows it. */

std::string
ShapeNames()
{
  std::string names;
  for (const auto & n : dgi::phantom::Names())
  {
    names += (names.empty() ? "" : ", ") + n.first;
  }
  return names;
}

std::string
SliceList(const std::vector<itk::IndexValueType> & slices)
{
  std::ostringstream out;
  for (std::size_t i = 0; i < slices.size(); ++i)
  {
    out << (i ? "," : "") << slices[i];
  }
  return out.str();
}

/** The fan of the oriented-section tests, scaled to the phantom: planes through an axis along y
 * at 0.36 of the box outside it, 36 degrees in all, 1 pixel = 1 voxel. */
int
WriteFan(dgi::phantom::Shape shape,
         int                 size,
         double              spacing,
         int                 count,
         const std::string & truthPath,
         const std::string & folder)
{
  namespace fs = std::filesystem;
  const double L = size * spacing;
  const double s = L / 96.0;
  const double pi = 3.14159265358979323846;
  const auto   planes = dgi::sections::Fan({ { -35.0 * s, 0.5 * L, 0.5 * L } },
                                         { { 0, 1, 0 } },
                                         { { 1, 0, 0 } },
                                         -18.0 * pi / 180.0,
                                         18.0 * pi / 180.0,
                                         static_cast<unsigned int>(count),
                                         0.5 * L + 2 * spacing,
                                         40.0 * s,
                                         140.0 * s,
                                         spacing);
  dgi::CheckOutputPath(truthPath, {});
  if (fs::exists(folder) && !fs::is_directory(folder))
  {
    throw dgi::InputError("SPARSE must be a folder with --fan: " + folder + " is a file");
  }
  fs::create_directories(folder);
  const auto truth = dgi::phantom::Rasterise(shape, static_cast<unsigned int>(size), spacing);
  dgi::WriteImage(truth.GetPointer(), truthPath);
  std::ofstream                                  list(fs::path(folder) / "sections.txt");
  std::vector<dgi::phantom::LabelImage::Pointer> sections;
  for (int k = 0; k < count; ++k)
  {
    std::ostringstream name;
    name << "section" << std::setw(2) << std::setfill('0') << k << ".nrrd";
    sections.push_back(dgi::sections::CutPhantom(shape, static_cast<unsigned int>(size), spacing, planes[k]));
    dgi::WriteImage(sections.back().GetPointer(), (fs::path(folder) / name.str()).string());
    list << name.str() << "\n";
  }
  // The same frames as a tracked sequence (PLUS sequence metafile).
  const bool written = dgi::sections::WriteTrackedSequence((fs::path(folder) / "fan.seq.mha").string(), sections);
  if (!written || !list)
  {
    throw dgi::InputError("cannot write the sections into " + folder);
  }
  std::cout << "wrote " << truthPath << " and a fan of " << count << " sections (" << planes[0].SizeU << " x "
            << planes[0].SizeV << " pixels) into " << folder << ": sections.txt, section00.nrrd ..., fan.seq.mha"
            << std::endl;
  return 0;
}

int
Run(int argc, char * argv[])
{
  TCLAP::CmdLine cmd("Rasterises an analytic phantom into a label map (TRUTH) and, with --every K, a sparse "
                     "copy that keeps every K-th slice along --axis (SPARSE).",
                     ' ',
                     "0.1.0");
  cmd.setExceptionHandling(false);
  TCLAP::ValueArg<std::string> shapeArg("", "shape", "Phantom: " + ShapeNames() + ".", true, "", "NAME", cmd);
  TCLAP::ValueArg<int>         sizeArg("", "size", "Voxels along each axis (default 96).", false, 96, "N", cmd);
  TCLAP::ValueArg<double>      spacingArg("", "spacing", "Voxel spacing in mm (default 1).", false, 1.0, "MM", cmd);
  TCLAP::ValueArg<int>         everyArg("",
                                "every",
                                "Also write SPARSE, keeping every K-th slice (K >= 2) from the first labelled one.",
                                false,
                                0,
                                "K",
                                cmd);
  TCLAP::ValueArg<int>         fanArg("",
                              "fan",
                              "Instead of SPARSE, write N >= 2 exact oriented sections on a fan of planes into the "
                                      "folder SPARSE (single-slice images, sections.txt, fan.seq.mha).",
                              false,
                              0,
                              "N",
                              cmd);
  TCLAP::ValueArg<int> axisArg("", "axis", "Axis of the kept slices: 0, 1 or 2 (default 2).", false, 2, "A", cmd);
  TCLAP::UnlabeledValueArg<std::string> truthArg(
    "truth", "Output: the phantom (.nrrd, .nii.gz, .mha, ...).", true, "", "TRUTH", cmd);
  TCLAP::UnlabeledValueArg<std::string> sparseArg(
    "sparse", "Output with --every: the sparse copy.", false, "", "SPARSE", cmd);
  cmd.parse(argc, argv);

  dgi::phantom::Shape shape;
  if (!dgi::phantom::FromName(shapeArg.getValue(), shape))
  {
    throw dgi::InputError("unknown --shape '" + shapeArg.getValue() + "'; valid shapes: " + ShapeNames());
  }
  const int size = sizeArg.getValue();
  if (size < 2 || size > 1024)
  {
    throw dgi::InputError("--size must be between 2 and 1024 voxels; got " + std::to_string(size));
  }
  const double spacing = spacingArg.getValue();
  if (!std::isfinite(spacing) || !(spacing > 0.0))
  {
    throw dgi::InputError("--spacing must be a positive number of mm; got " + std::to_string(spacing));
  }
  const int axis = axisArg.getValue();
  if (axis < 0 || axis > 2)
  {
    throw dgi::InputError("--axis must be 0, 1 or 2; got " + std::to_string(axis));
  }
  if (fanArg.isSet())
  {
    if (everyArg.isSet())
    {
      throw dgi::InputError("--fan and --every are alternatives; give one");
    }
    if (fanArg.getValue() < 2 || fanArg.getValue() > 200)
    {
      throw dgi::InputError("--fan must be between 2 and 200 planes; got " + std::to_string(fanArg.getValue()));
    }
    if (!sparseArg.isSet())
    {
      throw dgi::InputError("--fan needs a folder, SPARSE, for the sections");
    }
    return WriteFan(shape, size, spacing, fanArg.getValue(), truthArg.getValue(), sparseArg.getValue());
  }
  const bool sparse = everyArg.isSet();
  if (sparse && everyArg.getValue() < 2)
  {
    throw dgi::InputError("--every must be at least 2 (1 would keep every slice); got " +
                          std::to_string(everyArg.getValue()));
  }
  if (sparse && !sparseArg.isSet())
  {
    throw dgi::InputError("--every needs a second output file, SPARSE, for the sparse copy");
  }
  if (!sparse && sparseArg.isSet())
  {
    throw dgi::InputError("a second output file (" + sparseArg.getValue() + ") needs --every K");
  }
  const std::string truthPath = truthArg.getValue();
  const std::string sparsePath = sparseArg.getValue();
  dgi::CheckOutputPath(truthPath, {});
  if (sparse)
  {
    dgi::CheckOutputPath(sparsePath, { truthPath });
    if (sparsePath == truthPath)
    {
      throw dgi::InputError("TRUTH and SPARSE are the same file: " + truthPath);
    }
  }

  const auto truth = dgi::phantom::Rasterise(shape, static_cast<unsigned int>(size), spacing);
  dgi::WriteImage(truth.GetPointer(), truthPath);
  std::ostringstream line;
  line << "wrote " << shapeArg.getValue() << " (" << size << "^3 voxels of " << spacing << " mm) to " << truthPath;
  if (sparse)
  {
    using LabelImage = dgi::phantom::LabelImage;
    auto copy = LabelImage::New();
    copy->SetRegions(truth->GetLargestPossibleRegion());
    copy->CopyInformation(truth);
    copy->Allocate();
    std::copy(truth->GetBufferPointer(),
              truth->GetBufferPointer() + truth->GetBufferedRegion().GetNumberOfPixels(),
              copy->GetBufferPointer());
    const auto kept = dgi::phantom::KeepEveryKthSlice(
      copy.GetPointer(), static_cast<unsigned int>(axis), static_cast<unsigned int>(everyArg.getValue()));
    dgi::WriteImage(copy.GetPointer(), sparsePath);
    line << "; every " << everyArg.getValue() << " slices along axis " << axis << " to " << sparsePath << ", kept "
         << kept.size() << " slices: " << SliceList(kept);
  }
  std::cout << line.str() << std::endl;
  return 0;
}
} // namespace

int
main(int argc, char * argv[])
{
  return dgi::RunCommandLineTool(ToolName, [&] { return Run(argc, argv); });
}
