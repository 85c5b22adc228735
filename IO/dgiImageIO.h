// Label-map files for the tools and the Python module: header checks before any pixel is read,
// reading with pixel-type dispatch, and writing that leaves no partial file.
#ifndef dgiImageIO_h
#define dgiImageIO_h

#include "dgiCompleteness.h"
#include "dgiInputError.h"
#include "dgiText.h"

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOBase.h"

#include <functional>
#include <future>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dgi
{

/** What a file's header says, read without loading the pixels. */
struct ImageHeader
{
  std::string                      Path;
  std::string                      Role; // what the file is to the tool ("input", "reference", ...)
  itk::ImageIOBase::Pointer        IO;
  unsigned int                     Dimension = 0;
  unsigned int                     Components = 0;
  itk::IOComponentEnum             ComponentType = itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  std::vector<std::size_t>         Size;
  std::vector<double>              Spacing;
  std::vector<double>              Origin;
  std::vector<std::vector<double>> Direction; // Direction[axis] = direction cosines of that axis
};

/** Reads and checks the header of a 3-D scalar label map: the file exists and is readable
 * by ITK, has 3 dimensions, one component, a non-empty grid, positive finite spacing, a finite
 * origin and an orthonormal direction matrix. Throws InputError naming the problem. */
ImageHeader
ReadLabelMapHeader(const std::string & path, const std::string & role = "input", bool checkVoxelCount = true);

/** Refuses a header announcing more than 2^34 voxels (ReadLabelMapHeader does unless told not
 * to, so that a caller can first check the header against its memory limit). */
void
CheckVoxelCount(const ImageHeader & header, const std::string & role);

/** True for the component types read as integer labels. */
bool
IsIntegerComponent(itk::IOComponentEnum type);

/** The name of a component type as users know it ("unsigned char", "float", ...). */
std::string
ComponentName(itk::IOComponentEnum type);

/** Checks that `output` can be written: a supported extension, an existing folder, and not
 * the same file as any of `inputs`. Throws InputError. */
void
CheckOutputPath(const std::string & output, const std::vector<std::string> & inputs);

/** While alive, captures what libraries print on std::cout and std::cerr (MetaIO and ITK's
 * output window print there), so that a tool's error stays on one line. */
class CaptureConsole
{
public:
  CaptureConsole();
  ~CaptureConsole();
  /** The first line captured, or empty. */
  std::string
  FirstLine() const;

private:
  std::stringstream m_Buffer;
  std::streambuf *  m_Out;
  std::streambuf *  m_Err;
};

/** Reads the image of a checked header. Throws InputError when the pixels cannot be read
 * (a truncated file, say: dgiCompleteness.h). The completeness check runs on a thread of its
 * own while ITK reads, since both inflate a compressed file, the larger part of reading one
 * (doc/performance.md); its verdict comes before ITK's result is used or ITK's error is
 * reported, so a truncated file is refused as such whatever ITK made of it. */
template <typename TImage>
typename TImage::Pointer
ReadImage(const ImageHeader & header)
{
  auto complete =
    std::async(std::launch::async,
               [path = header.Path, bytes = static_cast<double>(header.IO->GetImageSizeInBytes()), role = header.Role] {
                 CheckPixelDataComplete(path, bytes, role);
               });
  // The pixels are read through a fresh ImageIO of the header's kind, which goes with the
  // reader: ITK's NIfTI IO keeps the file's whole decoded buffer until it is destroyed, and the
  // header's IO lives as long as the header (134 MB more at the peak of a 512^3 map).
  itk::ImageIOBase::Pointer io = dynamic_cast<itk::ImageIOBase *>(header.IO->CreateAnother().GetPointer());
  auto                      reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(header.Path);
  reader->SetImageIO(io ? io : header.IO);
  std::optional<std::string> failure; // ITK's error, reported after the check's verdict
  {
    CaptureConsole console;
    try
    {
      reader->Update();
    }
    catch (const itk::ExceptionObject & e)
    {
      failure = OneLine(e.GetDescription());
    }
  }
  complete.get(); // throws the check's InputError
  if (failure)
  {
    throw InputError("cannot read the pixels of " + header.Path + ": " + *failure);
  }
  return reader->GetOutput();
}

/** Writes a file through a temporary folder beside it, then moves it into place, so that an
 * error or an interruption leaves no partial output. */
void
WriteAtomically(const std::string & output, const std::function<void(const std::string &)> & write);

template <typename TImage>
void
WriteImage(const TImage * image, const std::string & output)
{
  WriteAtomically(output, [image](const std::string & path) {
    auto writer = itk::ImageFileWriter<TImage>::New();
    writer->SetFileName(path);
    writer->SetInput(image);
    writer->UseCompressionOn();
    writer->Update();
  });
}


/** Calls `label(T{})` with the integer pixel type T that reads a file's integer component type
 * (unsigned long and long as their 64-bit types), else returns `otherwise()`: the one place
 * that maps a header's component type onto the label pixel types the tools instantiate. */
template <typename TLabel, typename TOtherwise>
decltype(auto)
DispatchIntegerComponent(itk::IOComponentEnum type, TLabel && label, TOtherwise && otherwise)
{
  using C = itk::IOComponentEnum;
  switch (type)
  {
    case C::UCHAR:
      return label(static_cast<unsigned char>(0));
    case C::CHAR:
      return label(static_cast<signed char>(0));
    case C::USHORT:
      return label(static_cast<unsigned short>(0));
    case C::SHORT:
      return label(static_cast<short>(0));
    case C::UINT:
      return label(static_cast<unsigned int>(0));
    case C::INT:
      return label(static_cast<int>(0));
    case C::ULONG:
    case C::ULONGLONG:
      return label(static_cast<unsigned long long>(0));
    case C::LONG:
    case C::LONGLONG:
      return label(static_cast<long long>(0));
    default:
      return otherwise();
  }
}

} // namespace dgi

#endif
