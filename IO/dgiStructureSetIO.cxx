#include "dgiStructureSetIO.h"

#include "dgiImageIO.h"
#include "dgiContourTracing.h"
#include "dgiInputError.h"
#include "dgiText.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace dgi
{
namespace
{
/** DCMTK logs warnings (a missing type 1 attribute, say) on stderr: only fatal errors, so that a
 * tool's message stays one line. */
void
QuietDCMTK()
{
  static const bool once = [] {
    OFLog::configure(OFLogger::FATAL_LOG_LEVEL);
    return true;
  }();
  (void)once;
}

std::string
StringOf(DcmItem * item, const DcmTagKey & tag)
{
  OFString value;
  if (item && item->findAndGetOFStringArray(tag, value).good())
  {
    return std::string(value.c_str());
  }
  return "";
}

DcmItem *
FirstItem(DcmItem * item, const DcmTagKey & sequence)
{
  DcmItem * first = nullptr;
  if (item && item->findAndGetSequenceItem(sequence, first, 0).good())
  {
    return first;
  }
  return nullptr;
}

/** The items of a sequence (none if absent). */
std::vector<DcmItem *>
ItemsOf(DcmItem * item, const DcmTagKey & sequence)
{
  std::vector<DcmItem *> items;
  DcmSequenceOfItems *   sq = nullptr;
  if (item && item->findAndGetSequence(sequence, sq).good() && sq)
  {
    for (unsigned long k = 0; k < sq->card(); ++k)
    {
      items.push_back(sq->getItem(k));
    }
  }
  return items;
}

/** An integer string (IS) as a long long; false if absent or not an integer. */
bool
IntegerOf(DcmItem * item, const DcmTagKey & tag, long long & value)
{
  const std::string text = StringOf(item, tag);
  if (text.empty())
  {
    return false;
  }
  errno = 0;
  char * end = nullptr;
  value = std::strtoll(text.c_str(), &end, 10);
  while (end && (*end == ' '))
  {
    ++end;
  }
  return errno == 0 && end && *end == '\0';
}

/** Copies the attributes a structure set written from this one keeps. */
void
ReadSource(DcmDataset * data, StructureSet & set)
{
  const std::pair<const char *, DcmTagKey> copied[] = {
    { "PatientName", DCM_PatientName },
    { "PatientID", DCM_PatientID },
    { "PatientBirthDate", DCM_PatientBirthDate },
    { "PatientSex", DCM_PatientSex },
    { "StudyInstanceUID", DCM_StudyInstanceUID },
    { "StudyDate", DCM_StudyDate },
    { "StudyTime", DCM_StudyTime },
    { "StudyID", DCM_StudyID },
    { "AccessionNumber", DCM_AccessionNumber },
    { "ReferringPhysicianName", DCM_ReferringPhysicianName },
    { "StructureSetLabel", DCM_StructureSetLabel },
    { "SpecificCharacterSet", DCM_SpecificCharacterSet },
  };
  for (const auto & c : copied)
  {
    set.Source[c.first] = StringOf(data, c.second);
  }
  DcmItem * frame = FirstItem(data, DCM_ReferencedFrameOfReferenceSequence);
  set.Source["FrameOfReferenceUID"] = StringOf(frame, DCM_FrameOfReferenceUID);
  DcmItem * study = FirstItem(frame, DCM_RTReferencedStudySequence);
  set.Source["ReferencedStudySOPInstanceUID"] = StringOf(study, DCM_ReferencedSOPInstanceUID);
  DcmItem * series = FirstItem(study, DCM_RTReferencedSeriesSequence);
  set.Source["ReferencedSeriesInstanceUID"] = StringOf(series, DCM_SeriesInstanceUID);
  std::string images;
  for (DcmItem * image : ItemsOf(series, DCM_ContourImageSequence))
  {
    const std::string cls = StringOf(image, DCM_ReferencedSOPClassUID),
                      uid = StringOf(image, DCM_ReferencedSOPInstanceUID);
    if (!cls.empty() && !uid.empty())
    {
      images += (images.empty() ? "" : "\\") + cls + "\\" + uid;
    }
  }
  set.Source["ContourImages"] = images;
}

struct Roi
{
  std::string                Number, Name;
  std::array<double, 3>      Colour{ 0.5, 0.5, 0.5 };
  bool                       HasColour = false;
  std::string                Type;
  std::vector<PlanarContour> Contours;
  std::map<std::string, int> Skipped; // geometric type -> contours left out
};

/** One ROI's contours from its ROIContourSequence item. Defects throw, or (skipping) become
 * notes. */
void
ReadContours(DcmItem * item, Roi & roi, const std::string & path, bool skip, std::vector<std::string> & notes)
{
  const std::string name = path + ": ROI '" + roi.Name + "' (number " + roi.Number + ")";
  const auto        colour = StringOf(item, DCM_ROIDisplayColor);
  {
    long long          rgb[3];
    std::istringstream in(colour);
    char               sep1 = 0, sep2 = 0;
    if (in >> rgb[0] >> sep1 >> rgb[1] >> sep2 >> rgb[2] && sep1 == '\\' && sep2 == '\\')
    {
      roi.HasColour = true;
      for (unsigned int c = 0; c < 3; ++c)
      {
        roi.Colour[c] = static_cast<double>(std::clamp(rgb[c], 0ll, 255ll)) / 255.0;
      }
    }
  }
  const auto contours = ItemsOf(item, DCM_ContourSequence);
  for (std::size_t k = 0; k < contours.size(); ++k)
  {
    DcmItem *         contour = contours[k];
    const std::string where = name + ", contour " + std::to_string(k);
    std::string       type = StringOf(contour, DCM_ContourGeometricType);
    if (type != "CLOSED_PLANAR")
    {
      ++roi.Skipped[type.empty() ? "untyped" : type];
      continue;
    }
    try
    {
      DcmElement * element = nullptr;
      if (contour->findAndGetElement(DCM_ContourData, element).bad() || !element)
      {
        throw InputError(where + " has no ContourData");
      }
      OFVector<Float64> values;
      auto *            ds = dynamic_cast<DcmDecimalString *>(element);
      if (!ds || ds->getFloat64Vector(values).bad())
      {
        throw InputError(where + ": its ContourData are not decimal numbers");
      }
      if (values.size() % 3 != 0)
      {
        throw InputError(where + ": its ContourData hold " + std::to_string(values.size()) +
                         " numbers, not three a point");
      }
      long long count = 0;
      if (IntegerOf(contour, DCM_NumberOfContourPoints, count) && count != static_cast<long long>(values.size() / 3))
      {
        throw InputError(where + ": NumberOfContourPoints is " + std::to_string(count) + " but its ContourData hold " +
                         std::to_string(values.size() / 3) + " points");
      }
      PlanarContour planar;
      planar.Name = where;
      for (std::size_t p = 0; p + 2 < values.size(); p += 3)
      {
        const std::array<double, 3> point{ values[p], values[p + 1], values[p + 2] };
        if (!std::isfinite(point[0]) || !std::isfinite(point[1]) || !std::isfinite(point[2]))
        {
          throw InputError(where + " has a point that is not finite");
        }
        // A repeated closing point (some systems write one) is the same contour.
        if (!(p + 3 == values.size() && !planar.Points.empty() && point == planar.Points.front()))
        {
          planar.Points.push_back(point);
        }
      }
      if (planar.Points.size() < 3)
      {
        throw InputError(where + " has " + std::to_string(planar.Points.size()) +
                         " points; a closed planar contour needs at least three");
      }
      roi.Contours.push_back(std::move(planar));
    }
    catch (const InputError & e)
    {
      if (!skip)
      {
        throw InputError(std::string(e.what()) + " (--skip-invalid-contours leaves such contours out)");
      }
      notes.push_back(std::string("skipped ") + e.what());
    }
  }
}

/** Layers: each structure in the first layer where its contours overlap no other's. */
void
AssignLayers(StructureSet & set, double spacing)
{
  std::set<std::pair<unsigned long, unsigned long>> overlaps;
  for (const auto & section : set.Sections)
  {
    for (const auto & pair : OverlappingLabels(section, spacing))
    {
      overlaps.insert({ std::min(pair.first, pair.second), std::max(pair.first, pair.second) });
    }
  }
  for (std::size_t s = 0; s < set.Structures.size(); ++s)
  {
    NamedLabel & label = set.Structures[s];
    for (unsigned int layer = 0;; ++layer)
    {
      bool free = true;
      for (std::size_t t = 0; t < s && free; ++t)
      {
        const NamedLabel & other = set.Structures[t];
        free = !(other.Layer == layer &&
                 overlaps.count({ std::min(other.Value, label.Value), std::max(other.Value, label.Value) }));
      }
      if (free)
      {
        label.Layer = layer;
        break;
      }
    }
  }
}
} // namespace

bool
IsDicomFile(const std::string & path)
{
  if (EndsWithIgnoringCase(path, ".dcm"))
  {
    return true;
  }
  std::ifstream in(path, std::ios::binary);
  char          head[132] = {};
  in.read(head, sizeof(head));
  return in.gcount() == 132 && std::string(head + 128, 4) == "DICM";
}

StructureSet
ReadStructureSet(const std::string & path, double spacing, bool skipInvalidContours)
{
  QuietDCMTK();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
  {
    throw InputError("structure set does not exist: " + path);
  }
  DcmFileFormat     file;
  const OFCondition status = file.loadFile(path.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_autoDetect);
  if (status.bad())
  {
    throw InputError("cannot read " + path + " as DICOM: " + status.text());
  }
  DcmDataset *      data = file.getDataset();
  const std::string sopClass = StringOf(data, DCM_SOPClassUID);
  if (sopClass != UID_RTStructureSetStorage)
  {
    const char * known = sopClass.empty() ? nullptr : dcmFindNameOfUID(sopClass.c_str());
    throw InputError(path + " is " +
                     (sopClass.empty() ? std::string("a DICOM file without SOPClassUID")
                                       : "a DICOM " + std::string(known ? known : sopClass) + " file") +
                     ", not an RT structure set (SOP class " + UID_RTStructureSetStorage + ")");
  }
  StructureSet set;
  set.Path = path;
  ReadSource(data, set);
  // The ROIs as declared, in order.
  std::vector<Roi> rois;
  for (DcmItem * item : ItemsOf(data, DCM_StructureSetROISequence))
  {
    Roi roi;
    roi.Number = StringOf(item, DCM_ROINumber);
    roi.Name = StringOf(item, DCM_ROIName);
    if (roi.Name.empty())
    {
      roi.Name = "ROI " + roi.Number;
    }
    rois.push_back(roi);
  }
  if (rois.empty())
  {
    throw InputError(path + " declares no ROI (its StructureSetROISequence is empty or missing)");
  }
  for (DcmItem * item : ItemsOf(data, DCM_RTROIObservationsSequence))
  {
    const std::string number = StringOf(item, DCM_ReferencedROINumber);
    for (auto & roi : rois)
    {
      if (roi.Number == number)
      {
        roi.Type = StringOf(item, DCM_RTROIInterpretedType);
      }
    }
  }
  const auto roiContours = ItemsOf(data, DCM_ROIContourSequence);
  for (std::size_t k = 0; k < roiContours.size(); ++k)
  {
    const std::string number = StringOf(roiContours[k], DCM_ReferencedROINumber);
    auto              it = std::find_if(rois.begin(), rois.end(), [&](const Roi & r) { return r.Number == number; });
    if (it == rois.end())
    {
      const std::string message = path + ": ROIContourSequence item " + std::to_string(k) + " refers to ROI number '" +
                                  number + "', which the StructureSetROISequence does not declare";
      if (!skipInvalidContours)
      {
        throw InputError(message + " (--skip-invalid-contours leaves its contours out)");
      }
      set.Notes.push_back("skipped: " + message);
      continue;
    }
    ReadContours(roiContours[k], *it, path, skipInvalidContours, set.Notes);
  }
  // Structures: the ROIs with closed planar contours, labels 1, 2, ... in ROI order.
  std::vector<PlanarContour> contours;
  for (auto & roi : rois)
  {
    for (const auto & skipped : roi.Skipped)
    {
      set.Notes.push_back("ROI '" + roi.Name + "' (number " + roi.Number + "): " + std::to_string(skipped.second) +
                          " " + skipped.first + " contour" + (skipped.second > 1 ? "s" : "") +
                          " left out (only CLOSED_PLANAR contours are interpolated)");
    }
    if (roi.Contours.empty())
    {
      if (roi.Skipped.empty())
      {
        set.Notes.push_back("ROI '" + roi.Name + "' (number " + roi.Number + ") has no contours");
      }
      continue;
    }
    NamedLabel label;
    label.Value = set.Structures.size() + 1;
    label.Name = roi.Name;
    label.Colour = roi.Colour;
    label.HasColour = roi.HasColour;
    label.Id = roi.Number;
    label.Fields["RTROIInterpretedType"] = roi.Type;
    for (auto & c : roi.Contours)
    {
      c.Label = static_cast<unsigned long>(label.Value);
      contours.push_back(std::move(c));
    }
    set.Structures.push_back(label);
  }
  if (set.Structures.size() > 65535)
  {
    throw InputError(path + " holds more than 65535 structures with closed contours");
  }
  std::vector<std::string> skipped;
  set.Sections = GroupContoursIntoSections(contours, spacing, skipInvalidContours ? &skipped : nullptr);
  for (const auto & s : skipped)
  {
    set.Notes.push_back("skipped " + s);
  }
  if (set.Sections.empty())
  {
    throw InputError(path + " holds no CLOSED_PLANAR contour to interpolate (" + std::to_string(rois.size()) +
                     " ROIs: POINT or open contours only, or none)");
  }
  AssignLayers(set, spacing);
  return set;
}

std::string
ReferencedSeries(const std::string & path)
{
  QuietDCMTK();
  DcmFileFormat file;
  if (file.loadFile(path.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_autoDetect).bad())
  {
    return "";
  }
  DcmItem * frame = FirstItem(file.getDataset(), DCM_ReferencedFrameOfReferenceSequence);
  DcmItem * study = FirstItem(frame, DCM_RTReferencedStudySequence);
  return StringOf(FirstItem(study, DCM_RTReferencedSeriesSequence), DCM_SeriesInstanceUID);
}

std::vector<ContourSection>
SectionsOfLayer(const StructureSet & set, unsigned int layer)
{
  std::set<unsigned long> labels;
  for (const auto & s : set.Structures)
  {
    if (s.Layer == layer)
    {
      labels.insert(static_cast<unsigned long>(s.Value));
    }
  }
  std::vector<ContourSection> sections;
  for (const auto & section : set.Sections)
  {
    ContourSection kept = section;
    kept.Labels.clear();
    kept.Contours.clear();
    for (std::size_t c = 0; c < section.Contours.size(); ++c)
    {
      if (labels.count(section.Labels[c]))
      {
        kept.Labels.push_back(section.Labels[c]);
        kept.Contours.push_back(section.Contours[c]);
      }
    }
    if (!kept.Contours.empty())
    {
      sections.push_back(std::move(kept));
    }
  }
  return sections;
}

namespace
{
std::string
NewUID()
{
  char uid[100];
  dcmGenerateUniqueIdentifier(uid, SITE_INSTANCE_UID_ROOT);
  return uid;
}

/** The value of `key` in `source`, or `fallback` where it is missing or empty. */
std::string
SourceValue(const std::map<std::string, std::string> & source, const std::string & key, const std::string & fallback)
{
  const auto it = source.find(key);
  return it == source.end() || it->second.empty() ? fallback : it->second;
}

void
Put(DcmItem * item, const DcmTagKey & tag, const std::string & value)
{
  const OFCondition status = item->putAndInsertOFStringArray(tag, value.c_str());
  if (status.bad())
  {
    throw InputError("cannot encode " + std::string(DcmTag(tag).getTagName()) + " '" + value + "': " + status.text());
  }
}

/** A number as a DS value (at most 16 characters). */
std::string
Decimal(double v)
{
  char text[32];
  for (int digits = 10; digits > 1; --digits)
  {
    std::snprintf(text, sizeof(text), "%.*g", digits, v);
    if (std::strlen(text) <= 16)
    {
      break;
    }
  }
  return text;
}
} // namespace

void
WriteStructureSet(const std::string &                        path,
                  const std::map<std::string, std::string> & source,
                  const std::vector<StructureContours> &     structures,
                  const StructureSetEncoding &               encoding,
                  const DicomSeries *                        images)
{
  QuietDCMTK();
  DcmFileFormat     file;
  DcmDataset *      data = file.getDataset();
  const std::string instance = NewUID();
  const std::string frame = SourceValue(source, "FrameOfReferenceUID", NewUID());
  char              date[16], time[16];
  {
    const std::time_t now = std::time(nullptr);
    std::tm           local{};
#ifdef _WIN32
    localtime_s(&local, &now);
#else
    localtime_r(&now, &local);
#endif
    std::strftime(date, sizeof(date), "%Y%m%d", &local);
    std::strftime(time, sizeof(time), "%H%M%S", &local);
  }
  // SOP common, patient, general study, RT series, general equipment.
  Put(data, DCM_SpecificCharacterSet, SourceValue(source, "SpecificCharacterSet", "ISO_IR 192"));
  Put(data, DCM_SOPClassUID, UID_RTStructureSetStorage);
  Put(data, DCM_SOPInstanceUID, instance);
  Put(data, DCM_InstanceCreationDate, date);
  Put(data, DCM_InstanceCreationTime, time);
  Put(data, DCM_PatientName, SourceValue(source, "PatientName", ""));
  Put(data, DCM_PatientID, SourceValue(source, "PatientID", ""));
  Put(data, DCM_PatientBirthDate, SourceValue(source, "PatientBirthDate", ""));
  Put(data, DCM_PatientSex, SourceValue(source, "PatientSex", ""));
  Put(data, DCM_StudyInstanceUID, SourceValue(source, "StudyInstanceUID", NewUID()));
  Put(data, DCM_StudyDate, SourceValue(source, "StudyDate", ""));
  Put(data, DCM_StudyTime, SourceValue(source, "StudyTime", ""));
  Put(data, DCM_ReferringPhysicianName, SourceValue(source, "ReferringPhysicianName", ""));
  Put(data, DCM_StudyID, SourceValue(source, "StudyID", ""));
  Put(data, DCM_AccessionNumber, SourceValue(source, "AccessionNumber", ""));
  Put(data, DCM_Modality, "RTSTRUCT");
  Put(data, DCM_SeriesInstanceUID, NewUID());
  Put(data, DCM_SeriesNumber, "1");
  Put(data, DCM_SeriesDescription, "Interpolated (DiscGuidedInterpolation)");
  Put(data, DCM_OperatorsName, "");
  Put(data, DCM_Manufacturer, "DiscGuidedInterpolation");
  Put(data, DCM_InstanceNumber, "1");
  // Structure set: its frame of reference and the series it was drawn on.
  Put(data, DCM_StructureSetLabel, SourceValue(source, "StructureSetLabel", "Interpolated").substr(0, 16));
  Put(data, DCM_StructureSetDate, date);
  Put(data, DCM_StructureSetTime, time);
  DcmItem * frameItem = nullptr;
  data->findOrCreateSequenceItem(DCM_ReferencedFrameOfReferenceSequence, frameItem, 0);
  Put(frameItem, DCM_FrameOfReferenceUID, frame);
  // The images the contours were drawn on: the reference series read, or the source's list.
  std::vector<std::pair<std::string, std::string>> referenced;
  if (images)
  {
    for (const auto & image : images->Images)
    {
      referenced.push_back({ image.ClassUID, image.InstanceUID });
    }
  }
  else
  {
    std::stringstream list(SourceValue(source, "ContourImages", ""));
    std::string       cls, uid;
    while (std::getline(list, cls, '\\') && std::getline(list, uid, '\\'))
    {
      referenced.push_back({ cls, uid });
    }
  }
  const std::string study =
    SourceValue(source, "ReferencedStudySOPInstanceUID", SourceValue(source, "StudyInstanceUID", ""));
  const std::string series = images && !images->SeriesInstanceUID.empty()
                               ? images->SeriesInstanceUID
                               : SourceValue(source, "ReferencedSeriesInstanceUID", "");
  if (!study.empty() && !series.empty())
  {
    DcmItem * studyItem = nullptr;
    frameItem->findOrCreateSequenceItem(DCM_RTReferencedStudySequence, studyItem, 0);
    Put(studyItem, DCM_ReferencedSOPClassUID, UID_RETIRED_DetachedStudyManagementSOPClass);
    Put(studyItem, DCM_ReferencedSOPInstanceUID, study);
    DcmItem * seriesItem = nullptr;
    studyItem->findOrCreateSequenceItem(DCM_RTReferencedSeriesSequence, seriesItem, 0);
    Put(seriesItem, DCM_SeriesInstanceUID, series);
    for (std::size_t k = 0; k < referenced.size(); ++k)
    {
      DcmItem * imageItem = nullptr;
      seriesItem->findOrCreateSequenceItem(DCM_ContourImageSequence, imageItem, static_cast<signed long>(k));
      Put(imageItem, DCM_ReferencedSOPClassUID, referenced[k].first);
      Put(imageItem, DCM_ReferencedSOPInstanceUID, referenced[k].second);
    }
  }
  // The image in a contour's plane: the one whose position lies within half the images' spacing
  // of the plane (along its normal).
  auto imageInPlane = [images](const Contour3D & contour) -> const ReferencedImage * {
    if (!images || images->Images.size() < 2 || contour.size() < 3)
    {
      return nullptr;
    }
    const auto &          a = contour[0];
    std::array<double, 3> n{ 0, 0, 0 };
    for (std::size_t k = 0; k < contour.size(); ++k)
    {
      const auto & p = contour[k];
      const auto & q = contour[(k + 1) % contour.size()];
      n[0] += (p[1] - q[1]) * (p[2] + q[2]);
      n[1] += (p[2] - q[2]) * (p[0] + q[0]);
      n[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(length > 0.0))
    {
      return nullptr;
    }
    auto along = [&](const std::array<double, 3> & x) { return (x[0] * n[0] + x[1] * n[1] + x[2] * n[2]) / length; };
    const double            step = std::abs(along(images->Images[1].Position) - along(images->Images[0].Position));
    const ReferencedImage * best = nullptr;
    double                  nearest = 0.5 * step;
    for (const auto & image : images->Images)
    {
      const double d = std::abs(along(image.Position) - along(a));
      if (d <= nearest)
      {
        nearest = d;
        best = &image;
      }
    }
    return best;
  };
  for (std::size_t k = 0; k < structures.size(); ++k)
  {
    const NamedLabel & s = structures[k].Structure;
    const std::string  number = s.Id.empty() ? std::to_string(k + 1) : s.Id;
    DcmItem *          roi = nullptr;
    data->findOrCreateSequenceItem(DCM_StructureSetROISequence, roi, static_cast<signed long>(k));
    Put(roi, DCM_ROINumber, number);
    Put(roi, DCM_ReferencedFrameOfReferenceUID, frame);
    Put(roi, DCM_ROIName, s.Name);
    Put(roi, DCM_ROIGenerationAlgorithm, "SEMIAUTOMATIC");
    DcmItem * contourRoi = nullptr;
    data->findOrCreateSequenceItem(DCM_ROIContourSequence, contourRoi, static_cast<signed long>(k));
    const auto channel = [&s](unsigned int c) {
      return std::to_string(static_cast<int>(std::lround(std::clamp(s.Colour[c], 0.0, 1.0) * 255.0)));
    };
    Put(contourRoi, DCM_ROIDisplayColor, channel(0) + "\\" + channel(1) + "\\" + channel(2));
    Put(contourRoi, DCM_ReferencedROINumber, number);
    const auto & contours = structures[k].Contours;
    if (!contours.empty())
    {
      // ContourSequence is optional (type 3): a structure with no contour left has none.
      DcmSequenceOfItems * sequence = new DcmSequenceOfItems(DCM_ContourSequence);
      contourRoi->insert(sequence, true);
      for (std::size_t c = 0; c < contours.size(); ++c)
      {
        auto * item = new DcmItem();
        sequence->append(item);
        Put(item, DCM_ContourNumber, std::to_string(c + 1));
        if (const ReferencedImage * image = imageInPlane(contours[c]))
        {
          DcmItem * imageItem = nullptr;
          item->findOrCreateSequenceItem(DCM_ContourImageSequence, imageItem, 0);
          Put(imageItem, DCM_ReferencedSOPClassUID, image->ClassUID);
          Put(imageItem, DCM_ReferencedSOPInstanceUID, image->InstanceUID);
        }
        Put(item, DCM_ContourGeometricType, "CLOSED_PLANAR");
        Put(item, DCM_NumberOfContourPoints, std::to_string(contours[c].size()));
        std::string values;
        for (const auto & p : contours[c])
        {
          for (const double v : p)
          {
            values += (values.empty() ? "" : "\\") + Decimal(v);
          }
        }
        Put(item, DCM_ContourData, values);
      }
    }
    DcmItem * observation = nullptr;
    data->findOrCreateSequenceItem(DCM_RTROIObservationsSequence, observation, static_cast<signed long>(k));
    Put(observation, DCM_ObservationNumber, std::to_string(k + 1));
    Put(observation, DCM_ReferencedROINumber, number);
    const auto type = s.Fields.find("RTROIInterpretedType");
    Put(observation, DCM_RTROIInterpretedType, type == s.Fields.end() ? "" : type->second);
    Put(observation, DCM_ROIInterpreter, "");
  }
  WriteAtomically(path, [&](const std::string & temporary) {
    const E_TransferSyntax syntax = encoding.ImplicitVR ? EXS_LittleEndianImplicit : EXS_LittleEndianExplicit;
    const OFCondition      status =
      encoding.MetaHeader ? file.saveFile(temporary.c_str(), syntax) : data->saveFile(temporary.c_str(), syntax);
    if (status.bad())
    {
      throw InputError(std::string("DCMTK: ") + status.text());
    }
  });
}

} // namespace dgi
