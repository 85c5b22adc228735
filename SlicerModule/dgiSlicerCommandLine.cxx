#include "dgiSlicerCommandLine.h"

#include "dgiImageIO.h"
#include "dgiSlicerModuleDescription.h"

#include <filesystem>
#include <fstream>

namespace dgi
{
namespace
{
/** "--name_with_underscores" (a Slicer longflag: letters, digits, underscores) as the tool's
 * "--name-with-underscores"; anything else unchanged. A "=value" part is kept as it is. */
std::string
ToolSpelling(const std::string & argument)
{
  if (argument.size() < 3 || argument.compare(0, 2, "--") != 0)
  {
    return argument;
  }
  const std::size_t end = std::min(argument.find('='), argument.size());
  std::string       key = argument.substr(0, end);
  for (std::size_t i = 2; i < key.size(); ++i)
  {
    const char c = key[i];
    const bool valid = c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (i > 2 && c >= '0' && c <= '9');
    if (!valid)
    {
      return argument;
    }
  }
  for (std::size_t i = 2; i < key.size(); ++i)
  {
    if (key[i] == '_')
    {
      key[i] = '-';
    }
  }
  return key + argument.substr(end);
}
} // namespace

const std::string &
SlicerModuleDescription()
{
  static const std::string description = dgiSlicerModuleDescriptionXml;
  return description;
}

SlicerCommandLine::SlicerCommandLine(int argc, char * argv[])
{
  if (argc > 0)
  {
    m_Arguments.emplace_back(argv[0]);
  }
  for (int i = 1; i < argc; ++i)
  {
    const std::string argument = argv[i];
    if (argument == "--")
    {
      m_Arguments.insert(m_Arguments.end(), argv + i, argv + argc);
      break;
    }
    if (argument == "--xml")
    {
      m_PrintXml = true;
      continue;
    }
    bool taken = false;
    for (const std::string option : { "--returnparameterfile", "--processinformationaddress" })
    {
      std::string value;
      if (argument == option)
      {
        if (i + 1 >= argc)
        {
          throw InputError(option + " needs a value");
        }
        value = argv[++i];
      }
      else if (argument.compare(0, option.size() + 1, option + "=") == 0)
      {
        value = argument.substr(option.size() + 1);
      }
      else
      {
        continue;
      }
      if (value.empty())
      {
        throw InputError(option + " needs a value");
      }
      // The process information address only means something to a module loaded into
      // Slicer's process as a shared library; this one runs as an executable: ignored.
      if (option == "--returnparameterfile")
      {
        m_ReturnParameterFile = value;
      }
      taken = true;
    }
    if (!taken)
    {
      m_Arguments.push_back(ToolSpelling(argument));
    }
  }
  if (!m_ReturnParameterFile.empty())
  {
    const auto      parent = std::filesystem::path(m_ReturnParameterFile).parent_path();
    std::error_code ec; // a name the system refuses is the same error, not a filesystem_error
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    {
      throw InputError("--returnparameterfile: output folder does not exist: " + parent.string());
    }
  }
  for (auto & a : m_Arguments)
  {
    m_Pointers.push_back(a.data());
  }
  m_Pointers.push_back(nullptr);
}

void
WriteReturnParameters(const std::string & path, const std::vector<std::pair<std::string, std::string>> & values)
{
  WriteAtomically(path, [&values](const std::string & file) {
    std::ofstream out(file);
    for (const auto & [name, value] : values)
    {
      out << name << " = " << value << "\n";
    }
    out.close();
    if (!out)
    {
      throw InputError("cannot write the return parameter file");
    }
  });
}

} // namespace dgi
