// read_image(), read_sections() and write_image(): images and oriented sections read and written
// through the command line's readers and writers (dgiImageIO, dgiSectionIO), and FileError, raised
// as OSError (FileNotFoundError when the file is missing).
#ifndef discinterpFiles_h
#define discinterpFiles_h

#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

namespace py = pybind11;

namespace discinterp
{

/** Raised as OSError (FileNotFoundError when the file is missing). */
class FileError : public std::runtime_error
{
public:
  FileError(const std::string & message, bool missing)
    : std::runtime_error(message)
    , m_Missing(missing)
  {}
  bool
  Missing() const
  {
    return m_Missing;
  }

private:
  bool m_Missing;
};

/** A path argument (str or os.PathLike) as a string; TypeError otherwise. */
std::string
PathString(const py::handle & path);

/** discinterp.read_image: (array, spacing, origin, direction) of a label map or image file. */
py::tuple
ReadImage(const py::handle & pathObject);

/** The oriented sections of a section list, a tracked sequence or a contour file, through the
 * command line's readers (dgi::ReadSections): a list of (array, spacing, origin, direction),
 * each array 3-D with one axis of size 1. */
py::list
ReadSectionsFile(const py::handle & pathObject, const py::handle & contourSpacing);

/** discinterp.write_image: the array written with its geometry, in its own pixel type. */
void
WriteImage(const py::handle & pathObject,
           const py::handle & array,
           const py::handle & spacing,
           const py::handle & origin,
           const py::handle & direction);

} // namespace discinterp

#endif
