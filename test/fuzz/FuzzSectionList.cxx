// libFuzzer harness: the section list reader dgi::ReadSectionList (SlicerModule/dgiSectionIO.cxx).
// The input is the list; the folder beside it holds the files a.nrrd, b.nrrd and sub/c.nrrd, so
// that lines can name files that exist. Valid outcomes: paths that exist, or dgi::InputError.
#include "dgiFuzzSupport.h"
#include "dgiSectionIO.h"

#include <filesystem>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size > 16 * 1024)
  {
    return -1;
  }
  static const bool made = [] {
    std::filesystem::create_directories(dgi::fuzz::WorkFolder() / "sub");
    for (const char * name : { "a.nrrd", "b.nrrd", "sub/c.nrrd" })
    {
      std::ofstream(dgi::fuzz::WorkFolder() / name) << "NRRD0004\n";
    }
    return true;
  }();
  (void)made;
  const std::string list = dgi::fuzz::WriteInputFile("sections.txt", data, size);
  try
  {
    const auto paths = dgi::ReadSectionList(list);
    if (paths.empty())
    {
      __builtin_trap(); // an empty list must be refused
    }
    for (const auto & p : paths)
    {
      if (!std::filesystem::exists(p))
      {
        __builtin_trap(); // a path that does not exist must be refused
      }
    }
  }
  catch (const dgi::InputError &)
  {}
  return 0;
}
