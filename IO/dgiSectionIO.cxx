#include "dgiSectionIO.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace dgi
{

namespace
{

std::string
Trim(const std::string & s)
{
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return "";
  }
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

using Fields = std::map<std::string, std::string>;

/** The sequence header's key = value fields: up to ElementDataFile (MetaImage) or the first
 * blank line (NRRD, where a field is key:=value); at most 16 MB. */
Fields
ReadSequenceFields(std::istream & in, const std::string & path, bool nrrd)
{
  Fields      fields;
  std::string line;
  std::size_t read = 0;
  while (std::getline(in, line))
  {
    read += line.size() + 1;
    if (read > (16u << 20))
    {
      throw InputError(path + ": the sequence header is longer than 16 MB; is it a sequence file?");
    }
    const std::string t = Trim(line);
    if (nrrd && t.empty())
    {
      break;
    }
    const auto sep = nrrd ? line.find(":=") : line.find('=');
    if (sep == std::string::npos)
    {
      continue;
    }
    const std::string key = Trim(line.substr(0, sep));
    const std::string value = Trim(line.substr(sep + (nrrd ? 2 : 1)));
    if (!nrrd && key == "ElementDataFile")
    {
      break;
    }
    fields[key] = value;
  }
  return fields;
}

using FramesByTransform = std::map<std::string, std::set<std::size_t>>;

/** The frames given for each transform name, from the keys Seq_Frame<digits>_<name>Transform.
 * Parsed by hand: std::regex recurses per character and overflows the stack on a long key (a
 * 30 kB header line crashed it). */
FramesByTransform
FrameTransforms(const Fields & fields, const std::string & path)
{
  FramesByTransform byName;
  const std::string head = "Seq_Frame", tail = "Transform";
  for (const auto & f : fields)
  {
    const std::string & key = f.first;
    if (key.size() < head.size() + tail.size() + 3 || key.compare(0, head.size(), head) != 0 ||
        key.compare(key.size() - tail.size(), tail.size(), tail) != 0)
    {
      continue;
    }
    std::size_t digits = head.size();
    while (digits < key.size() && std::isdigit(static_cast<unsigned char>(key[digits])))
    {
      ++digits;
    }
    if (digits == head.size() || key[digits] != '_' || digits + 1 >= key.size() - tail.size())
    {
      continue; // no frame number, or no transform name
    }
    std::size_t frame = 0;
    const auto  parsed = std::from_chars(key.data() + head.size(), key.data() + digits, frame);
    if (parsed.ec != std::errc())
    {
      throw InputError(path + ": the frame number of the field " + key.substr(0, 64) + "... is out of range");
    }
    byName[key.substr(digits + 1, key.size() - tail.size() - digits - 1)].insert(frame);
  }
  return byName;
}

/** The transform that places the images: ImageToReference, else the only one given for every
 * frame. */
std::string
PlacingTransform(const FramesByTransform & byName, std::size_t frames, const std::string & path)
{
  std::string name;
  if (byName.count("ImageToReference"))
  {
    name = "ImageToReference";
  }
  else
  {
    for (const auto & n : byName)
    {
      if (n.second.size() == frames)
      {
        if (!name.empty())
        {
          throw InputError(path + ": frames carry several transforms (" + name + ", " + n.first +
                           ", ...) and none is ImageToReference; which one places the image is unclear");
        }
        name = n.first;
      }
    }
  }
  if (name.empty())
  {
    throw InputError(path + ": no frame transform found (expected fields Seq_Frame0000_ImageToReferenceTransform = "
                            "16 numbers)");
  }
  return name;
}

/** Each frame's matrix of the named transform (16 finite numbers, affine), frames whose status
 * is not OK left out. */
std::vector<TrackedFrame>
FrameMatrices(const Fields & fields, const std::string & name, std::size_t frames, const std::string & path)
{
  std::vector<TrackedFrame> result;
  for (std::size_t k = 0; k < frames; ++k)
  {
    std::ostringstream prefix;
    prefix << "Seq_Frame" << std::setw(4) << std::setfill('0') << k << "_" << name << "Transform";
    const auto status = fields.find(prefix.str() + "Status");
    if (status != fields.end() && status->second != "OK")
    {
      continue; // the tracker lost this frame
    }
    const auto it = fields.find(prefix.str());
    if (it == fields.end())
    {
      throw InputError(path + ": frame " + std::to_string(k) + " has no field " + prefix.str());
    }
    std::istringstream values(it->second);
    TrackedFrame       frame;
    frame.Index = k;
    for (double & v : frame.Matrix)
    {
      if (!(values >> v) || !std::isfinite(v))
      {
        throw InputError(path + ": field " + prefix.str() + " must hold 16 finite numbers; got '" + it->second + "'");
      }
    }
    std::string extra;
    if (values >> extra)
    {
      throw InputError(path + ": field " + prefix.str() + " must hold 16 finite numbers; got '" + it->second + "'");
    }
    if (frame.Matrix[12] != 0.0 || frame.Matrix[13] != 0.0 || frame.Matrix[14] != 0.0 || frame.Matrix[15] != 1.0)
    {
      throw InputError(path + ": field " + prefix.str() + " is not an affine transform (last row must be 0 0 0 1)");
    }
    result.push_back(frame);
  }
  return result;
}
} // namespace

bool
IsTrackedSequenceFile(const std::string & path)
{
  return EndsWithIgnoringCase(path, ".seq.mha") || EndsWithIgnoringCase(path, ".seq.mhd") ||
         EndsWithIgnoringCase(path, ".seq.nrrd");
}

std::vector<TrackedFrame>
ReadTrackedFrames(const std::string & path, std::size_t frames)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError("cannot open the sequence file " + path);
  }
  const Fields                    fields = ReadSequenceFields(in, path, EndsWithIgnoringCase(path, ".seq.nrrd"));
  const FramesByTransform         byName = FrameTransforms(fields, path);
  const std::string               name = PlacingTransform(byName, frames, path);
  const std::vector<TrackedFrame> result = FrameMatrices(fields, name, frames, path);
  // A transform for a frame the image does not hold: the header and the image disagree.
  for (const auto & f : byName.at(name))
  {
    if (f >= frames)
    {
      throw InputError(path + ": a transform is given for frame " + std::to_string(f) + " but the image holds " +
                       std::to_string(frames) + " frames");
    }
  }
  return result;
}

