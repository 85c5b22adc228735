// read_image(), read_sections() and write_image() (discinterpFiles.h): the path argument
// (PathString), the lock that keeps the readers' console capture to one thread (ConsoleMutex), and
// the readers and the writer dispatched on the pixel type.
#include "discinterpFiles.h"

#include "discinterpArrays.h"

#include "dgiImageIO.h"
#include "dgiSectionIO.h"
#include "dgiStructureSetIO.h"
#include "dgiText.h"

#include <cmath>
#include <filesystem>
#include <mutex>

namespace discinterp
{

namespace
{

/** dgi::ReadLabelMapHeader and dgi::ReadImage swap std::cout's and std::cerr's buffers while
 * they run (CaptureConsole): one reader at a time, or two Python threads would restore each
 * other's buffers. */
std::mutex &
ConsoleMutex()
{
  static std::mutex mutex;
  return mutex;
}

} // namespace

std::string
PathString(const py::handle & path)
{
  py::object os = py::module_::import("os");
  py::object p;
  try
  {
    p = os.attr("fspath")(path);
  }
  catch (py::error_already_set &)
  {
    throw py::type_error("path must be a str or os.PathLike; got " + Repr(path));
  }
  if (!py::isinstance<py::str>(p))
  {
    throw py::type_error("path must be a str or os.PathLike; got " + Repr(path));
  }
  return p.cast<std::string>();
}

py::tuple
ReadImage(const py::handle & pathObject)
{
  const std::string path = PathString(pathObject);
  using C = itk::IOComponentEnum;
  dgi::ImageHeader header;
  {
    py::gil_scoped_release      release;
    std::lock_guard<std::mutex> lock(ConsoleMutex());
    try
    {
      header = dgi::ReadLabelMapHeader(path);
    }
    catch (const dgi::InputError & e)
    {
      std::error_code ec;
      throw FileError(dgi::OneLine(e.what()), !std::filesystem::exists(path, ec));
    }
  }
  if (header.Components != 1)
  {
    throw FileError(path + " holds " + std::to_string(header.Components) +
                      " layers (overlapping segments); read them with read_segmentation",
                    false);
  }
  auto read = [&](auto tag) -> py::tuple {
    using TPixel = decltype(tag);
    using ImageType = itk::Image<TPixel, 3>;
    typename ImageType::Pointer image;
    {
      py::gil_scoped_release      release;
      std::lock_guard<std::mutex> lock(ConsoleMutex());
      try
      {
        image = dgi::ReadImage<ImageType>(header);
      }
      catch (const dgi::InputError & e)
      {
        throw FileError(dgi::OneLine(e.what()), false);
      }
    }
    py::tuple geometry = GeometryTuple(image.GetPointer());
    return py::make_tuple(
      ArrayOfImage<ImageType>(image, py::dtype::of<TPixel>()), geometry[0], geometry[1], geometry[2]);
  };
  return dgi::DispatchIntegerComponent(header.ComponentType, read, [&]() -> py::tuple {
    if (header.ComponentType == C::FLOAT)
    {
      return read(0.0f);
    }
    if (header.ComponentType == C::DOUBLE)
    {
      return read(0.0);
    }
    throw FileError("input " + path + " has unsupported pixel type " + dgi::ComponentName(header.ComponentType), false);
  });
}

/** The oriented sections of a section list, a tracked sequence or a contour file, through the
 * command line's readers (dgi::ReadSections): a list of (array, spacing, origin, direction),
 * each array 3-D with one axis of size 1. */
py::list
ReadSectionsFile(const py::handle & pathObject, const py::handle & contourSpacing)
{
  const std::string path = PathString(pathObject);
  double            h = 0.0;
  const bool        contours = dgi::IsContourFile(path) || dgi::IsDicomFile(path);
  if (!contourSpacing.is_none())
  {
    if (py::isinstance<py::bool_>(contourSpacing) || !PyNumber_Check(contourSpacing.ptr()))
    {
      throw py::type_error("contour_spacing must be None or a number of mm; got " + Repr(contourSpacing));
    }
    h = contourSpacing.cast<double>();
    if (!(h > 0.0) || !std::isfinite(h))
    {
      throw py::value_error("contour_spacing must be a positive number of mm; got " + Str(h));
    }
  }
  else if (contours)
  {
    throw py::value_error("contour_spacing is needed for the contours of " + path +
                          ": the pixel size (mm) at which they are rasterised (the command line takes the output's "
                          "finest spacing)");
  }
  auto fail = [&](const dgi::InputError & e) {
    std::error_code ec;
    throw FileError(dgi::OneLine(e.what()), !std::filesystem::exists(path, ec));
  };
  if (dgi::IsDicomFile(path))
  {
    if (!(h > 0.0))
    {
      throw py::value_error("contour_spacing is needed for the contours of " + path +
                            ": the pixel size (mm) at which they are rasterised");
    }
    // Every structure's contours, plane by plane (overlapping structures: the later one's pixels;
    // read_structure_set gives them layer by layer).
    std::vector<itk::Image<unsigned short, 3>::Pointer> sections;
    {
      py::gil_scoped_release release;
      try
      {
        for (const auto & section : dgi::ReadStructureSet(path, h, false).Sections)
        {
          sections.push_back(dgi::RasteriseContourSection(section, h));
        }
      }
      catch (const dgi::InputError & e)
      {
        fail(e);
      }
    }
    py::list list;
    for (const auto & section : sections)
    {
      py::tuple geometry = GeometryTuple(section.GetPointer());
      list.append(py::make_tuple(ArrayOfImage<itk::Image<unsigned short, 3>>(section, py::dtype::of<unsigned short>()),
                                 geometry[0],
                                 geometry[1],
                                 geometry[2]));
    }
    return list;
  }
  itk::IOComponentEnum type = itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  {
    py::gil_scoped_release      release;
    std::lock_guard<std::mutex> lock(ConsoleMutex());
    try
    {
      type = dgi::SectionComponentType(path);
    }
    catch (const dgi::InputError & e)
    {
      fail(e);
    }
  }
  auto read = [&](auto tag) -> py::list {
    using TPixel = decltype(tag);
    using ImageType = itk::Image<TPixel, 3>;
    std::vector<typename ImageType::Pointer> sections;
    {
      py::gil_scoped_release      release;
      std::lock_guard<std::mutex> lock(ConsoleMutex());
      std::vector<std::string>    names;
      try
      {
        sections = dgi::ReadSections<ImageType>(path, names, h);
      }
      catch (const dgi::InputError & e)
      {
        fail(e);
      }
      catch (const itk::ExceptionObject & e)
      {
        throw FileError(dgi::OneLine(e.GetDescription()), false);
      }
    }
    py::list list;
    for (const auto & section : sections)
    {
      py::tuple geometry = GeometryTuple(section.GetPointer());
      list.append(py::make_tuple(
        ArrayOfImage<ImageType>(section, py::dtype::of<TPixel>()), geometry[0], geometry[1], geometry[2]));
    }
    return list;
  };
  // Sections are integer label images (SectionComponentType refuses others).
  return dgi::DispatchIntegerComponent(type, read, [&] { return read(static_cast<long long>(0)); });
}

void
WriteImage(const py::handle & pathObject,
           const py::handle & array,
           const py::handle & spacing,
           const py::handle & origin,
           const py::handle & direction)
{
  const std::string path = PathString(pathObject);
  LabelArray        in = PrepareArray(array, "image", true);
  if (in.Voxels() == 0)
  {
    throw py::value_error("image has no voxels (a size of 0 on an axis)");
  }
  const Geometry geometry = MakeGeometry(spacing, origin, direction);
  auto           write = [&](auto tag) {
    using TPixel = decltype(tag);
    const auto *           buffer = static_cast<const TPixel *>(in.Array.data());
    py::gil_scoped_release release;
    try
    {
      dgi::CheckOutputPath(path, {});
      auto image = WrapBuffer<TPixel>(buffer, in.ITKSize(), geometry);
      dgi::WriteImage(image.GetPointer(), path);
    }
    catch (const dgi::InputError & e)
    {
      throw FileError(dgi::OneLine(e.what()), false);
    }
  };
  if (in.Kind == 'f')
  {
    if (in.ItemSize == 4)
    {
      write(0.0f);
    }
    else
    {
      write(0.0);
    }
    return;
  }
  DispatchInteger(in.Kind, in.ItemSize, [&](auto tag) { write(tag); });
}

} // namespace discinterp
