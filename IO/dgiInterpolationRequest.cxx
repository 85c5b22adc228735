#include "dgiInterpolationRequest.h"

namespace dgi
{

namespace
{
/** "a, b, c": the names of a table of names and values, for messages. */
template <typename TEnum>
std::string
NameList(const std::vector<std::pair<std::string, TEnum>> & names)
{
  std::string list;
  for (const auto & entry : names)
  {
    list += (list.empty() ? "" : ", ") + entry.first;
  }
  return list;
}

/** The value of `name` in the table; false if it has none. */
template <typename TEnum>
bool
FromName(const std::vector<std::pair<std::string, TEnum>> & names, const std::string & name, TEnum & value)
{
  for (const auto & entry : names)
  {
    if (entry.first == name)
    {
      value = entry.second;
      return true;
    }
  }
  return false;
}

/** The name of `value` in the table ("unknown" if it has none). */
template <typename TEnum>
std::string
NameOf(const std::vector<std::pair<std::string, TEnum>> & names, TEnum value)
{
  for (const auto & entry : names)
  {
    if (entry.second == value)
    {
      return entry.first;
    }
  }
  return "unknown";
}
} // namespace

const std::vector<std::pair<std::string, MethodEnum>> &
MethodNames()
{
  static const std::vector<std::pair<std::string, MethodEnum>> names = { { "shape", MethodEnum::ShapeBased },
                                                                         { "centroid", MethodEnum::CentroidGuided },
                                                                         { "disc-1999", MethodEnum::DiscGuided1999 },
                                                                         { "disc", MethodEnum::DiscGuided },
                                                                         { "disc-aligned",
                                                                           MethodEnum::DiscGuidedAligned } };
  return names;
}

std::string
MethodNameList()
{
  return NameList(MethodNames());
}

bool
MethodFromName(const std::string & name, MethodEnum & method)
{
  return FromName(MethodNames(), name, method);
}

std::string
MethodName(MethodEnum method)
{
  return NameOf(MethodNames(), method);
}

const std::vector<std::pair<std::string, LabelSlicesEnum>> &
LabelSlicesNames()
{
  static const std::vector<std::pair<std::string, LabelSlicesEnum>> names = {
    { "auto", LabelSlicesEnum::Auto }, { "shared", LabelSlicesEnum::Shared }, { "per-label", LabelSlicesEnum::PerLabel }
  };
  return names;
}

std::string
LabelSlicesNameList()
{
  return NameList(LabelSlicesNames());
}

bool
LabelSlicesFromName(const std::string & name, LabelSlicesEnum & rule)
{
  return FromName(LabelSlicesNames(), name, rule);
}

std::string
LabelSlicesName(LabelSlicesEnum rule)
{
  return NameOf(LabelSlicesNames(), rule);
}

std::string
MemoryLimitMessage(double                           bytes,
                   const std::vector<std::string> & parts,
                   double                           heldBytes,
                   const std::string &              heldName,
                   unsigned long long               limit,
                   const std::string &              option)
{
  std::string detail;
  for (const auto & part : parts)
  {
    detail += part + ", ";
  }
  if (!detail.empty())
  {
    detail += "10% for the allocator";
    if (heldBytes > 0.0)
    {
      detail += ", " + heldName + " " + itk::interpolation_detail::FormatBytes(heldBytes);
    }
  }
  return "this run needs about " + itk::interpolation_detail::FormatBytes(bytes + heldBytes) +
         (detail.empty() ? "" : " (" + detail + ")") + ", above the memory limit of " +
         itk::interpolation_detail::FormatBytes(static_cast<double>(limit)) + " (" + option + ")";
}

} // namespace dgi
