#include "dgiImageIO.h"

#include "dgiParts.h"
#include "dgiProcess.h"
#include "dgiStructureSetIO.h"

#include "itkImageIOFactory.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <system_error>


namespace fs = std::filesystem;

namespace dgi
{

CaptureConsole::CaptureConsole()
  : m_Out(std::cout.rdbuf(m_Buffer.rdbuf()))
  , m_Err(std::cerr.rdbuf(m_Buffer.rdbuf()))
{}

CaptureConsole::~CaptureConsole()
{
  std::cout.rdbuf(m_Out);
  std::cerr.rdbuf(m_Err);
}

std::string
CaptureConsole::FirstLine() const
{
  std::string        line;
  std::istringstream in(m_Buffer.str());
  std::getline(in, line);
  return line;
}

bool
IsIntegerComponent(itk::IOComponentEnum type)
{
  using C = itk::IOComponentEnum;
  switch (type)
  {
    case C::UCHAR:
    case C::CHAR:
    case C::USHORT:
    case C::SHORT:
    case C::UINT:
    case C::INT:
    case C::ULONG:
    case C::LONG:
    case C::ULONGLONG:
    case C::LONGLONG:
      return true;
    default:
      return false;
  }
}

std::string
ComponentName(itk::IOComponentEnum type)
{
  return itk::ImageIOBase::GetComponentTypeAsString(type);
}

namespace
{
/** Throws unless the path is a non-empty file (the reader's own messages are vaguer). */
void
CheckImageFile(const std::string & path, const std::string & role)
{
  std::error_code ec;
  if (!fs::exists(path, ec))
  {
    throw InputError(role + " file does not exist: " + path);
  }
  if (fs::is_directory(path, ec))
  {
    throw InputError(role + " " + path + " is a folder, not an image file");
  }
  if (fs::file_size(path, ec) == 0 && !ec)
  {
    throw InputError(role + " file is empty: " + path);
  }
}

/** Finds ITK's reader for the file and reads its header (ITK's first console line, captured,
 * goes into the message). */
void
FindReaderAndReadHeader(ImageHeader & header, const std::string & role, const CaptureConsole & console)
{
  const std::string & path = header.Path;
  if (IsDicomFile(path))
  {
    LoadDicomPart("reading the DICOM image " + path); // it registers GDCM's image IO
  }
  header.IO = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
  if (!header.IO)
  {
    throw InputError("cannot read " + role + " " + path +
                     ": not a readable image (NRRD, NIfTI or MetaImage expected, or the file is damaged)");
  }
  header.IO->SetFileName(path);
  try
  {
    header.IO->ReadImageInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string detail = console.FirstLine();
    throw InputError("cannot read the header of " + role + " " + path + ": " + OneLine(e.GetDescription()) +
                     (detail.empty() ? "" : " (" + OneLine(detail) + ")"));
  }
}

/** A label map's voxels: 3-D (trailing axes of size 1 dropped), one component, integer or
 * floating-point. */
void
CheckVoxelKind(ImageHeader & header, const std::string & role)
{
  const std::string & path = header.Path;
  header.Dimension = header.IO->GetNumberOfDimensions();
  // Trailing axes of size 1 (a 4-D NIfTI with one volume) are accepted as 3-D.
  unsigned int dimension = header.Dimension;
  while (dimension > 3 && header.IO->GetDimensions(dimension - 1) == 1)
  {
    --dimension;
  }
  if (dimension != 3)
  {
    std::ostringstream m;
    m << role << " " << path << " is a " << header.Dimension << "-D image; a 3-D label map is needed";
    throw InputError(m.str());
  }
  header.Dimension = 3;
  header.Components = header.IO->GetNumberOfComponents();
  // A Slicer segmentation's layers are the components of its voxels (.seg.nrrd, 4-D).
  if (header.Components != 1 && !EndsWithIgnoringCase(path, ".seg.nrrd"))
  {
    std::ostringstream m;
    m << role << " " << path << " has " << header.Components << " components per voxel; a label map has one";
    throw InputError(m.str());
  }
  header.ComponentType = header.IO->GetComponentType();
  if (!IsIntegerComponent(header.ComponentType) && header.ComponentType != itk::IOComponentEnum::FLOAT &&
      header.ComponentType != itk::IOComponentEnum::DOUBLE)
  {
    throw InputError(role + " " + path + " has pixel type " + ComponentName(header.ComponentType) +
                     "; a label map needs integer (or integer-valued float) pixels");
  }
}

/** Size, spacing, origin and direction of the three axes: voxels on every axis, positive finite
 * spacing, finite origin, an orthonormal direction matrix. */
void
ReadGeometry(ImageHeader & header, const std::string & role)
{
  const std::string & path = header.Path;
  for (unsigned int d = 0; d < 3; ++d)
  {
    header.Size.push_back(header.IO->GetDimensions(d));
    header.Spacing.push_back(header.IO->GetSpacing(d));
    header.Origin.push_back(header.IO->GetOrigin(d));
    header.Direction.push_back(header.IO->GetDirection(d));
    if (header.Size.back() == 0)
    {
      throw InputError(role + " " + path + " has no voxels (a size of 0 on axis " + std::to_string(d) + ")");
    }
    const double s = header.Spacing.back();
    if (!std::isfinite(s) || !(s > 0.0))
    {
      std::ostringstream m;
      m << role << " " << path << " has spacing " << s << " on axis " << d << "; spacing must be positive and finite";
      throw InputError(m.str());
    }
    if (!std::isfinite(header.Origin.back()))
    {
      throw InputError(role + " " + path + " has a non-finite origin on axis " + std::to_string(d));
    }
  }
  for (unsigned int a = 0; a < 3; ++a)
  {
    for (unsigned int b = 0; b < 3; ++b)
    {
      double dot = 0.0;
      for (unsigned int k = 0; k < 3 && k < header.Direction[a].size(); ++k)
      {
        dot += header.Direction[a][k] * header.Direction[b][k];
      }
      if (!std::isfinite(dot) || std::abs(dot - (a == b ? 1.0 : 0.0)) > 1e-4)
      {
        throw InputError(
          role + " " + path +
          " has a degenerate or non-orthonormal direction matrix; its axes must be perpendicular unit vectors");
      }
    }
  }
}

} // namespace

ImageHeader
ReadLabelMapHeader(const std::string & path, const std::string & role, bool checkVoxelCount)
{
  CheckImageFile(path, role);
  ImageHeader    header;
  CaptureConsole console; // ITK's and its libraries' messages while the header is read and checked
  header.Path = path;
  header.Role = role;
  FindReaderAndReadHeader(header, role, console);
  CheckVoxelKind(header, role);
  ReadGeometry(header, role);
  if (checkVoxelCount)
  {
    CheckVoxelCount(header, role);
  }
  return header;
}

void
CheckVoxelCount(const ImageHeader & header, const std::string & role)
{
  // A header announcing more voxels than any machine holds: refuse before allocating.
  double voxels = 1.0;
  for (const auto n : header.Size)
  {
    voxels *= static_cast<double>(n);
  }
  if (voxels > static_cast<double>(1ull << 34))
  {
    std::ostringstream m;
    m << role << " " << header.Path << " announces " << header.Size[0] << " x " << header.Size[1] << " x "
      << header.Size[2] << " voxels, more than this tool handles (2^34)";
    throw InputError(m.str());
  }
}

void
CheckOutputPath(const std::string & output, const std::vector<std::string> & inputs)
{
  const std::string   lower = Lower(output);
  static const char * extensions[] = { ".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd" };
  bool                known = false;
  for (const char * e : extensions)
  {
    known = known || EndsWithIgnoringCase(lower, e);
  }
  if (!known)
  {
    throw InputError("output " + output +
                     " has an unsupported extension; use .nrrd, .nhdr, .nii, .nii.gz, .mha or .mhd");
  }
  fs::path        parent = fs::path(output).parent_path();
  std::error_code ec;
  if (parent.empty())
  {
    parent = ".";
  }
  if (!fs::is_directory(parent, ec))
  {
    throw InputError("output folder does not exist: " + parent.string());
  }
  if (access(parent.c_str(), W_OK) != 0)
  {
    throw InputError("output folder is not writable: " + parent.string());
  }
  if (fs::is_directory(output, ec))
  {
    throw InputError("output " + output + " is a folder");
  }
  for (const auto & input : inputs)
  {
    if (fs::exists(output, ec) && fs::exists(input, ec) && fs::equivalent(output, input, ec))
    {
      throw InputError("output " + output + " is the input file; choose another output name");
    }
  }
}

void
WriteAtomically(const std::string & output, const std::function<void(const std::string &)> & write)
{
  static std::atomic<unsigned> counter{ 0 };
  fs::path                     target(output);
  fs::path                     parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const fs::path  tmp = parent / (".dgi-tmp-" + std::to_string(ProcessId()) + "-" + std::to_string(counter++));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec))
  {
    throw InputError("cannot write " + output + ": cannot create a temporary folder in " + parent.string());
  }
  try
  {
    ThrowIfInterrupted();
    write((tmp / target.filename()).string());
    ThrowIfInterrupted();
    // Move every file written (a .mhd header and its .raw, say) into place.
    for (const auto & entry : fs::directory_iterator(tmp))
    {
      const fs::path to = parent / entry.path().filename();
      fs::rename(entry.path(), to);
      RecordCommittedFile(to.string());
    }
    fs::remove(tmp, ec);
  }
  catch (const Interrupted &)
  {
    fs::remove_all(tmp, ec);
    throw;
  }
  catch (const itk::ExceptionObject & e)
  {
    fs::remove_all(tmp, ec);
    throw InputError("cannot write " + output + ": " + OneLine(e.GetDescription()));
  }
  catch (const std::exception & e)
  {
    fs::remove_all(tmp, ec);
    throw InputError("cannot write " + output + ": " + OneLine(e.what()));
  }
}

} // namespace dgi
