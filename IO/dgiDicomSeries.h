// The geometry of a DICOM image series in a folder (a CT or MR series, read with ITK's GDCM
// reader): the output grid of a structure set's interpolation.
#ifndef dgiDicomSeries_h
#define dgiDicomSeries_h

#include "itkImageBase.h"

#include <array>
#include <string>
#include <vector>

namespace dgi
{

/** One image of a series, as a structure set references it. */
struct ReferencedImage
{
  std::string           ClassUID, InstanceUID;
  std::array<double, 3> Position{}; // ImagePositionPatient, mm
};

struct DicomSeries
{
  itk::ImageBase<3>::Pointer   Grid; // geometry only, no pixels
  std::string                  SeriesInstanceUID;
  std::string                  FrameOfReferenceUID;
  std::size_t                  Files = 0;
  std::vector<ReferencedImage> Images; // in the series' order
};

/** Reads the series in `folder` whose SeriesInstanceUID is `wanted` (if given and present),
 * else the folder's only series. Throws InputError on a folder without DICOM images, with
 * several series and none wanted, or with fewer than two slices. */
DicomSeries
ReadDicomSeries(const std::string & folder, const std::string & wanted = "");

} // namespace dgi

#endif