std::vector<std::string>
ReadSectionList(const std::string & list)
{
  // The error_code overloads: a name the system refuses (too long, say) is an InputError,
  // not a std::filesystem::filesystem_error (a fuzzing find).
  std::error_code ec;
  if (!std::filesystem::exists(list, ec))
  {
    throw InputError("section list does not exist: " + list + (ec ? " (" + ec.message() + ")" : ""));
  }
  if (std::filesystem::is_directory(list, ec))
  {
    throw InputError("section list is a folder, not a file: " + list);
  }
  std::ifstream in(list);
  if (!in)
  {
    throw InputError("cannot read the section list " + list);
  }
  const std::filesystem::path folder = std::filesystem::path(list).parent_path();
  std::vector<std::string>    paths;
  std::string                 line;
  std::size_t                 number = 0;
  while (std::getline(in, line))
  {
    ++number;
    if (line.find('\0') != std::string::npos)
    {
      throw InputError("section list " + list + " is not a text file (line " + std::to_string(number) + ")");
    }
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '#')
    {
      continue;
    }
    const std::filesystem::path p(t);
    const std::string           path = (p.is_absolute() || folder.empty() ? p : folder / p).string();
    if (!std::filesystem::exists(path, ec))
    {
      throw InputError("section list " + list + ", line " + std::to_string(number) + ": file does not exist: " + path +
                       (ec ? " (" + ec.message() + ")" : ""));
    }
    paths.push_back(path);
  }
  if (paths.empty())
  {
    throw InputError("section list " + list + " names no file");
  }
  return paths;
}

itk::IOComponentEnum
SectionComponentType(const std::string & source)
{
  if (IsContourFile(source))
  {
    return itk::IOComponentEnum::USHORT;
  }
  const std::vector<std::string> paths =
    IsTrackedSequenceFile(source) ? std::vector<std::string>{ source } : ReadSectionList(source);
  itk::IOComponentEnum type = itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  for (const auto & path : paths)
  {
    const ImageHeader header = ReadLabelMapHeader(path, IsTrackedSequenceFile(source) ? "sequence" : "section");
    if (!IsIntegerComponent(header.ComponentType))
    {
      throw InputError("section " + path + " has " + ComponentName(header.ComponentType) +
                       " pixels; oriented sections must be integer label images");
    }
    if (type != itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE && header.ComponentType != type)
    {
      throw InputError("section " + path + " has " + ComponentName(header.ComponentType) + " pixels, the first has " +
                       ComponentName(type) + "; give every section the same pixel type");
    }
    type = header.ComponentType;
  }
  return type;
}

} // namespace dgi
