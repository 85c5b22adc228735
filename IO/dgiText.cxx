#include "dgiText.h"

#include "dgiInputError.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace dgi
{

std::string
Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool
EndsWithIgnoringCase(const std::string & text, const std::string & suffix)
{
  if (text.size() < suffix.size())
  {
    return false;
  }
  return std::equal(suffix.rbegin(), suffix.rend(), text.rbegin(), [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == b;
  });
}

std::string
OneLine(const std::string & message)
{
  std::string s = message;
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  // ITK's exception descriptions start "ITK ERROR: ClassName(0x...): " (or "itk::ERROR: ").
  for (const std::string prefix : { "ITK ERROR: ", "itk::ERROR: " })
  {
    if (s.rfind(prefix, 0) == 0)
    {
      // The class name and address, when there is one (itkGenericExceptionMacro has none, and
      // the message itself may hold "): ").
      const auto p = s.find("): ");
      const auto q = s.find('(', prefix.size());
      const bool named =
        p != std::string::npos && q < p && s.compare(q, 3, "(0x") == 0 && s.find(' ', prefix.size()) > q;
      s = named ? s.substr(p + 3) : s.substr(prefix.size());
    }
  }
  // Collapse runs of spaces left by the line breaks.
  s.erase(std::unique(s.begin(), s.end(), [](char a, char b) { return a == ' ' && b == ' '; }), s.end());
  const auto first = s.find_first_not_of(' ');
  const auto last = s.find_last_not_of(' ');
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

std::vector<long long>
ParseIntegerList(const std::string & text, const std::string & option)
{
  std::vector<long long> values;
  std::stringstream      in(text);
  std::string            item;
  while (std::getline(in, item, ','))
  {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    if (first == std::string::npos)
    {
      throw InputError(option + " needs a comma-separated list of integers; got '" + text + "'");
    }
    item = item.substr(first, last - first + 1);
    char * end = nullptr;
    errno = 0;
    const long long v = std::strtoll(item.c_str(), &end, 10);
    if (end == item.c_str() || *end != '\0' || errno == ERANGE)
    {
      throw InputError(option + " needs a comma-separated list of integers; '" + item + "' is not one");
    }
    values.push_back(v);
  }
  if (values.empty() || (!text.empty() && text.back() == ','))
  {
    throw InputError(option + " needs a comma-separated list of integers; got '" + text + "'");
  }
  return values;
}

std::vector<LabelValue>
ParseLabelList(const std::string & text, const std::string & option)
{
  std::vector<LabelValue> values;
  std::stringstream       in(text);
  std::string             item;
  auto                    refuse = [&](const std::string & why) {
    throw InputError(option + " needs a comma-separated list of labels (integers from -2^63 to 2^64 - 1); " + why);
  };
  while (std::getline(in, item, ','))
  {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    if (first == std::string::npos)
    {
      refuse("got '" + text + "'");
    }
    item = item.substr(first, last - first + 1);
    char * end = nullptr;
    errno = 0;
    if (item[0] == '-')
    {
      const long long v = std::strtoll(item.c_str(), &end, 10);
      if (end == item.c_str() || *end != '\0' || errno == ERANGE)
      {
        refuse("'" + item + "' is not one");
      }
      values.push_back(LabelValue::FromSigned(v));
    }
    else
    {
      const unsigned long long v = std::strtoull(item.c_str(), &end, 10);
      if (end == item.c_str() || *end != '\0' || errno == ERANGE ||
          !std::isdigit(static_cast<unsigned char>(item[item[0] == '+' ? 1 : 0])))
      {
        refuse("'" + item + "' is not one");
      }
      values.push_back(LabelValue::FromUnsigned(v));
    }
  }
  if (values.empty() || (!text.empty() && text.back() == ','))
  {
    refuse("got '" + text + "'");
  }
  return values;
}

} // namespace dgi
