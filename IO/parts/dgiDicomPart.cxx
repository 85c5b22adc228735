// The GDCM part of the I/O library (dgiParts.h): DICOM image series read with ITK's GDCM
// reader, and ITK's GDCM image IO registered for single DICOM images. Built as the module
// DiscGuidedInterpolationDICOM that the tools load on first use, and linked into the Python
// module.
#include "dgiInputError.h"
#include "dgiPartExport.h"
#include "dgiParts.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMImageIOFactory.h"
#include "itkGDCMSeriesFileNames.h"
#include "itkImage.h"
#include "itkImageSeriesReader.h"
#include "itkMetaDataObject.h"

#include <algorithm>
#include <cmath>

namespace dgi
{
namespace
{
DicomSeries
ReadSeriesOrThrow(const std::string & folder, const std::string & wanted)
{
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(false); // one series per SeriesInstanceUID
  names->SetDirectory(folder);
  const auto & series = names->GetSeriesUIDs();
  if (series.empty())
  {
    throw InputError("reference folder " + folder + " holds no DICOM image series");
  }
  std::string chosen;
  if (!wanted.empty() && std::find(series.begin(), series.end(), wanted) != series.end())
  {
    chosen = wanted;
  }
  else if (series.size() == 1)
  {
    chosen = series.front();
  }
  else
  {
    std::string list;
    for (const auto & s : series)
    {
      list += (list.empty() ? "" : ", ") + s;
    }
    throw InputError("reference folder " + folder + " holds " + std::to_string(series.size()) + " DICOM series (" +
                     list + ") and none is the one the structure set references" +
                     (wanted.empty() ? "" : " (" + wanted + ")") + "; give the folder of one series");
  }
  const auto files = names->GetFileNames(chosen);
  if (files.size() < 2)
  {
    throw InputError("reference series " + chosen + " in " + folder + " has " + std::to_string(files.size()) +
                     " image; a grid needs at least two slices");
  }
  using Image = itk::Image<short, 3>;
  auto io = itk::GDCMImageIO::New();
  auto reader = itk::ImageSeriesReader<Image>::New();
  reader->SetImageIO(io);
  reader->SetFileNames(files);
  try
  {
    reader->UpdateOutputInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw InputError("cannot read the reference series in " + folder + ": " + std::string(e.GetDescription()));
  }
  DicomSeries result;
  auto        grid = itk::Image<unsigned char, 3>::New();
  grid->CopyInformation(reader->GetOutput());
  grid->SetRegions(reader->GetOutput()->GetLargestPossibleRegion());
  result.Grid = grid.GetPointer();
  result.SeriesInstanceUID = chosen;
  result.Files = files.size();
  std::string frame;
  if (itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), "0020|0052", frame))
  {
    const auto end = frame.find_last_not_of(std::string(" \0", 2));
    result.FrameOfReferenceUID = end == std::string::npos ? std::string() : frame.substr(0, end + 1);
  }
  // Each image's SOP class, instance and position, for the structure set's references to it.
  for (const auto & file : files)
  {
    auto one = itk::GDCMImageIO::New();
    one->SetFileName(file);
    try
    {
      one->ReadImageInformation();
    }
    catch (const itk::ExceptionObject &)
    {
      continue;
    }
    ReferencedImage image;
    const auto &    d = one->GetMetaDataDictionary();
    auto            value = [&d](const char * tag) {
      std::string v;
      itk::ExposeMetaData<std::string>(d, tag, v);
      const auto end = v.find_last_not_of(std::string(" \0", 2));
      return end == std::string::npos ? std::string() : v.substr(0, end + 1);
    };
    image.ClassUID = value("0008|0016");
    image.InstanceUID = value("0008|0018");
    for (unsigned int r = 0; r < 3; ++r)
    {
      image.Position[r] = one->GetOrigin(r);
    }
    if (!image.ClassUID.empty() && !image.InstanceUID.empty())
    {
      result.Images.push_back(image);
    }
  }
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (!(grid->GetSpacing()[d] > 0.0) || !std::isfinite(grid->GetSpacing()[d]))
    {
      throw InputError("reference series in " + folder + " has spacing " + std::to_string(grid->GetSpacing()[d]) +
                       " on axis " + std::to_string(d));
    }
  }
  return result;
}

std::string
ReadSeries(const std::string & folder, const std::string & wanted, DicomSeries & series)
{
  return PartError([&] { series = ReadSeriesOrThrow(folder, wanted); });
}

const DicomPart Part{ PartsInterfaceVersion, &ReadSeries };
} // namespace
} // namespace dgi

extern "C" DGI_PART_EXPORT const void *
dgiDicomPart()
{
  // ITK's image readers find GDCM's IO through the factory from now on (once only).
  static const bool registered = [] {
    itk::GDCMImageIOFactory::RegisterOneFactory();
    return true;
  }();
  (void)registered;
  return &dgi::Part;
}
