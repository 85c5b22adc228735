// What a part's module (dgiParts.h) needs: the export of its entry point, and its functions'
// errors as strings (no exception crosses the module's border).
#ifndef dgiPartExport_h
#define dgiPartExport_h

#include <exception>
#include <string>

#ifdef _WIN32
#  define DGI_PART_EXPORT __declspec(dllexport)
#else
#  define DGI_PART_EXPORT __attribute__((visibility("default")))
#endif

namespace dgi
{
/** Runs `work`: an empty string when it returns, the message of what it threw otherwise. */
template <typename TWork>
std::string
PartError(TWork && work)
{
  try
  {
    work();
    return {};
  }
  catch (const std::exception & e)
  {
    return e.what();
  }
}
} // namespace dgi

#endif
