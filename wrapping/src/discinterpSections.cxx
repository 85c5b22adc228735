// interpolate_sections() and surface_sections() (discinterpSections.h): the sections given as
// tuples or dicts checked and wrapped (MakeSection, MakeSections), the output grid from a
// reference geometry or a spacing (MakeOutputGrid), and the interpolation, in the sections' own
// integer pixel type or, for integer-valued floats, as int32 (ComputeSections,
// InterpolateSectionsOf).
#include "discinterpSections.h"

#include "discinterpArrays.h"
#include "discinterpFilter.h"
#include "discinterpOptions.h"
#include "discinterpProgress.h"

#include <cmath>
#include <utility>
#include <vector>

namespace discinterp
{

namespace
{

/** One oriented section: its pixels (a 3-D array, one axis of size 1) and its geometry. */
struct SectionArray
{
  LabelArray Pixels;
  Geometry   Pose;
};

std::string
DtypeName(const py::dtype & dtype)
{
  return py::str(py::handle(dtype)).cast<std::string>();
}

std::string
SectionName(std::size_t k)
{
  return "section " + std::to_string(k);
}

/** A geometry of a section or a reference, its messages prefixed with `who`. */
Geometry
MakeGeometryOf(const std::string & who,
               const py::handle &  spacing,
               const py::handle &  origin,
               const py::handle &  direction)
{
  try
  {
    return MakeGeometry(spacing, origin, direction);
  }
  catch (const py::value_error & e)
  {
    throw py::value_error(who + ": " + e.what());
  }
}

/** A section given as a dict {"array", "spacing", "origin", "direction"} or a tuple
 * (array, spacing, origin, direction) (missing entries: spacing 1, origin 0, identity). A 2-D
 * array [j, i] is the plane k = 0: numpy shape (1, j, i), no copy. */
SectionArray
MakeSection(const py::handle & object, std::size_t k)
{
  const std::string who = SectionName(k);
  py::object        array, spacing = py::make_tuple(1.0, 1.0, 1.0), origin = py::make_tuple(0.0, 0.0, 0.0),
                    direction = py::none();
  if (py::isinstance<py::dict>(object))
  {
    const py::dict d = py::reinterpret_borrow<py::dict>(object);
    for (const auto & item : d)
    {
      const std::string key = py::str(item.first).cast<std::string>();
      if (key != "array" && key != "spacing" && key != "origin" && key != "direction")
      {
        throw py::type_error(who + " has an unknown key " + Repr(item.first) +
                             "; a section dict has the keys 'array', 'spacing', 'origin', 'direction'");
      }
    }
    if (!d.contains("array"))
    {
      throw py::type_error(who + " has no 'array'; a section dict has the keys 'array', 'spacing', 'origin', "
                                 "'direction'");
    }
    array = d["array"];
    spacing = d.contains("spacing") ? py::object(d["spacing"]) : spacing;
    origin = d.contains("origin") ? py::object(d["origin"]) : origin;
    direction = d.contains("direction") ? py::object(d["direction"]) : direction;
  }
  else if (py::isinstance<py::tuple>(object) || py::isinstance<py::list>(object))
  {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(object);
    if (s.size() < 1 || s.size() > 4)
    {
      throw py::type_error(who + " must be (array, spacing, origin, direction); got a sequence of " +
                           std::to_string(s.size()) + " items");
    }
    array = s[0];
    if (s.size() > 1)
    {
      spacing = s[1];
    }
    if (s.size() > 2)
    {
      origin = s[2];
    }
    if (s.size() > 3)
    {
      direction = s[3];
    }
  }
  else
  {
    throw py::type_error(who + " must be a tuple (array, spacing, origin, direction) or a dict with those keys; got " +
                         std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  }
  py::array a = py::reinterpret_borrow<py::array>(py::module_::import("numpy").attr("asarray")(array));
  if (a.ndim() == 2)
  {
    a = py::reinterpret_borrow<py::array>(a.attr("reshape")(py::make_tuple(1, a.shape(0), a.shape(1))));
  }
  else if (a.ndim() != 3)
  {
    throw py::type_error(who + " must be a 2-D array [j, i] or a 3-D array [k, j, i] with one axis of size 1; got a " +
                         std::to_string(a.ndim()) + "-D array");
  }
  SectionArray section;
  section.Pixels = PrepareArray(a, who.c_str(), true);
  section.Pose = MakeGeometryOf(who, spacing, origin, direction);
  const auto & shape = section.Pixels.Shape;
  if (section.Pixels.Voxels() == 0)
  {
    // The filter's message (it would reject the empty section the same way).
    throw py::value_error("Section " + std::to_string(k) + " has size " + std::to_string(shape[2]) + " x " +
                          std::to_string(shape[1]) + " x " + std::to_string(shape[0]) +
                          "; an oriented section is a plane: one pixel thick along exactly one axis.");
  }
  return section;
}

std::vector<SectionArray>
MakeSections(const py::handle & sections)
{
  if (py::isinstance<py::array>(sections) || py::isinstance<py::str>(sections) || py::isinstance<py::dict>(sections) ||
      !py::hasattr(sections, "__iter__"))
  {
    throw py::type_error("sections must be a sequence of sections, each (array, spacing, origin, direction) or a dict; "
                         "got " +
                         std::string(py::str(py::type::handle_of(sections).attr("__name__"))));
  }
  std::vector<SectionArray> result;
  for (const py::handle item : sections)
  {
    result.push_back(MakeSection(item, result.size()));
  }
  for (std::size_t k = 1; k < result.size(); ++k)
  {
    const LabelArray & a = result[k].Pixels;
    const LabelArray & first = result[0].Pixels;
    if (a.Kind != first.Kind || a.ItemSize != first.ItemSize)
    {
      throw py::type_error("section " + std::to_string(k) + " has dtype " + DtypeName(a.Dtype) + ", the first has " +
                           DtypeName(first.Dtype) + "; give every section the same dtype");
    }
  }
  return result;
}

/** The output grid: `reference` as (shape, spacing, origin, direction) or a dict with those
 * keys, shape in numpy order [k, j, i] (or an array, whose shape is taken), or a spacing. */
struct OutputGrid
{
  itk::ImageBase<3>::Pointer Reference;
  double                     Spacing = 0.0;
};

OutputGrid
MakeOutputGrid(const py::handle & reference, const py::handle & spacing)
{
  if (reference.is_none() == spacing.is_none())
  {
    throw py::value_error("oriented sections need the output grid: give reference (a geometry) or spacing (mm), one "
                          "of them");
  }
  OutputGrid grid;
  if (!spacing.is_none())
  {
    if (py::isinstance<py::bool_>(spacing) || !PyNumber_Check(spacing.ptr()) || py::isinstance<py::array>(spacing))
    {
      throw py::type_error("spacing must be a number of mm (the output's isotropic voxel size); got " + Repr(spacing));
    }
    const double h = spacing.cast<double>();
    if (!(h > 0.0) || !std::isfinite(h))
    {
      throw py::value_error("spacing must be a positive number of mm; got " + Str(h));
    }
    grid.Spacing = h;
    return grid;
  }
  py::object shape, s = py::make_tuple(1.0, 1.0, 1.0), o = py::make_tuple(0.0, 0.0, 0.0), d = py::none();
  if (py::isinstance<py::dict>(reference))
  {
    const py::dict r = py::reinterpret_borrow<py::dict>(reference);
    if (!r.contains("shape"))
    {
      throw py::type_error("reference has no 'shape'; a reference dict has the keys 'shape', 'spacing', 'origin', "
                           "'direction'");
    }
    shape = r["shape"];
    s = r.contains("spacing") ? py::object(r["spacing"]) : s;
    o = r.contains("origin") ? py::object(r["origin"]) : o;
    d = r.contains("direction") ? py::object(r["direction"]) : d;
  }
  else if (py::isinstance<py::tuple>(reference) || py::isinstance<py::list>(reference))
  {
    const py::sequence r = py::reinterpret_borrow<py::sequence>(reference);
    if (r.size() != 4)
    {
      throw py::type_error("reference must be (shape, spacing, origin, direction); got a sequence of " +
                           std::to_string(r.size()) + " items");
    }
    shape = r[0];
    s = r[1];
    o = r[2];
    d = r[3];
  }
  else
  {
    throw py::type_error("reference must be a geometry (shape, spacing, origin, direction) or a dict with those keys; "
                         "got " +
                         std::string(py::str(py::type::handle_of(reference).attr("__name__"))));
  }
  if (py::isinstance<py::array>(shape) && py::reinterpret_borrow<py::array>(shape).ndim() == 3)
  {
    shape = shape.attr("shape"); // an image as read_image returns it: its array's shape
  }
  std::vector<long long> n;
  if (!py::isinstance<py::str>(shape) && py::hasattr(shape, "__iter__"))
  {
    for (const py::handle item : shape)
    {
      n.push_back(Integer(item, "reference shape entries"));
    }
  }
  if (n.size() != 3)
  {
    throw py::value_error("reference shape must be 3 integers in numpy order [k, j, i]; got " + Repr(shape));
  }
  const Geometry g = MakeGeometryOf("reference", s, o, d);
  using GridType = itk::Image<unsigned char, 3>; // geometry only, no pixels (as the command line's)
  auto               image = GridType::New();
  GridType::SizeType size;
  for (unsigned int a = 0; a < 3; ++a)
  {
    if (n[2 - a] < 1)
    {
      throw py::value_error("reference shape must be positive; got " + Repr(shape));
    }
    size[a] = static_cast<itk::SizeValueType>(n[2 - a]);
  }
  image->SetRegions(size);
  ApplyGeometry(image.GetPointer(), g);
  grid.Reference = image.GetPointer();
  return grid;
}

struct SectionsResult
{
  py::array                Array;
  py::tuple                Geometry; // (spacing, origin, direction)
  std::vector<SurfaceData> Surfaces;
  std::vector<long long>   Order;
};

/** Interpolates sections of pixel type TPixel read from `buffers` (one per section, kept alive
 * by the caller); GIL held on entry and exit, released while computing. */
template <typename TPixel>
SectionsResult
InterpolateSectionsOf(const std::vector<const TPixel *> & buffers,
                      const std::vector<SectionArray> &   sections,
                      const OutputGrid &                  grid,
                      const Options &                     options,
                      const std::vector<TPixel> &         labels,
                      ProgressState &                     state,
                      const py::dtype &                   resultDtype)
{
  using ImageType = itk::Image<TPixel, 3>;
  FilterResult<TPixel> result;
  {
    py::gil_scoped_release release;
    SectionInput<TPixel>   input;
    for (std::size_t k = 0; k < sections.size(); ++k)
    {
      input.Sections.push_back(WrapBuffer<TPixel>(buffers[k], sections[k].Pixels.ITKSize(), sections[k].Pose));
    }
    input.Reference = grid.Reference.GetPointer();
    input.Spacing = grid.Spacing;
    result = RunFilter<TPixel>(nullptr, options, labels, state, &input);
  }
  RaiseIfStopped(state);
  SectionsResult out;
  out.Geometry = GeometryTuple(result.Image.GetPointer());
  out.Array = ArrayOfImage<ImageType>(result.Image, resultDtype);
  out.Surfaces = std::move(result.Surfaces);
  out.Order = std::move(result.SectionOrder);
  return out;
}

/** The common path of interpolate_sections() and surface_sections(). */
SectionsResult
ComputeSections(const py::handle & sectionObjects,
                const py::handle & reference,
                const py::handle & spacing,
                const Options &    options,
                const py::object & progress)
{
  CheckProgress(progress);
  const std::vector<SectionArray> sections = MakeSections(sectionObjects);
  const OutputGrid                grid = MakeOutputGrid(reference, spacing);
  if (sections.empty())
  {
    // The filter's message for fewer than two.
    throw py::value_error("Interpolation needs at least two oriented sections; got 0.");
  }
  ProgressState state;
  state.Callback = progress;
  const LabelArray & first = sections[0].Pixels;
  const std::string  dtypeName = DtypeName(first.Dtype);
  if (first.Kind != 'f')
  {
    return DispatchInteger(first.Kind, first.ItemSize, [&](auto tag) {
      using TPixel = decltype(tag);
      std::vector<const TPixel *> buffers;
      for (const auto & s : sections)
      {
        buffers.push_back(static_cast<const TPixel *>(s.Pixels.Array.data()));
      }
      const auto labels = LabelsOfType<TPixel>(options.Labels, dtypeName);
      return InterpolateSectionsOf<TPixel>(buffers, sections, grid, options, labels, state, first.Dtype);
    });
  }
  // Float sections: accepted when every value is an integer, computed as int32 and returned in
  // the sections' float dtype.
  std::vector<std::vector<int>> ints(sections.size());
  std::vector<const int *>      buffers;
  for (std::size_t s = 0; s < sections.size(); ++s)
  {
    const LabelArray &                                             in = sections[s].Pixels;
    py::array_t<double, py::array::c_style | py::array::forcecast> values(in.Array);
    ints[s] = IntegerValues(values.data(), in, SectionName(s), dtypeName, false);
    buffers.push_back(ints[s].data());
  }

  const auto labels = LabelsOfType<int>(options.Labels, dtypeName);
  auto       result = InterpolateSectionsOf<int>(buffers, sections, grid, options, labels, state, py::dtype::of<int>());
  result.Array = py::reinterpret_borrow<py::array>(result.Array.attr("astype")(first.Dtype));
  return result;
}

py::list
OrderList(const std::vector<long long> & order)
{
  py::list list;
  for (const long long k : order)
  {
    list.append(k);
  }
  return list;
}

} // namespace

py::tuple
InterpolateSections(const py::handle &  sections,
                    const py::handle &  reference,
                    const py::handle &  spacing,
                    const std::string & method,
                    const py::handle &  labels,
                    const py::handle &  threads,
                    const py::object &  progress,
                    const py::handle &  memoryLimit)
{
  const Options options = MakeOptions(method, py::none(), labels, py::none(), threads, memoryLimit);
  auto          result = ComputeSections(sections, reference, spacing, options, progress);
  return py::make_tuple(result.Array, result.Geometry, OrderList(result.Order));
}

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
                const py::handle &  memoryLimit)
{
  Options options = MakeOptions(method, py::none(), labels, py::none(), threads, memoryLimit);
  options.Surfaces = true;
  options.Regularise = regularise;
  options.SurfaceSpacing = SurfaceSpacing(surfaceSpacing);
  auto result = ComputeSections(sections, reference, spacing, options, progress);
  return py::make_tuple(SurfaceList(result.Surfaces), result.Array, result.Geometry, OrderList(result.Order));
}

} // namespace discinterp
