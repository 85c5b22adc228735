// discinterp._discinterp, the compiled part of the Python package (pybind11 on numpy): this file
// holds only PYBIND11_MODULE, that is the exceptions (discinterp.Cancelled, FileError as OSError)
// and the bindings with their argument names and defaults. The functions it binds are in
// discinterpLabelMaps.cxx (interpolate, surface), discinterpSections.cxx (interpolate_sections,
// surface_sections) and discinterpFiles.cxx (read_image, read_sections, write_image), on the
// shared parts in discinterpArrays, discinterpOptions, discinterpProgress and discinterpFilter.
#include "discinterpClinical.h"
#include "discinterpFiles.h"
#include "discinterpLabelMaps.h"
#include "discinterpProgress.h"
#include "discinterpSections.h"

#include "dgiParts.h"
#include "itkThreadSupport.h"

#include <pybind11/pybind11.h>

#include <exception>

namespace py = pybind11;

// The conventions of the whole module: numpy arrays are indexed [k, j, i] (C order, i fastest),
// as in ITK's own Python: the ITK index (i, j, k) of voxel array[k, j, i]. Spacing and origin are
// given in ITK order (x, y, z), direction is ITK's matrix (column c: the physical direction of
// index axis c), and `axis` and `slices` are ITK index axes and indices, exactly as on the
// command line.
//
// The computation runs with the GIL released; it is re-acquired only to call the progress
// callback (and to check for Ctrl-C). The checks and messages mirror the command line
// (SlicerModule/DiscGuidedInterpolation.cxx).

PYBIND11_MODULE(_discinterp, m)
{
  m.doc() = "Compiled part of discinterp (see the package docstring).";
  // The I/O library's VTK and GDCM parts are linked in (the tools load them on first use).
  dgi::ProvideParts(static_cast<const dgi::VtkPart *>(dgiVtkPart()),
                    static_cast<const dgi::DicomPart *>(dgiDicomPart()));

  static py::exception<discinterp::CancelledError> cancelled(m, "Cancelled", PyExc_RuntimeError);
  cancelled.doc() = "Raised when the progress callback returns False (the filter is aborted).";
  py::register_exception_translator([](std::exception_ptr p) {
    try
    {
      if (p)
      {
        std::rethrow_exception(p);
      }
    }
    catch (const discinterp::FileError & e)
    {
      PyErr_SetString(e.Missing() ? PyExc_FileNotFoundError : PyExc_OSError, e.what());
    }
    catch (const discinterp::CancelledError & e)
    {
      cancelled(e.what());
    }
  });

  const py::object identity = py::none();
  m.def("interpolate",
        &discinterp::Interpolate,
        py::arg("label_map"),
        py::pos_only(),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity,
        py::arg("method") = "disc-aligned",
        py::arg("axis") = "auto",
        py::arg("labels") = py::none(),
        py::arg("slices") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("memory_limit_mb") = py::none(),
        py::arg("label_slices") = "auto");
  m.def("surface",
        &discinterp::Surface,
        py::arg("label_map"),
        py::pos_only(),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity,
        py::arg("method") = "disc-aligned",
        py::arg("axis") = "auto",
        py::arg("labels") = py::none(),
        py::arg("slices") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("surface_spacing") = py::none(),
        py::arg("regularise") = true,
        py::arg("memory_limit_mb") = py::none(),
        py::arg("label_slices") = "auto");
  m.def("interpolate_sections",
        &discinterp::InterpolateSections,
        py::arg("sections"),
        py::pos_only(),
        py::arg("reference") = py::none(),
        py::arg("spacing") = py::none(),
        py::arg("method") = "disc-aligned",
        py::arg("labels") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("memory_limit_mb") = py::none());
  m.def("surface_sections",
        &discinterp::SurfaceSections,
        py::arg("sections"),
        py::pos_only(),
        py::arg("reference") = py::none(),
        py::arg("spacing") = py::none(),
        py::arg("method") = "disc-aligned",
        py::arg("labels") = py::none(),
        py::arg("threads") = py::none(),
        py::arg("progress") = py::none(),
        py::arg("surface_spacing") = py::none(),
        py::arg("regularise") = true,
        py::arg("memory_limit_mb") = py::none());
  m.def("read_image", &discinterp::ReadImage, py::arg("path"));
  m.def("read_sections", &discinterp::ReadSectionsFile, py::arg("path"), py::arg("contour_spacing") = py::none());
  m.def("read_structure_set",
        &discinterp::ReadStructureSetFile,
        py::arg("path"),
        py::arg("contour_spacing") = py::none(),
        py::arg("skip_invalid_contours") = false);
  m.def("read_segmentation", &discinterp::ReadSegmentationFile, py::arg("path"));
  m.def("write_segmentation",
        &discinterp::WriteSegmentationFile,
        py::arg("path"),
        py::arg("layers"),
        py::arg("segments"),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity);
  m.def("write_image",
        &discinterp::WriteImage,
        py::arg("path"),
        py::arg("array"),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::arg("direction") = identity);
  m.attr("ITK_MAX_THREADS") = ITK_MAX_THREADS;
}
