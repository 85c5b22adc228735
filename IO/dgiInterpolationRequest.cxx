#include "dgiInterpolationRequest.h"

namespace dgi
{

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
  std::string list;
  for (const auto & entry : MethodNames())
  {
    list += (list.empty() ? "" : ", ") + entry.first;
  }
  return list;
}

bool
MethodFromName(const std::string & name, MethodEnum & method)
{
  for (const auto & entry : MethodNames())
  {
    if (entry.first == name)
    {
      method = entry.second;
      return true;
    }
  }
  return false;
}

std::string
MethodName(MethodEnum method)
{
  for (const auto & entry : MethodNames())
  {
    if (entry.second == method)
    {
      return entry.first;
    }
  }
  return "unknown";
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
  std::string list;
  for (const auto & entry : LabelSlicesNames())
  {
    list += (list.empty() ? "" : ", ") + entry.first;
  }
  return list;
}

bool
LabelSlicesFromName(const std::string & name, LabelSlicesEnum & rule)
{
  for (const auto & entry : LabelSlicesNames())
  {
    if (entry.first == name)
    {
      rule = entry.second;
      return true;
    }
  }
  return false;
}

std::string
LabelSlicesName(LabelSlicesEnum rule)
{
  for (const auto & entry : LabelSlicesNames())
  {
    if (entry.second == rule)
    {
      return entry.first;
    }
  }
  return "unknown";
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
