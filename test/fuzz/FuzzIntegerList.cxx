// libFuzzer harness: option values parsed by dgi::ParseIntegerList (--labels, --slices;
// SlicerModule/dgiImageIO.h). Valid outcomes: a non-empty list that prints back to an
// equivalent text, or dgi::InputError.
#include "dgiImageIO.h"

#include <cstdint>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size > 4096)
  {
    return -1;
  }
  const std::string text(reinterpret_cast<const char *>(data), size);
  try
  {
    const auto values = dgi::ParseIntegerList(text, "--labels");
    if (values.empty())
    {
      __builtin_trap();
    }
    // The values printed back parse to the same list.
    std::string again;
    for (const long long v : values)
    {
      again += (again.empty() ? "" : ",") + std::to_string(v);
    }
    if (dgi::ParseIntegerList(again, "--labels") != values)
    {
      __builtin_trap();
    }
  }
  catch (const dgi::InputError &)
  {}
  return 0;
}
