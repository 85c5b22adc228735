// libFuzzer harness: the tracked-sequence header parser dgi::ReadTrackedFrames (PLUS sequence
// metafiles, SlicerModule/dgiSectionIO.cxx). The first byte picks the file kind (.seq.mha,
// .seq.nrrd) and the number of frames the image is said to hold (0-15); the rest is the file.
// Valid outcomes: frames, or dgi::InputError.
#include "dgiFuzzSupport.h"
#include "dgiSectionIO.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size < 1 || size > 64 * 1024)
  {
    return -1;
  }
  const bool        nrrd = data[0] & 1u;
  const std::size_t frames = (data[0] >> 1) & 15u;
  const std::string path = dgi::fuzz::WriteInputFile(nrrd ? "input.seq.nrrd" : "input.seq.mha", data + 1, size - 1);
  try
  {
    const auto result = dgi::ReadTrackedFrames(path, frames);
    if (result.size() > frames)
    {
      __builtin_trap(); // more frames than the image holds
    }
    for (std::size_t k = 1; k < result.size(); ++k)
    {
      if (result[k].Index <= result[k - 1].Index || result[k].Index >= frames)
      {
        __builtin_trap(); // frames out of order or beyond the image
      }
    }
  }
  catch (const dgi::InputError &)
  {}
  return 0;
}
