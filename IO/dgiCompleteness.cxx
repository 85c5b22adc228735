#include "dgiCompleteness.h"

#include "dgiInputError.h"
#include "dgiText.h"

#include "itk_zlib.h" // zlib as ITK is built with it (the system's or its own)

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace dgi
{
namespace
{
/** What a compressed stream gave: its inflated bytes, and whether it reached its end marker
 * with a good checksum (zlib's Z_STREAM_END, which a gzip member reaches only after checking its
 * CRC-32 and length). */
struct Inflated
{
  double      Bytes = 0.0;
  bool        Complete = false;
  std::string Problem; // zlib's message where the data are corrupt
  std::string Start;   // the first inflated bytes (up to 544: a NIfTI-2 header)
};

/** Inflates the file from byte `offset`: a zlib or gzip stream (told by its header), and the gzip
 * members that follow one another (as gzread reads them); the data after the last are ignored. */
Inflated
InflateFile(const std::string & path, std::uint64_t offset)
{
  Inflated      result;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  if (!in)
  {
    result.Problem = "cannot read its data";
    return result;
  }
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) // 15 + 32: zlib or gzip header, detected
  {
    result.Problem = "cannot start zlib";
    return result;
  }
  std::vector<unsigned char> input(1u << 18), output(1u << 18);
  bool                       member = false; // inside a stream
  int                        status = Z_OK;
  while (true)
  {
    if (z.avail_in == 0)
    {
      in.read(reinterpret_cast<char *>(input.data()), static_cast<std::streamsize>(input.size()));
      z.avail_in = static_cast<uInt>(in.gcount());
      z.next_in = input.data();
      if (z.avail_in == 0)
      {
        break; // the file ends
      }
    }
    if (!member && result.Complete)
    {
      // After a complete stream: another gzip member, or trailing data that nobody reads.
      if (z.next_in[0] != 0x1f)
      {
        break;
      }
      inflateReset(&z);
      result.Complete = false;
    }
    member = true;
    z.next_out = output.data();
    z.avail_out = static_cast<uInt>(output.size());
    status = inflate(&z, Z_NO_FLUSH);
    const std::size_t produced = output.size() - z.avail_out;
    result.Start.append(reinterpret_cast<const char *>(output.data()),
                        std::min<std::size_t>(produced, 544 - std::min<std::size_t>(544, result.Start.size())));
    result.Bytes += static_cast<double>(produced);
    if (status == Z_STREAM_END)
    {
      result.Complete = true;
      member = false;
    }
    else if (status != Z_OK && status != Z_BUF_ERROR)
    {
      result.Problem = z.msg ? z.msg : "corrupt compressed data";
      break;
    }
  }
  inflateEnd(&z);
  return result;
}

std::string
Trim(const std::string & s)
{
  const auto a = s.find_first_not_of(" \t\r\n");
  const auto b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/** Where a file's pixel data are, as its header tells. */
struct DataLocation
{
  std::string   File;       // empty: not checkable (a list, a pattern, an encoding left to ITK)
  std::uint64_t Offset = 0; // where the data start in File
  bool          Compressed = false;
};

/** The header's "key<sep>value" lines, up to the end of the header: NRRD's first blank line,
 * MetaImage's ElementDataFile line; `end` is where the data start in the file. */
std::vector<std::pair<std::string, std::string>>
HeaderFields(const std::string & path, char separator, std::uint64_t & end, bool nrrd)
{
  std::vector<std::pair<std::string, std::string>> fields;
  std::ifstream                                    in(path, std::ios::binary);
  std::string                                      line;
  std::uint64_t                                    read = 0;
  while (read < (16u << 20) && std::getline(in, line))
  {
    read += line.size() + 1;
    const std::string t = Trim(line);
    if (nrrd && t.empty())
    {
      break;
    }
    const auto sep = line.find(separator);
    if (sep != std::string::npos && !(nrrd && sep + 1 < line.size() && line[sep + 1] == '='))
    {
      fields.emplace_back(Lower(Trim(line.substr(0, sep))), Trim(line.substr(sep + 1)));
      if (!nrrd && fields.back().first == "elementdatafile")
      {
        break;
      }
    }
  }
  end = read;
  return fields;
}

/** A data file named in a header: relative to the header's folder. */
std::string
DataFile(const std::string & header, const std::string & name)
{
  const fs::path p(name);
  return (p.is_absolute() ? p : fs::path(header).parent_path() / p).string();
}

DataLocation
NrrdData(const std::string & path)
{
  DataLocation  where;
  std::uint64_t end = 0;
  std::string   encoding = "raw", file;
  bool          skips = false;
  for (const auto & f : HeaderFields(path, ':', end, true))
  {
    if (f.first == "encoding")
    {
      encoding = Lower(f.second);
    }
    else if (f.first == "data file" || f.first == "datafile")
    {
      file = f.second;
    }
    else if ((f.first == "byte skip" || f.first == "byteskip" || f.first == "line skip" || f.first == "lineskip") &&
             f.second != "0")
    {
      skips = true; // data not at the start: left to ITK (teem checks these reads)
    }
  }
  const bool gzip = encoding == "gzip" || encoding == "gz";
  if (skips || !(encoding == "raw" || gzip) ||
      (!file.empty() && (file.find(' ') != std::string::npos || file.find('%') != std::string::npos ||
                         Lower(file).rfind("list", 0) == 0)))
  {
    return where;
  }
  where.Compressed = gzip;
  if (file.empty())
  {
    where.File = path;
    where.Offset = end;
  }
  else
  {
    where.File = DataFile(path, file);
  }
  return where;
}

DataLocation
MetaImageData(const std::string & path)
{
  DataLocation  where;
  std::uint64_t end = 0;
  std::string   file;
  for (const auto & f : HeaderFields(path, '=', end, false))
  {
    if (f.first == "compresseddata")
    {
      where.Compressed = Lower(f.second) == "true";
    }
    else if (f.first == "elementdatafile")
    {
      file = f.second;
    }
  }
  if (file.empty() || file == "LIST" || file.find('%') != std::string::npos || file.find(' ') != std::string::npos)
  {
    return where;
  }
  if (file == "LOCAL")
  {
    where.File = path;
    where.Offset = end;
  }
  else
  {
    where.File = DataFile(path, file);
  }
  return where;
}

/** Where a NIfTI file's voxels start (vox_offset), from its first bytes: NIfTI-1 (sizeof_hdr
 * 348, a float at byte 108) or NIfTI-2 (540, an int64 at byte 168), either byte order; at least
 * the header's size. -1 if the bytes are not a NIfTI header (ITK's reader refuses it then). */
double
NiftiVoxelOffset(const std::string & start)
{
  auto read = [&start](std::size_t at, std::size_t size, bool swap, void * value) {
    if (start.size() < at + size)
    {
      return false;
    }
    std::string bytes = start.substr(at, size);
    if (swap)
    {
      std::reverse(bytes.begin(), bytes.end());
    }
    std::memcpy(value, bytes.data(), size);
    return true;
  };
  for (const bool swap : { false, true })
  {
    std::int32_t header = 0;
    if (!read(0, 4, swap, &header))
    {
      return -1.0;
    }
    if (header == 348)
    {
      float offset = 0.0f;
      return read(108, 4, swap, &offset) && std::isfinite(offset) ? std::max(348.0, static_cast<double>(offset)) : -1.0;
    }
    if (header == 540)
    {
      std::int64_t offset = 0;
      return read(168, 8, swap, &offset) ? std::max(540.0, static_cast<double>(offset)) : -1.0;
    }
  }
  return -1.0;
}

/** The first bytes of a file (up to 544). */
std::string
FileStart(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  std::string   start(544, '\0');
  in.read(&start[0], static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return start;
}

[[noreturn]] void
Truncated(const std::string & role, const std::string & path, const std::string & what)
{
  throw InputError(role + " " + path + " is truncated or corrupt: " + what +
                   " (a partial copy? read it again from its source)");
}
} // namespace

void
CheckPixelDataComplete(const std::string & path, double bytes, const std::string & role)
{
  DataLocation where;
  const bool   gzipNifti = EndsWithIgnoringCase(path, ".nii.gz");
  const bool   nifti = EndsWithIgnoringCase(path, ".nii") || gzipNifti;
  if (nifti)
  {
    where.File = path; // header and voxels in one stream: the voxels start at vox_offset
    where.Compressed = gzipNifti;
  }
  else if (EndsWithIgnoringCase(path, ".nrrd") || EndsWithIgnoringCase(path, ".nhdr"))
  {
    where = NrrdData(path);
  }
  else if (EndsWithIgnoringCase(path, ".mha") || EndsWithIgnoringCase(path, ".mhd"))
  {
    where = MetaImageData(path);
  }
  if (where.File.empty())
  {
    return;
  }
  std::error_code ec;
  if (!fs::is_regular_file(where.File, ec))
  {
    return; // a missing data file: ITK's reader names it
  }
  const double       size = static_cast<double>(fs::file_size(where.File, ec));
  std::ostringstream m;
  m.precision(15);
  double needed = bytes;
  if (!where.Compressed)
  {
    if (nifti)
    {
      const double offset = NiftiVoxelOffset(FileStart(path));
      if (offset < 0.0)
      {
        return;
      }
      needed += offset;
    }
    const double available = size - static_cast<double>(where.Offset);
    if (!ec && available < needed)
    {
      m << std::max(available, 0.0) << " bytes of pixel data where its header announces " << needed;
      Truncated(role, path, m.str());
    }
    return;
  }
  const Inflated data = InflateFile(where.File, where.Offset);
  if (!data.Problem.empty())
  {
    Truncated(role, path, "its compressed data are corrupt (" + data.Problem + ")");
  }
  const double offset = nifti ? NiftiVoxelOffset(data.Start) : 0.0;
  needed += std::max(offset, 0.0);
  if (!data.Complete)
  {
    m << "its compressed data end before the end of their stream (" << data.Bytes << " bytes inflated of " << needed
      << ")";
    Truncated(role, path, m.str());
  }
  if (offset >= 0.0 && data.Bytes < needed)
  {
    m << "its compressed data hold " << data.Bytes << " bytes where its header announces " << needed;
    Truncated(role, path, m.str());
  }
}

} // namespace dgi
