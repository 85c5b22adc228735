#include "discinterpClinical.h"

#include "discinterpArrays.h"
#include "discinterpFiles.h"

#include "dgiSegmentationIO.h"
#include "dgiStructureSetIO.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <filesystem>

namespace discinterp
{
namespace
{
[[noreturn]] void
Fail(const std::string & path, const std::exception & e)
{
  std::error_code ec;
  throw FileError(dgi::OneLine(e.what()), !std::filesystem::exists(path, ec));
}

py::object
Colour(const dgi::NamedLabel & l)
{
  return l.HasColour ? py::object(py::make_tuple(l.Colour[0], l.Colour[1], l.Colour[2])) : py::object(py::none());
}
} // namespace

py::dict
ReadStructureSetFile(const py::handle & pathObject, const py::handle & contourSpacing, bool skipInvalidContours)
{
  const std::string path = PathString(pathObject);
  if (contourSpacing.is_none() || py::isinstance<py::bool_>(contourSpacing) || !PyNumber_Check(contourSpacing.ptr()))
  {
    throw py::type_error("contour_spacing must be a number of mm (the pixel size at which the contours are "
                         "rasterised); got " +
                         Repr(contourSpacing));
  }
  const double h = contourSpacing.cast<double>();
  if (!(h > 0.0) || !std::isfinite(h))
  {
    throw py::value_error("contour_spacing must be a positive number of mm; got " + Str(h));
  }
  dgi::StructureSet                                                set;
  std::vector<std::vector<itk::Image<unsigned short, 3>::Pointer>> layers;
  {
    py::gil_scoped_release release;
    try
    {
      set = dgi::ReadStructureSet(path, h, skipInvalidContours);
      for (unsigned int l = 0; l < dgi::LayerCount(set.Structures); ++l)
      {
        layers.emplace_back();
        for (const auto & section : dgi::SectionsOfLayer(set, l))
        {
          layers.back().push_back(dgi::RasteriseContourSection(section, h));
        }
      }
    }
    catch (const dgi::InputError & e)
    {
      Fail(path, e);
    }
  }
  py::list structures;
  for (const auto & s : set.Structures)
  {
    py::dict d;
    d["label"] = s.Value;
    d["name"] = s.Name;
    d["number"] = s.Id;
    d["colour"] = Colour(s);
    d["layer"] = s.Layer;
    d["type"] = s.Fields.count("RTROIInterpretedType") ? s.Fields.at("RTROIInterpretedType") : "";
    structures.append(d);
  }
  py::list sectionLayers;
  for (const auto & layer : layers)
  {
    py::list sections;
    for (const auto & section : layer)
    {
      py::tuple g = GeometryTuple(section.GetPointer());
      sections.append(py::make_tuple(
        ArrayOfImage<itk::Image<unsigned short, 3>>(section, py::dtype::of<unsigned short>()), g[0], g[1], g[2]));
    }
    sectionLayers.append(sections);
  }
  py::dict result;
  result["structures"] = structures;
  result["layers"] = sectionLayers;
  result["notes"] = set.Notes;
  result["frame_of_reference"] = set.Source["FrameOfReferenceUID"];
  return result;
}

py::dict
ReadSegmentationFile(const py::handle & pathObject)
{
  const std::string path = PathString(pathObject);
  if (!dgi::IsSegmentationFile(path))
  {
    throw py::value_error("read_segmentation reads Slicer segmentations (.seg.nrrd); got " + path);
  }
  dgi::ImageHeader header;
  {
    py::gil_scoped_release release;
    try
    {
      header = dgi::ReadLabelMapHeader(path);
    }
    catch (const dgi::InputError & e)
    {
      Fail(path, e);
    }
  }
  auto read = [&](auto tag) -> py::dict {
    using TPixel = decltype(tag);
    dgi::Segmentation<TPixel> seg;
    {
      py::gil_scoped_release release;
      try
      {
        seg = dgi::ReadSegmentation<TPixel>(header);
      }
      catch (const dgi::InputError & e)
      {
        throw FileError(dgi::OneLine(e.what()), false);
      }
    }
    py::list layers;
    for (const auto & layer : seg.Layers)
    {
      layers.append(ArrayOfImage<itk::Image<TPixel, 3>>(layer, py::dtype::of<TPixel>()));
    }
    py::list segments;
    for (const auto & s : seg.Segments)
    {
      py::dict d;
      d["label"] = s.Value;
      d["layer"] = s.Layer;
      d["name"] = s.Name;
      d["id"] = s.Id;
      d["colour"] = Colour(s);
      d["fields"] = s.Fields;
      segments.append(d);
    }
    py::tuple g = GeometryTuple(seg.Layers.front().GetPointer());
    py::dict  result;
    result["layers"] = layers;
    result["segments"] = segments;
    result["spacing"] = g[0];
    result["origin"] = g[1];
    result["direction"] = g[2];
    return result;
  };
  return dgi::DispatchIntegerComponent(header.ComponentType, read, [&]() -> py::dict {
    throw FileError("segmentation " + path + " has " + dgi::ComponentName(header.ComponentType) +
                      " pixels; Slicer writes segmentations with integer pixels",
                    false);
  });
}

void
WriteSegmentationFile(const py::handle & pathObject,
                      const py::handle & layersObject,
                      const py::handle & segmentsObject,
                      const py::handle & spacing,
                      const py::handle & origin,
                      const py::handle & direction)
{
  const std::string path = PathString(pathObject);
  if (!dgi::IsSegmentationFile(path))
  {
    throw py::value_error("segments are written to a Slicer segmentation (.seg.nrrd); got " + path);
  }
  std::vector<LabelArray> layers;
  if (py::isinstance<py::list>(layersObject) || py::isinstance<py::tuple>(layersObject))
  {
    for (const auto & l : layersObject)
    {
      layers.push_back(PrepareArray(l, "layer", false));
    }
  }
  else
  {
    layers.push_back(PrepareArray(layersObject, "array", false));
  }
  if (layers.empty())
  {
    throw py::value_error("a segmentation needs at least one layer");
  }
  for (const auto & l : layers)
  {
    if (l.Shape != layers.front().Shape || l.Kind != layers.front().Kind || l.ItemSize != layers.front().ItemSize)
    {
      throw py::value_error("every layer must have the first one's shape and dtype");
    }
  }
  dgi::NamedLabels segments;
  for (const auto & item : segmentsObject)
  {
    if (!py::isinstance<py::dict>(item))
    {
      throw py::type_error("segments must be dicts with 'label' and 'name' (and 'layer', 'colour', 'id'); got " +
                           Repr(item));
    }
    const py::dict  d = py::reinterpret_borrow<py::dict>(item);
    dgi::NamedLabel s;
    if (!d.contains("label") || !d.contains("name"))
    {
      throw py::value_error("a segment needs 'label' and 'name'; got " + Repr(item));
    }
    const long long label = d["label"].cast<long long>();
    if (label <= 0)
    {
      throw py::value_error("a segment's label must be positive; got " + Str(label));
    }
    s.Value = static_cast<unsigned long long>(label);
    s.Name = d["name"].cast<std::string>();
    s.Layer = d.contains("layer") ? d["layer"].cast<unsigned int>() : 0u;
    s.Id = d.contains("id") && !d["id"].is_none() ? d["id"].cast<std::string>() : "Segment_" + std::to_string(label);
    if (d.contains("colour") && !d["colour"].is_none())
    {
      const auto c = d["colour"].cast<std::vector<double>>();
      if (c.size() != 3)
      {
        throw py::value_error("a segment's colour is three numbers from 0 to 1; got " + Repr(d["colour"]));
      }
      s.Colour = { c[0], c[1], c[2] };
      s.HasColour = true;
    }
    if (d.contains("fields"))
    {
      s.Fields = d["fields"].cast<std::map<std::string, std::string>>();
    }
    if (s.Layer >= layers.size())
    {
      throw py::value_error("segment '" + s.Name + "' is in layer " + Str(s.Layer) + " of " + Str(layers.size()));
    }
    segments.push_back(s);
  }
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  DispatchInteger(layers.front().Kind, layers.front().ItemSize, [&](auto tag) {
    using TPixel = decltype(tag);
    std::vector<typename itk::Image<TPixel, 3>::Pointer> images;
    for (const auto & l : layers)
    {
      images.push_back(WrapBuffer<TPixel>(static_cast<const TPixel *>(l.Array.data()), l.ITKSize(), geometry));
    }
    py::gil_scoped_release release;
    try
    {
      dgi::CheckOutputPath(path, {});
      dgi::WriteSegmentation<TPixel>(images, segments, dgi::NewSegmentationFields(), path);
    }
    catch (const dgi::InputError & e)
    {
      throw FileError(dgi::OneLine(e.what()), false);
    }
  });
}

} // namespace discinterp
