// DICOM RT structure sets (SOP class 1.2.840.10008.5.1.4.1.1.481.3) in and out, through DCMTK:
// the ROIs' closed planar contours become labelled oriented sections, and the interpolated
// structures go back out as contours on the planes of the output grid.
#ifndef dgiStructureSetIO_h
#define dgiStructureSetIO_h

#include "dgiContourIO.h"
#include "dgiDicomSeries.h"
#include "dgiNamedLabels.h"

#include <map>
#include <string>
#include <vector>

namespace dgi
{

/** An RT structure set as the tools use it. */
struct StructureSet
{
  std::string Path;
  // One per ROI with CLOSED_PLANAR contours, in the order of the StructureSetROISequence: Value
  // 1, 2, ... (its label), Name the ROIName, Colour the ROIDisplayColor, Id the ROINumber,
  // Fields["RTROIInterpretedType"]; Layer 0, or higher where the ROI overlaps one before it.
  NamedLabels Structures;
  // Every structure's contours grouped by plane; a contour's label is its structure's Value.
  std::vector<ContourSection> Sections;
  // What was left out, one line each: POINT and open contours, ROIs without closed contours,
  // invalid contours skipped on request.
  std::vector<std::string> Notes;
  // What a structure set written from this one copies, by DICOM keyword: the patient and study
  // attributes, FrameOfReferenceUID, the referenced study and series, and ContourImages (the
  // referenced series' images: class and instance UIDs, alternately, backslash-separated).
  std::map<std::string, std::string> Source;
};

/** True for a file that may be a DICOM file: extension .dcm, or "DICM" after the 128-byte
 * preamble. */
bool
IsDicomFile(const std::string & path);

/** Reads an RT structure set (explicit or implicit VR, with or without a file meta header).
 * Contours are checked as contour files' are (dgi::GroupContoursIntoSections, `spacing` mm the
 * rasterisation's); a defect (a contour of fewer than three points, ContourData not three
 * numbers a point or disagreeing with NumberOfContourPoints, not planar, self-intersecting, a
 * reference to an ROI that is not declared) throws InputError naming the ROI and the contour,
 * or with `skipInvalidContours` leaves the contour out with a note. Throws InputError for a file
 * DCMTK cannot read, another SOP class, or no CLOSED_PLANAR contour at all. Structures whose
 * contours overlap (pixel centres inside both on some plane) are put in different layers, the
 * later ROI in the first layer where it overlaps nothing. */
StructureSet
ReadStructureSet(const std::string & path, double spacing, bool skipInvalidContours);

/** The SeriesInstanceUID of the image series a structure set references (its
 * RTReferencedSeriesSequence), or empty (also for a file that is not a structure set). */
std::string
ReferencedSeries(const std::string & path);

/** The sections of one layer: the contours of that layer's structures, on the planes that hold
 * any. */
std::vector<ContourSection>
SectionsOfLayer(const StructureSet & set, unsigned int layer);

/** One structure to write: its name, number (Id), colour and interpreted type
 * (Fields["RTROIInterpretedType"]), and its closed planar contours in millimetres. */
struct StructureContours
{
  NamedLabel                                      Structure;
  std::vector<std::vector<std::array<double, 3>>> Contours;
};

/** How a structure set is encoded: explicit VR little endian with a file meta header (the
 * default, what DICOM part 10 asks for), or for tests of readers the older forms. */
struct StructureSetEncoding
{
  bool ImplicitVR = false;
  bool MetaHeader = true;
};

/** Writes an RT structure set (through a temporary file, dgi::WriteAtomically): the structures
 * as ROIs with CLOSED_PLANAR contours; the patient, study, frame of reference and referenced
 * series copied from `source` (the keys of StructureSet::Source; new UIDs where they are
 * missing); a new SOP instance and series. With `images` (the series the contours lie on), the
 * referenced series lists them and each contour references the image in its plane (within half
 * the images' spacing); else the source's list of images (Source["ContourImages"]) is kept.
 * Throws InputError if it cannot be written. */
void
WriteStructureSet(const std::string &                        path,
                  const std::map<std::string, std::string> & source,
                  const std::vector<StructureContours> &     structures,
                  const StructureSetEncoding &               encoding = {},
                  const DicomSeries *                        images = nullptr);

} // namespace dgi

#endif
