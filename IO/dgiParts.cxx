#include "dgiParts.h"

#include "dgiInputError.h"

#include <cstdlib>
#include <filesystem>
#include <mutex>

#ifdef _WIN32
#  ifndef NOMINMAX
#    define NOMINMAX
#  endif
#  include <windows.h>
#else
#  include <dlfcn.h>
#endif

namespace dgi
{
namespace
{
namespace fs = std::filesystem;

std::mutex        g_Mutex;
const VtkPart *   g_Vtk = nullptr;
const DicomPart * g_Dicom = nullptr;

/** The file of the program or shared object holding this code. */
fs::path
ThisModule()
{
#ifdef _WIN32
  HMODULE module = nullptr;
  if (!GetModuleHandleExW(GET_MODULE_HANDLE_EX_FLAG_FROM_ADDRESS | GET_MODULE_HANDLE_EX_FLAG_UNCHANGED_REFCOUNT,
                          reinterpret_cast<LPCWSTR>(&ThisModule),
                          &module))
  {
    return {};
  }
  std::wstring name(32768, L'\0');
  const DWORD  n = GetModuleFileNameW(module, name.data(), static_cast<DWORD>(name.size()));
  name.resize(n);
  return fs::path(name);
#else
  Dl_info         info{};
  std::error_code ec;
  if (dladdr(reinterpret_cast<void *>(&ThisModule), &info) && info.dli_fname)
  {
    // A program's own name is argv[0] (a bare name when found on PATH); a shared object's is
    // the path it was loaded from.
    const fs::path named(info.dli_fname);
    if (named.has_parent_path() && fs::is_regular_file(named, ec))
    {
      return fs::canonical(named, ec);
    }
  }
#  ifdef __linux__
  return fs::read_symlink("/proc/self/exe", ec);
#  else
  return {};
#  endif
#endif
}

/** The folders searched for a part: DGI_PARTS_DIR alone when set, else the module's own
 * folder (a Slicer CLI module's folder) and ../lib/DiscGuidedInterpolation from it (the build
 * tree's bin/ and tests/, and an installed bin/). */
std::vector<fs::path>
PartFolders()
{
  if (const char * dir = std::getenv("DGI_PARTS_DIR"); dir && *dir)
  {
    return { fs::path(dir) };
  }
  const fs::path here = ThisModule().parent_path();
  if (here.empty())
  {
    return {};
  }
  return { here, here / ".." / "lib" / "DiscGuidedInterpolation" };
}

const void *
LoadPart(const std::string & name, const char * entry, const std::string & purpose)
{
  const std::string file = std::string(DGI_PART_PREFIX) + name + DGI_PART_SUFFIX;
  std::string       searched;
  for (const fs::path & folder : PartFolders())
  {
    const fs::path  path = folder / file;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
    {
      searched += (searched.empty() ? "" : ", ") + folder.lexically_normal().string();
      continue;
    }
#ifdef _WIN32
    HMODULE handle = LoadLibraryW(path.wstring().c_str());
    if (!handle)
    {
      throw InputError(purpose + " needs " + path.string() + ", which Windows could not load (error " +
                       std::to_string(GetLastError()) + ")");
    }
    const void * part = nullptr;
    if (const auto get = reinterpret_cast<const void * (*)()>(GetProcAddress(handle, entry)))
    {
      part = get();
    }
#else
    void * handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
    {
      const char * why = dlerror();
      throw InputError(purpose + " needs " + path.string() + ", which could not be loaded: " + (why ? why : "?"));
    }
    const void * part = nullptr;
    if (const auto get = reinterpret_cast<const void * (*)()>(dlsym(handle, entry)))
    {
      part = get();
    }
#endif
    if (!part || *static_cast<const unsigned *>(part) != PartsInterfaceVersion)
    {
      throw InputError(purpose + " needs " + path.string() +
                       ", which is not a part of this build of DiscGuidedInterpolation (rebuild or reinstall it)");
    }
    return part; // never unloaded: its functions may be called until the process ends
  }
  throw InputError(purpose + " needs " + file + ", which is in none of " + (searched.empty() ? "no folder" : searched) +
                   " (install it beside the tool, or set DGI_PARTS_DIR to its folder)");
}
/** The part in `slot`, loaded on the first call. */
template <typename TPart>
const TPart &
LoadOnce(const TPart *& slot, const char * name, const char * entry, const std::string & purpose)
{
  std::lock_guard<std::mutex> lock(g_Mutex);
  if (!slot)
  {
    slot = static_cast<const TPart *>(LoadPart(name, entry, purpose));
  }
  return *slot;
}
} // namespace

const VtkPart &
LoadVtkPart(const std::string & purpose)
{
  return LoadOnce(g_Vtk, "DiscGuidedInterpolationVTK", "dgiVtkPart", purpose);
}

const DicomPart &
LoadDicomPart(const std::string & purpose)
{
  return LoadOnce(g_Dicom, "DiscGuidedInterpolationDICOM", "dgiDicomPart", purpose);
}

void
ProvideParts(const VtkPart * vtk, const DicomPart * dicom)
{
  std::lock_guard<std::mutex> lock(g_Mutex);
  g_Vtk = vtk ? vtk : g_Vtk;
  g_Dicom = dicom ? dicom : g_Dicom;
}

void
ThrowPartError(const std::string & message)
{
  if (!message.empty())
  {
    throw InputError(message);
  }
}

} // namespace dgi
