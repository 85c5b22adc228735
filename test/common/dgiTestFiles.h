// Small helpers of the end-to-end tests: a file's bytes, and a word quoted for /bin/sh.
#ifndef dgiTestFiles_h
#define dgiTestFiles_h

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace dgi
{
namespace test
{

/** The whole file as bytes (empty if it cannot be opened). */
inline std::string
ReadFile(const std::filesystem::path & path)
{
  std::ifstream     in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/** `s` as one single-quoted word for /bin/sh. */
inline std::string
ShellQuote(const std::string & s)
{
  std::string q = "'";
  for (const char c : s)
  {
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  }
  return q + "'";
}

} // namespace test
} // namespace dgi

#endif
