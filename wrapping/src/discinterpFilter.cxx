// SurfaceList (discinterpFilter.h): the filter's surfaces as the Python list of dicts.
#include "discinterpFilter.h"

#include <pybind11/numpy.h>

namespace discinterp
{

py::list
SurfaceList(const std::vector<SurfaceData> & surfaces)
{
  py::list list;
  for (const auto & s : surfaces)
  {
    py::array_t<double>    vertices({ static_cast<py::ssize_t>(s.Points.size()), py::ssize_t{ 3 } });
    py::array_t<long long> faces({ static_cast<py::ssize_t>(s.Triangles.size()), py::ssize_t{ 3 } });
    auto                   v = vertices.mutable_unchecked<2>();
    auto                   f = faces.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(s.Points.size()); ++i)
    {
      for (py::ssize_t c = 0; c < 3; ++c)
      {
        v(i, c) = s.Points[i][c];
      }
    }
    for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(s.Triangles.size()); ++i)
    {
      for (py::ssize_t c = 0; c < 3; ++c)
      {
        f(i, c) = static_cast<long long>(s.Triangles[i][c]);
      }
    }
    py::dict entry;
    entry["label"] = s.Label;
    entry["vertices"] = vertices;
    entry["faces"] = faces;
    entry["volume"] = s.Volume;
    entry["voxel_volume"] = s.VoxelVolume;
    entry["closed"] = s.Closed;
    list.append(entry);
  }
  return list;
}

} // namespace discinterp
