// interpolate_sections() and surface_sections(): oriented sections (2-D planes, each with its own
// geometry) interpolated onto an output grid, as the command line's --sections with --reference
// or --spacing does.
#ifndef discinterpSections_h
#define discinterpSections_h

#include <pybind11/pybind11.h>

#include <string>

namespace py = pybind11;

namespace discinterp
{

/** discinterp.interpolate_sections: (label map, its geometry, the order the sections were
 * interpolated in). */
py::tuple
InterpolateSections(const py::handle &  sections,
                    const py::handle &  reference,
                    const py::handle &  spacing,
                    const std::string & method,
                    const py::handle &  labels,
                    const py::handle &  threads,
                    const py::object &  progress,
                    const py::handle &  memoryLimit);

/** discinterp.surface_sections: (list of surfaces (SurfaceList), label map, its geometry, the
 * section order). */
py::tuple
SurfaceSections(const py::handle &  sections,
                const py::handle &  reference,
                const py::handle &  spacing,
                const std::string & method,
                const py::handle &  labels,
                const py::handle &  threads,
                const py::object &  progress,
                const py::handle &  surfaceSpacing,
                bool                regularise,
                const py::handle &  memoryLimit);

} // namespace discinterp

#endif
