// read_structure_set(), read_segmentation() and write_segmentation(): DICOM RT structure sets and
// Slicer segmentations (.seg.nrrd) through the command line's readers and writers
// (dgiStructureSetIO, dgiSegmentationIO), their names, colours and layers as dicts.
#ifndef discinterpClinical_h
#define discinterpClinical_h

#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace discinterp
{

/** A structure set: {"structures": [dict], "layers": [[section tuple]], "notes": [str],
 * "frame_of_reference": str}. */
py::dict
ReadStructureSetFile(const py::handle & path, const py::handle & contourSpacing, bool skipInvalidContours);

/** A segmentation: {"layers": [array], "segments": [dict], "spacing", "origin", "direction"}. */
py::dict
ReadSegmentationFile(const py::handle & path);

/** Writes layers (arrays of one integer dtype and shape) with their segments as a .seg.nrrd. */
void
WriteSegmentationFile(const py::handle & path,
                      const py::handle & layers,
                      const py::handle & segments,
                      const py::handle & spacing,
                      const py::handle & origin,
                      const py::handle & direction);

} // namespace discinterp

#endif
