// Helpers shared by DiscGuidedInterpolationEvaluate and DiscGuidedInterpolationBenchmark:
// option lists, number formatting, aligned and tab-separated tables, reading a truth label map
// as int labels, and the sparsification convention of the evaluation (every k-th slice kept
// from the first labelled one, every kept slice of the span annotated).
#ifndef dgiToolSupport_h
#define dgiToolSupport_h

#include "dgiImageIO.h"
#include "dgiPhantoms.h"
#include "itkImage.h"
#include "itkImageRegionConstIteratorWithIndex.h"

#include <tclap/ArgException.h>

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace dgi
{
namespace tools
{
/** The label maps of the tools: 32-bit integer labels. */
using LabelImage = itk::Image<int, 3>;

/** The methods' command-line names, in the order the tools list them. */
inline const std::vector<std::string> &
MethodNames()
{
  static const std::vector<std::string> names = { "shape", "centroid", "disc-1999", "disc", "disc-aligned" };
  return names;
}

inline std::string
Join(const std::vector<std::string> & items, const std::string & separator)
{
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
  {
    s += (i ? separator : "") + items[i];
  }
  return s;
}

/** Splits "a, b,c" at commas, trimming blanks; a trailing comma gives a last empty item. */
inline std::vector<std::string>
SplitList(const std::string & text)
{
  std::vector<std::string> items;
  std::stringstream        in(text);
  std::string              item;
  while (std::getline(in, item, ','))
  {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    items.push_back(first == std::string::npos ? std::string() : item.substr(first, last - first + 1));
  }
  if (!text.empty() && text.back() == ',')
  {
    items.emplace_back();
  }
  return items;
}

/** A number with `decimals` decimals; inf, -inf and nan spelled out. */
inline std::string
Fixed(double value, int decimals)
{
  if (std::isinf(value))
  {
    return value > 0 ? "inf" : "-inf";
  }
  if (std::isnan(value))
  {
    return "nan";
  }
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

/** Reads a label map whose pixels are not all representable as int (float, double, wide
 * integers) and converts it, refusing non-integer values and values out of int's range. */
inline LabelImage::Pointer
ReadConverted(const dgi::ImageHeader & header)
{
  using DoubleImage = itk::Image<double, 3>;
  const auto source = dgi::ReadImage<DoubleImage>(header);
  auto       image = LabelImage::New();
  image->SetRegions(source->GetLargestPossibleRegion());
  image->CopyInformation(source);
  image->Allocate();
  const bool                                          isFloat = !dgi::IsIntegerComponent(header.ComponentType);
  itk::ImageRegionConstIteratorWithIndex<DoubleImage> it(source, source->GetLargestPossibleRegion());
  int *                                               out = image->GetBufferPointer();
  for (; !it.IsAtEnd(); ++it, ++out)
  {
    const double v = it.Get();
    if (std::floor(v) != v)
    {
      std::ostringstream m;
      m << "truth " << header.Path << " has " << dgi::ComponentName(header.ComponentType)
        << " pixels and a non-integer value " << std::setprecision(17) << v << " at voxel " << it.GetIndex()
        << "; a label map needs integer labels";
      throw dgi::InputError(m.str());
    }
    if (v < static_cast<double>(INT_MIN) || v > static_cast<double>(INT_MAX))
    {
      std::ostringstream m;
      m << "truth " << header.Path << " has the value " << std::setprecision(17) << v << " at voxel " << it.GetIndex()
        << ", outside the range of " << (isFloat ? "" : "32-bit ") << "integer labels";
      throw dgi::InputError(m.str());
    }
    *out = static_cast<int>(v);
  }
  return image;
}

/** Reads the pixels of a checked header as int labels. */
inline LabelImage::Pointer
ReadTruth(const dgi::ImageHeader & header)
{
  using C = itk::IOComponentEnum;
  switch (header.ComponentType)
  {
    case C::UCHAR:
    case C::CHAR:
    case C::USHORT:
    case C::SHORT:
    case C::INT:
      return dgi::ReadImage<LabelImage>(header);
    default:
      return ReadConverted(header);
  }
}

/** Prints a table with its columns padded to their widest cell: the columns flagged in `left`
 * left-aligned, the others (and those beyond `left`) right-aligned, two blanks between
 * columns, no trailing blanks. */
inline void
PrintTable(std::ostream &                                out,
           const std::vector<std::string> &              header,
           const std::vector<std::vector<std::string>> & rows,
           const std::vector<bool> &                     left)
{
  std::vector<std::size_t> width;
  for (const auto & h : header)
  {
    width.push_back(h.size());
  }
  for (const auto & cells : rows)
  {
    for (std::size_t c = 0; c < cells.size() && c < width.size(); ++c)
    {
      width[c] = std::max(width[c], cells[c].size());
    }
  }
  auto print = [&out, &width, &left](const std::vector<std::string> & cells) {
    std::string line;
    for (std::size_t c = 0; c < cells.size() && c < width.size(); ++c)
    {
      const std::string pad(width[c] - cells[c].size(), ' ');
      line += (c ? "  " : "") + (c < left.size() && left[c] ? cells[c] + pad : pad + cells[c]);
    }
    line.erase(line.find_last_not_of(' ') + 1);
    out << line << '\n';
  };
  print(header);
  for (const auto & cells : rows)
  {
    print(cells);
  }
  out.flush();
}

/** Writes a table tab-separated with a header line, atomically (dgi::WriteAtomically). */
inline void
WriteTsv(const std::string &                           path,
         const std::vector<std::string> &              header,
         const std::vector<std::vector<std::string>> & rows)
{
  dgi::WriteAtomically(path, [&header, &rows](const std::string & tmp) {
    std::ofstream out(tmp);
    out << Join(header, "\t") << '\n';
    for (const auto & cells : rows)
    {
      out << Join(cells, "\t") << '\n';
    }
    out.close();
    if (!out)
    {
      throw std::runtime_error("writing the table failed");
    }
  });
}

/** Checks that a table can be written to `path` before any work is done, and that it is not
 * the file `truth`. */
inline void
CheckTsvPath(const std::string & path, const std::string & truth)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path        parent = fs::path(path).parent_path();
  if (parent.empty())
  {
    parent = ".";
  }
  if (!fs::is_directory(parent, ec))
  {
    throw dgi::InputError("--tsv folder does not exist: " + parent.string());
  }
  if (access(parent.c_str(), W_OK) != 0)
  {
    throw dgi::InputError("--tsv folder is not writable: " + parent.string());
  }
  if (fs::is_directory(path, ec))
  {
    throw dgi::InputError("--tsv " + path + " is a folder");
  }
  if (fs::exists(path, ec) && fs::exists(truth, ec) && fs::equivalent(path, truth, ec))
  {
    throw dgi::InputError("--tsv " + path + " is the truth file; choose another name");
  }
}

/** A truth sparsified the way the evaluation does it. */
struct SparseMap
{
  /** The truth with every slice but every k-th one (from the first labelled slice) zeroed. */
  LabelImage::Pointer Image;
  /** The kept slices that hold a label (indices along the axis). */
  std::vector<itk::IndexValueType> Kept;
  /** The annotated slices: every k-th slice from the first to the last kept slice holding a
   * label, those left empty included (the annotator saw no label there, which caps objects).
   * Empty when fewer than two kept slices hold a label. */
  std::vector<itk::IndexValueType> Annotated;
  /** Per label (in the order of `labels`): the kept slices holding it. Empty when fewer than
   * two kept slices hold a label. */
  std::vector<std::set<itk::IndexValueType>> LabelKept;
};

/** Keeps every `every`-th slice of `truth` along `axis` (dgi::phantom::KeepEveryKthSlice) and
 * lists the annotated slices and the kept slices of each label. `labels`: the sorted labels
 * of the truth. Interpolation needs Kept.size() >= 2; the caller checks. */
inline SparseMap
Sparsify(const LabelImage * truth, const std::vector<int> & labels, unsigned int axis, unsigned int every)
{
  SparseMap sparse;
  sparse.Image = LabelImage::New();
  sparse.Image->SetRegions(truth->GetLargestPossibleRegion());
  sparse.Image->CopyInformation(truth);
  sparse.Image->Allocate();
  const std::size_t nPixels = truth->GetBufferedRegion().GetNumberOfPixels();
  std::copy(truth->GetBufferPointer(), truth->GetBufferPointer() + nPixels, sparse.Image->GetBufferPointer());
  sparse.Kept = dgi::phantom::KeepEveryKthSlice(sparse.Image.GetPointer(), axis, every);
  if (sparse.Kept.size() < 2)
  {
    return sparse;
  }
  for (itk::IndexValueType s = sparse.Kept.front(); s <= sparse.Kept.back(); s += every)
  {
    sparse.Annotated.push_back(s);
  }
  sparse.LabelKept.resize(labels.size());
  itk::ImageRegionConstIteratorWithIndex<LabelImage> it(sparse.Image, sparse.Image->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const int v = it.Get();
    if (v == 0)
    {
      continue;
    }
    const auto l = std::lower_bound(labels.begin(), labels.end(), v) - labels.begin();
    sparse.LabelKept[l].insert(it.GetIndex()[axis]);
  }
  return sparse;
}

} // namespace tools
} // namespace dgi

#endif
