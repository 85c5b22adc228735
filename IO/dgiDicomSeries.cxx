#include "dgiDicomSeries.h"

#include "dgiImageIO.h"
#include "dgiParts.h"

namespace dgi
{

DicomSeries
ReadDicomSeries(const std::string & folder, const std::string & wanted)
{
  const DicomPart & dicom = LoadDicomPart("reading the DICOM series in " + folder);
  DicomSeries       series;
  std::string       error;
  {
    CaptureConsole console; // GDCM's warnings on the files it skips
    error = dicom.ReadSeries(folder, wanted, series);
  }
  ThrowPartError(OneLine(error)); // ITK's messages span lines
  return series;
}

} // namespace dgi
