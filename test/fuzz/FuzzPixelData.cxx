// libFuzzer harness: the completeness check of image files, dgi::CheckPixelDataComplete
// (IO/dgiCompleteness.cxx): it parses NRRD and MetaImage headers itself, finds the data (attached
// or detached), reads NIfTI's vox_offset and inflates gzip and zlib streams. The first byte picks
// the file name (.nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd) and the announced size; the rest (at
// most 64 kB) is the file. Valid outcomes: returning, or dgi::InputError.
#include "dgiCompleteness.h"
#include "dgiFuzzSupport.h"
#include "dgiInputError.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size < 1 || size > 65536)
  {
    return -1;
  }
  static const char * names[8] = { "a.nii", "a.nii.gz", "a.nrrd", "a.nhdr", "a.mha", "a.mhd", "a.nrrd", "a.mha" };
  static const double bytes[4] = { 0.0, 64.0, 4096.0, 1e12 };
  const std::string   path = dgi::fuzz::WriteInputFile(names[data[0] & 7u], data + 1, size - 1);
  // A detached data file beside the header, as the headers may name it.
  dgi::fuzz::WriteInputFile("a.raw", data + 1, (size - 1) / 2);
  try
  {
    dgi::CheckPixelDataComplete(path, bytes[(data[0] >> 3) & 3u], "input");
  }
  catch (const dgi::InputError &)
  {}
  return 0;
}
