// What a structure set or a segmentation tells of its labels beyond their values: names,
// colours, the layer each lies in (structures that overlap cannot share one label map), and
// the identifier the source gave it. Every output and the report keep them.
#ifndef dgiNamedLabels_h
#define dgiNamedLabels_h

#include "dgiText.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace dgi
{

struct NamedLabel
{
  unsigned long long    Value = 0; // the label's value in its layer's label map
  unsigned int          Layer = 0; // the label map it lies in (0 for a plain label map)
  std::string           Name;
  std::array<double, 3> Colour{ 0.5, 0.5, 0.5 }; // red, green, blue from 0 to 1
  bool                  HasColour = false;
  std::string           Id; // the source's own identifier: an ROI number, a segment ID
  // Other per-label fields the source carries and an output of the same kind writes back (a
  // segment's tags, an ROI's interpreted type), by the source's key.
  std::map<std::string, std::string> Fields;
};

using NamedLabels = std::vector<NamedLabel>;

/** The labels of `layer`, in order. */
inline std::vector<const NamedLabel *>
LabelsOfLayer(const NamedLabels & labels, unsigned int layer)
{
  std::vector<const NamedLabel *> result;
  for (const auto & l : labels)
  {
    if (l.Layer == layer)
    {
      result.push_back(&l);
    }
  }
  return result;
}

/** The number of layers the labels use (at least 1). */
inline unsigned int
LayerCount(const NamedLabels & labels)
{
  unsigned int n = 1;
  for (const auto & l : labels)
  {
    n = std::max(n, l.Layer + 1);
  }
  return n;
}

} // namespace dgi

#endif
