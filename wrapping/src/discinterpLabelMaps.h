// interpolate() and surface(): a dense label map (a numpy array and its geometry) interpolated,
// as the command line's --input does, into a dense label map and, for surface(), the labels'
// surfaces.
#ifndef discinterpLabelMaps_h
#define discinterpLabelMaps_h

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

namespace py = pybind11;

namespace discinterp
{

/** discinterp.interpolate: the interpolated label map, of the input's dtype. */
py::array
Interpolate(const py::handle &  labelMap,
            const py::handle &  spacing,
            const py::handle &  origin,
            const py::handle &  direction,
            const std::string & method,
            const py::handle &  axis,
            const py::handle &  labels,
            const py::handle &  slices,
            const py::handle &  threads,
            const py::object &  progress,
            const py::handle &  memoryLimit,
            const std::string & labelSlices);

/** discinterp.surface: (list of surfaces (SurfaceList), interpolated label map). */
py::tuple
Surface(const py::handle &  labelMap,
        const py::handle &  spacing,
        const py::handle &  origin,
        const py::handle &  direction,
        const std::string & method,
        const py::handle &  axis,
        const py::handle &  labels,
        const py::handle &  slices,
        const py::handle &  threads,
        const py::object &  progress,
        const py::handle &  surfaceSpacing,
        bool                regularise,
        const py::handle &  memoryLimit,
        const std::string & labelSlices);

} // namespace discinterp

#endif
