#include "dgiLegacyPolyData.h"

#include "dgiImageIO.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace dgi
{
namespace
{
enum class Kind
{
  Signed,
  Unsigned,
  Float,
  Bit,
  String
};

struct ValueType
{
  Kind        Of = Kind::Signed;
  std::size_t Bytes = 0; // in BINARY files; 0 for bits and strings
};

bool
FindType(const std::string & lower, ValueType & type)
{
  struct Named
  {
    const char * Name;
    Kind         Of;
    std::size_t  Bytes;
  };
  // The legacy format's type names; vtkIdType is written as a 4-byte int.
  static const Named types[] = {
    { "bit", Kind::Bit, 0 },
    { "char", Kind::Signed, 1 },
    { "signed_char", Kind::Signed, 1 },
    { "unsigned_char", Kind::Unsigned, 1 },
    { "short", Kind::Signed, 2 },
    { "unsigned_short", Kind::Unsigned, 2 },
    { "int", Kind::Signed, 4 },
    { "unsigned_int", Kind::Unsigned, 4 },
    { "long", Kind::Signed, 8 },
    { "unsigned_long", Kind::Unsigned, 8 },
    { "vtkidtype", Kind::Signed, 4 },
    { "vtktypeint8", Kind::Signed, 1 },
    { "vtktypeuint8", Kind::Unsigned, 1 },
    { "vtktypeint16", Kind::Signed, 2 },
    { "vtktypeuint16", Kind::Unsigned, 2 },
    { "vtktypeint32", Kind::Signed, 4 },
    { "vtktypeuint32", Kind::Unsigned, 4 },
    { "vtktypeint64", Kind::Signed, 8 },
    { "vtktypeuint64", Kind::Unsigned, 8 },
    { "float", Kind::Float, 4 },
    { "double", Kind::Float, 8 },
    { "string", Kind::String, 0 },
    { "utf8_string", Kind::String, 0 },
  };
  for (const auto & t : types)
  {
    if (lower == t.Name)
    {
      type.Of = t.Of;
      type.Bytes = t.Bytes;
      return true;
    }
  }
  return false;
}

std::string
Lower(std::string s)
{
  for (auto & c : s)
  {
    if (c >= 'A' && c <= 'Z')
    {
      c = static_cast<char>(c - 'A' + 'a');
    }
  }
  return s;
}

bool
IsSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/** A name as the legacy writer encodes it: "%XX" for a byte that is not printable or a space. */
std::string
DecodeName(const std::string & s)
{
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9')
      return c - '0';
    if (c >= 'a' && c <= 'f')
      return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
      return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (std::size_t k = 0; k < s.size(); ++k)
  {
    if (s[k] == '%' && k + 2 < s.size() && hex(s[k + 1]) >= 0 && hex(s[k + 2]) >= 0)
    {
      out += static_cast<char>(hex(s[k + 1]) * 16 + hex(s[k + 2]));
      k += 2;
    }
    else
    {
      out += s[k];
    }
  }
  return out;
}

class Parser
{
public:
  Parser(const std::string & text, const std::string & name)
    : m_Text(text)
    , m_Name(name)
  {}

  LegacyPolyData
  Parse()
  {
    ReadHeader();
    LegacyPolyData data;
    bool           points = false, cellData = false, pointData = false;
    bool           cells[4] = { false, false, false, false };
    for (;;)
    {
      const std::string word = Token();
      if (word.empty())
      {
        break;
      }
      const std::string key = Lower(word);
      if (key == "points")
      {
        Once(points, "POINTS");
        const std::uint64_t n = Count("the POINTS block's point count");
        const ValueType     type = Type("POINTS", false);
        const std::string   what = n <= std::numeric_limits<std::uint64_t>::max() / 3
                                     ? std::to_string(3 * n) + " numbers"
                                     : std::to_string(n) + " x 3 numbers";
        CheckFits(3, n, type, "a POINTS block", what);
        data.Points.resize(n);
        ReadValues(3 * n, type, "a POINTS block", what, [&](std::uint64_t k, double v, std::int64_t) {
          data.Points[k / 3][k % 3] = v;
        });
        SkipMetadata();
      }
      else if (key == "vertices" || key == "lines" || key == "polygons" || key == "triangle_strips")
      {
        const int which = key == "vertices" ? 0 : key == "lines" ? 1 : key == "polygons" ? 2 : 3;
        Once(cells[which], word);
        LegacyCells * block[4] = { &data.Vertices, &data.Lines, &data.Polygons, &data.Strips };
        ReadCells(key, *block[which]);
      }
      else if (key == "field")
      {
        ReadField(nullptr); // the dataset's field data: not used
      }
      else if (key == "point_data" || key == "cell_data")
      {
        const bool cell = key == "cell_data";
        Once(cell ? cellData : pointData, cell ? "CELL_DATA" : "POINT_DATA");
        const std::uint64_t n = Count("the " + Upper(key) + " block's tuple count");
        ReadAttributes(n, cell ? &data.CellData : nullptr, Upper(key));
        if (m_Pending.empty())
        {
          break;
        }
      }
      else
      {
        Fail("unknown keyword \"" + Printable(word) + "\" in the POLYDATA");
      }
    }
    return data;
  }

private:
  const std::string & m_Text;
  const std::string & m_Name;
  std::size_t         m_Pos = 0;
  bool                m_Binary = false;
  std::string         m_Pending; // the keyword that ended an attribute block

  [[noreturn]] void
  Fail(const std::string & what) const
  {
    throw InputError(m_Name + ": " + what);
  }

  static std::string
  Upper(std::string s)
  {
    for (auto & c : s)
    {
      if (c >= 'a' && c <= 'z')
      {
        c = static_cast<char>(c - 'a' + 'A');
      }
    }
    return s;
  }

  /** A word for a message: at most 40 characters, other bytes than printable ASCII as '?'. */
  static std::string
  Printable(const std::string & s)
  {
    std::string out;
    for (std::size_t k = 0; k < s.size() && k < 40; ++k)
    {
      out += (s[k] >= 32 && s[k] < 127 && s[k] != '"') ? s[k] : '?';
    }
    return s.size() > 40 ? out + "..." : out;
  }

  void
  Once(bool & seen, const std::string & block) const
  {
    if (seen)
    {
      Fail("a second " + Upper(block) + " block");
    }
    seen = true;
  }

  std::size_t
  Remaining() const
  {
    return m_Text.size() - m_Pos;
  }

  /** The rest of the current line (without '\r'), moving past its end. */
  std::string
  Line()
  {
    const std::size_t end = m_Text.find('\n', m_Pos);
    std::string       line = m_Text.substr(m_Pos, end == std::string::npos ? std::string::npos : end - m_Pos);
    m_Pos = end == std::string::npos ? m_Text.size() : end + 1;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    return line;
  }

  /** The next whitespace-separated word; empty at the end. A pending keyword comes first. */
  std::string
  Token()
  {
    if (!m_Pending.empty())
    {
      std::string t;
      t.swap(m_Pending);
      return t;
    }
    while (m_Pos < m_Text.size() && IsSpace(m_Text[m_Pos]))
    {
      ++m_Pos;
    }
    const std::size_t start = m_Pos;
    while (m_Pos < m_Text.size() && !IsSpace(m_Text[m_Pos]))
    {
      ++m_Pos;
    }
    return m_Text.substr(start, m_Pos - start);
  }

  std::string
  PeekLower()
  {
    if (!m_Pending.empty())
    {
      return Lower(m_Pending);
    }
    const std::size_t at = m_Pos;
    std::string       t = Lower(Token());
    m_Pos = at;
    return t;
  }

  void
  Expect(const std::string & keyword, const std::string & where)
  {
    const std::string t = Token();
    if (Lower(t) != keyword)
    {
      Fail(where + " expects " + Upper(keyword) +
           (t.empty() ? " but the file ends" : ", not \"" + Printable(t) + "\""));
    }
  }

  static bool
  ParseInteger(const std::string & t, std::int64_t & v)
  {
    if (t.empty() || t.size() > 40)
    {
      return false;
    }
    char * end = nullptr;
    errno = 0;
    const long long r = std::strtoll(t.c_str(), &end, 10);
    if (errno != 0 || end != t.c_str() + t.size()) // the whole word (a NUL ends it early)
    {
      return false;
    }
    v = r;
    return true;
  }

  static bool
  ParseNumber(const std::string & t, double & v)
  {
    if (t.empty() || t.size() > 400)
    {
      return false;
    }
    const char c = t[0];
    if (!(c == '+' || c == '-' || c == '.' || (c >= '0' && c <= '9')))
    {
      return false;
    }
    char * end = nullptr;
    errno = 0;
    v = std::strtod(t.c_str(), &end);
    // Neither "nan", "inf" nor an overflow: numbers as C++ streams read them.
    return end == t.c_str() + t.size() && std::isfinite(v) && t.find_first_of("xXnNiI") == std::string::npos;
  }

  /** A non-negative count (a word). */
  std::uint64_t
  Count(const std::string & what)
  {
    const std::string t = Token();
    std::int64_t      v = 0;
    if (!ParseInteger(t, v) || v < 0)
    {
      Fail(what +
           (t.empty() ? " is missing (the file ends)" : " is not a non-negative integer: \"" + Printable(t) + "\""));
    }
    return static_cast<std::uint64_t>(v);
  }

  ValueType
  Type(const std::string & block, bool integersOnly)
  {
    const std::string t = Token();
    ValueType         type;
    if (!FindType(Lower(t), type) || (integersOnly && type.Of != Kind::Signed && type.Of != Kind::Unsigned) ||
        (block == "POINTS" && (type.Of == Kind::String || type.Of == Kind::Bit)))
    {
      Fail("the " + block + " block's type " + (t.empty() ? "is missing" : "\"" + Printable(t) + "\"") + " is not " +
           (integersOnly ? "an integer type" : "a type this reader takes"));
    }
    return type;
  }

  /** Refuses `count` values of `type` (times `factor`) that the rest of the file cannot hold: at
   * least two characters a number in ASCII (a digit and a separator), Bytes each in BINARY. */
  void
  CheckFits(std::uint64_t       factor,
            std::uint64_t       count,
            const ValueType &   type,
            const std::string & block,
            const std::string & what) const
  {
    const std::uint64_t left = Remaining();
    if (count > left / factor)
    {
      Short(block, what, true);
    }
    const std::uint64_t values = factor * count;
    // A string is a line, at least its end of line.
    const bool fits = type.Of == Kind::String ? values <= left + 1
                      : m_Binary ? (type.Of == Kind::Bit ? values / 8 <= left : values <= left / type.Bytes)
                                 : values <= left / 2 + 1;
    if (!fits)
    {
      Short(block, what, true);
    }
  }

  [[noreturn]] void
  Short(const std::string & block, const std::string & what, bool early) const
  {
    if (m_Binary)
    {
      Fail(block + " is shorter than its " + what);
    }
    Fail(block + " holds fewer than its " + what +
         (early ? " (the file ends first)"
                : ", or one that is not " +
                    std::string(what.find("integer") != std::string::npos ? "an integer" : "a number")));
  }

  /** Reads `count` values of `type` (CheckFits first), calling sink(index, value, integer value);
   * in BINARY the values start after the current line. */
  template <typename Sink>
  void
  ReadValues(std::uint64_t       count,
             const ValueType &   type,
             const std::string & block,
             const std::string & what,
             Sink &&             sink)
  {
    if (type.Of == Kind::String)
    {
      SkipStrings(count, block, what);
    }
    else if (m_Binary)
    {
      ReadBinaryValues(count, type, block, what, sink);
    }
    else
    {
      ReadTextValues(count, type, block, what, sink);
    }
  }

  /** Strings (ASCII only): one a line after the header line; their values are not kept. */
  void
  SkipStrings(std::uint64_t count, const std::string & block, const std::string & what)
  {
    if (m_Binary)
    {
      Fail(block + " holds strings, which this reader does not take in BINARY files");
    }
    Line(); // the rest of the header line; then one string a line
    for (std::uint64_t k = 0; k < count; ++k)
    {
      if (m_Pos >= m_Text.size())
      {
        Short(block, what, false);
      }
      Line();
    }
  }

  /** BINARY values after the current line: big-endian, bits packed from the high bit. */
  template <typename Sink>
  void
  ReadBinaryValues(std::uint64_t       count,
                   const ValueType &   type,
                   const std::string & block,
                   const std::string & what,
                   Sink &&             sink)
  {
    Line();
    const auto *        bytes = reinterpret_cast<const unsigned char *>(m_Text.data());
    const std::uint64_t needed = type.Of == Kind::Bit ? (count + 7) / 8 : count * type.Bytes;
    if (needed > Remaining())
    {
      Short(block, what, false);
    }
    for (std::uint64_t k = 0; k < count; ++k)
    {
      if (type.Of == Kind::Bit)
      {
        const int bit = (bytes[m_Pos + k / 8] >> (7 - k % 8)) & 1;
        sink(k, static_cast<double>(bit), static_cast<std::int64_t>(bit));
        continue;
      }
      std::uint64_t raw = 0; // big-endian
      for (std::size_t b = 0; b < type.Bytes; ++b)
      {
        raw = (raw << 8) | bytes[m_Pos + k * type.Bytes + b];
      }
      if (type.Of == Kind::Float)
      {
        sink(k, BinaryFloat(raw, type.Bytes), 0);
      }
      else if (type.Of == Kind::Unsigned)
      {
        sink(k,
             static_cast<double>(raw),
             raw > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
               ? std::numeric_limits<std::int64_t>::max()
               : static_cast<std::int64_t>(raw));
      }
      else
      {
        const unsigned     shift = static_cast<unsigned>(64 - 8 * type.Bytes);
        const std::int64_t v = static_cast<std::int64_t>(raw << shift) >> shift; // sign-extended
        sink(k, static_cast<double>(v), v);
      }
    }
    m_Pos += static_cast<std::size_t>(needed);
  }

  /** The float or double whose bits are `raw` (its low 4 bytes for a float). */
  static double
  BinaryFloat(std::uint64_t raw, std::size_t bytes)
  {
    double v = 0.0;
    if (bytes == 4)
    {
      const auto r32 = static_cast<std::uint32_t>(raw);
      float      f = 0.0f;
      std::memcpy(&f, &r32, sizeof f);
      v = f;
    }
    else
    {
      std::memcpy(&v, &raw, sizeof v);
    }
    return v;
  }

  /** ASCII values, one a token: numbers, or integers in the type's range (bits 0 or 1). */
  template <typename Sink>
  void
  ReadTextValues(std::uint64_t       count,
                 const ValueType &   type,
                 const std::string & block,
                 const std::string & what,
                 Sink &&             sink)
  {
    for (std::uint64_t k = 0; k < count; ++k)
    {
      const std::string t = Token();
      if (type.Of == Kind::Float)
      {
        double v = 0.0;
        if (!ParseNumber(t, v))
        {
          Short(block, what, false);
        }
        sink(k, v, 0);
      }
      else
      {
        std::int64_t v = 0;
        if (!ParseInteger(t, v) || (type.Of == Kind::Unsigned && v < 0) || (type.Of == Kind::Bit && v != 0 && v != 1))
        {
          Short(block, what, false);
        }
        sink(k, static_cast<double>(v), v);
      }
    }
  }

  /** A METADATA block after an array (VTK 9 writes one for arrays with component names or
   * information): its lines up to an empty one. */
  void
  SkipMetadata()
  {
    if (!m_Pending.empty() || PeekLower() != "metadata")
    {
      return;
    }
    Token();
    Line();
    while (m_Pos < m_Text.size() && !Line().empty())
    {}
  }

  void
  ReadHeader()
  {
    const std::string version = Line();
    const char *      magic = "# vtk DataFile Version";
    if (Lower(version).compare(0, std::strlen(magic), Lower(magic)) != 0)
    {
      Fail("not a legacy VTK file (its first line is not \"# vtk DataFile Version n.m\"): it holds no polylines");
    }
    Line(); // the title
    const std::string format = Lower(Token());
    if (format != "ascii" && format != "binary")
    {
      Fail("the third line must be ASCII or BINARY, not \"" + Printable(format) + "\"");
    }
    m_Binary = format == "binary";
    Expect("dataset", "the header");
    const std::string kind = Token();
    if (Lower(kind) != "polydata")
    {
      Fail("its dataset is " + (kind.empty() ? std::string("missing") : "\"" + Printable(kind) + "\"") +
           ", not POLYDATA: it holds no polylines");
    }
  }

  void
  ReadCells(const std::string & key, LegacyCells & cells)
  {
    const std::string   block = "the " + key + " block";
    const std::uint64_t a = Count(block + "'s cell count");
    const std::uint64_t b = Count(block + "'s size");
    if (PeekLower() == "offsets")
    {
      // The layout of version 5.1: a offsets (cells + 1) and b point ids.
      Token();
      const ValueType offsetType = Type(Upper(key) + " OFFSETS", true);
      CheckFits(1, a, offsetType, block + "'s OFFSETS", std::to_string(a) + " integers");
      cells.Offsets.resize(a);
      ReadValues(a,
                 offsetType,
                 block + "'s OFFSETS",
                 std::to_string(a) + " integers",
                 [&](std::uint64_t k, double, std::int64_t v) { cells.Offsets[k] = v; });
      SkipMetadata();
      Expect("connectivity", block);
      const ValueType idType = Type(Upper(key) + " CONNECTIVITY", true);
      CheckFits(1, b, idType, block + "'s CONNECTIVITY", std::to_string(b) + " integers");
      cells.Connectivity.resize(b);
      ReadValues(b,
                 idType,
                 block + "'s CONNECTIVITY",
                 std::to_string(b) + " integers",
                 [&](std::uint64_t k, double, std::int64_t v) { cells.Connectivity[k] = v; });
      SkipMetadata();
      if (a == 0 && b != 0)
      {
        Fail(block + " has point ids but no offsets");
      }
      for (std::uint64_t k = 0; k < a; ++k)
      {
        const std::int64_t previous = k == 0 ? 0 : cells.Offsets[k - 1];
        if (cells.Offsets[k] < previous || (k == 0 && cells.Offsets[k] != 0))
        {
          Fail(block + "'s offsets must start at 0 and not decrease (offset " + std::to_string(k) + " is " +
               std::to_string(cells.Offsets[k]) + ")");
        }
      }
      if (a > 0 && static_cast<std::uint64_t>(cells.Offsets.back()) != b)
      {
        Fail(block + "'s last offset is " + std::to_string(cells.Offsets.back()) + ", not its " + std::to_string(b) +
             " point ids");
      }
      return;
    }
    // The layout before 5.0: a cells in b integers, each cell its point count and its ids.
    const std::string what = "size of " + std::to_string(b) + " integers";
    const ValueType   int32{ Kind::Signed, 4 };
    CheckFits(1, b, int32, block, what);
    if (a > b)
    {
      Fail(block + " declares " + std::to_string(a) + " cells in " + std::to_string(b) + " integers");
    }
    cells.Offsets.reserve(a + 1);
    cells.Offsets.push_back(0);
    cells.Connectivity.reserve(b >= a ? b - a : 0);
    std::uint64_t next = 0; // the index of the next cell's point count
    ReadValues(b, int32, block, what, [&](std::uint64_t k, double, std::int64_t v) {
      if (k == next)
      {
        if (v < 0 || static_cast<std::uint64_t>(v) > b - k - 1)
        {
          Fail(block + ": cell " + std::to_string(cells.Offsets.size() - 1) + " has more points than the block holds");
        }
        next = k + 1 + static_cast<std::uint64_t>(v);
        if (k > 0)
        {
          cells.Offsets.push_back(static_cast<std::int64_t>(cells.Connectivity.size()));
        }
        if (cells.Offsets.size() > a)
        {
          Fail(block + " declares " + std::to_string(a) + " cells but holds more");
        }
      }
      else
      {
        cells.Connectivity.push_back(v);
      }
    });
    if (b > 0)
    {
      cells.Offsets.push_back(static_cast<std::int64_t>(cells.Connectivity.size()));
    }
    if (cells.Count() != a)
    {
      Fail(block + " declares " + std::to_string(a) + " cells but holds " + std::to_string(cells.Count()));
    }
  }

  /** Stores an array as VTK's field data does: replacing an earlier one of the same name. */
  static void
  Add(std::vector<LegacyArray> & arrays, LegacyArray && array)
  {
    for (auto & a : arrays)
    {
      if (!a.Name.empty() && a.Name == array.Name)
      {
        a = std::move(array);
        return;
      }
    }
    arrays.push_back(std::move(array));
  }

  /** Reads tuples x components values into an array (component 0 kept) and adds it to `store`. */
  void
  ReadArray(const std::string &        name,
            std::uint64_t              tuples,
            std::uint64_t              components,
            const ValueType &          type,
            const std::string &        block,
            std::vector<LegacyArray> * store,
            bool                       colours = false)
  {
    if (components == 0)
    {
      Fail(block + " has no components");
    }
    const std::string what = std::to_string(tuples) + " x " + std::to_string(components) +
                             (type.Of == Kind::Float || type.Of == Kind::String ? " values" : " integers");
    CheckFits(components, tuples, type, block, what);
    LegacyArray array;
    array.Name = DecodeName(name);
    array.Components = static_cast<std::size_t>(components);
    array.Numeric = type.Of != Kind::String;
    if (store && array.Numeric)
    {
      array.Values.resize(tuples);
    }
    ReadValues(tuples * components, type, block, what, [&](std::uint64_t k, double v, std::int64_t) {
      if (store && k % components == 0)
      {
        // COLOR_SCALARS: ASCII values are 0..1, kept as VTK does, bytes.
        array.Values[k / components] =
          colours && !m_Binary ? std::floor(std::min(std::max(v, 0.0), 1.0) * 255.0 + 0.5) : v;
      }
    });
    SkipMetadata();
    if (store)
    {
      Add(*store, std::move(array));
    }
  }

  void
  ReadField(std::vector<LegacyArray> * store)
  {
    Token(); // its name
    const std::uint64_t arrays = Count("the FIELD block's array count");
    for (std::uint64_t k = 0; k < arrays; ++k)
    {
      const std::string name = Token();
      if (name.empty())
      {
        Fail("the FIELD block declares " + std::to_string(arrays) + " arrays but the file ends after " +
             std::to_string(k));
      }
      if (Lower(name) == "null_array")
      {
        continue;
      }
      const std::string   block = "a FIELD block's array " + std::to_string(k) + " (\"" + Printable(name) + "\")";
      const std::uint64_t components = Count(block + "'s component count");
      const std::uint64_t tuples = Count(block + "'s tuple count");
      const ValueType     type = Type("FIELD", false);
      ReadArray(name, tuples, components, type, block, store);
    }
  }

  /** The attributes of POINT_DATA or CELL_DATA (n tuples) up to the next POINT_DATA or
   * CELL_DATA (left pending) or the end. */
  void
  ReadAttributes(std::uint64_t n, std::vector<LegacyArray> * store, const std::string & section)
  {
    // Which attribute kinds have been read: VTK's reader keeps the first of each.
    bool seen[8] = { false, false, false, false, false, false, false, false };
    auto first = [&](int kind) {
      const bool keep = !seen[kind];
      seen[kind] = true;
      return keep ? store : nullptr;
    };
    for (;;)
    {
      const std::string word = Token();
      const std::string key = Lower(word);
      if (word.empty())
      {
        return;
      }
      if (key == "point_data" || key == "cell_data")
      {
        m_Pending = word;
        return;
      }
      const std::string block = "a " + Upper(key) + " block of the " + section;
      if (key == "scalars")
      {
        ReadScalars(n, block, [&]() { return first(0); });
      }
      else if (key == "color_scalars")
      {
        const std::string   name = Token();
        const std::uint64_t components = Count(block + "'s value count");
        ReadArray(name, n, components, ColourType(), block, first(0), true);
      }
      else if (key == "lookup_table")
      {
        Token();
        const std::uint64_t size = Count(block + "'s size");
        ReadArray("", size, 4, ColourType(), block, nullptr);
      }
      else if (AttributeKind(key) > 0)
      {
        const std::string   name = Token();
        const ValueType     type = Type(Upper(key), false);
        const std::uint64_t components = key == "vectors" || key == "normals" ? 3
                                         : key == "tensors"                   ? 9
                                         : key == "tensors6"                  ? 6
                                                                              : 1;
        ReadArray(name, n, components, type, block, first(AttributeKind(key)));
      }
      else if (key == "texture_coordinates")
      {
        const std::string   name = Token();
        const std::uint64_t dimension = Count(block + "'s dimension");
        if (dimension < 1 || dimension > 3)
        {
          Fail(block + "'s dimension " + std::to_string(dimension) + " is not 1 to 3");
        }
        const ValueType type = Type("TEXTURE_COORDINATES", false);
        ReadArray(name, n, dimension, type, block, first(4));
      }
      else if (key == "field")
      {
        ReadField(store);
      }
      else
      {
        Fail("unknown keyword \"" + Printable(word) + "\" in the " + section);
      }
    }
  }

  /** The type of COLOR_SCALARS and LOOKUP_TABLE values: bytes in BINARY, numbers 0..1 in ASCII. */
  ValueType
  ColourType() const
  {
    return m_Binary ? ValueType{ Kind::Unsigned, 1 } : ValueType{ Kind::Float, 8 };
  }

  /** The attribute kind (VTK's index, for keeping the first of each) of the keywords that are a
   * name, a type and then the values; 0 for other keywords. */
  static int
  AttributeKind(const std::string & key)
  {
    return key == "vectors"                        ? 1
           : key == "normals"                      ? 2
           : key == "tensors" || key == "tensors6" ? 3
           : key == "global_ids"                   ? 5
           : key == "pedigree_ids"                 ? 6
           : key == "edge_flags"                   ? 7
                                                   : 0;
  }

  /** SCALARS name type [components], then LOOKUP_TABLE name, then the values; target() says
   * where to keep them once the header line is read. */
  template <typename Target>
  void
  ReadScalars(std::uint64_t n, const std::string & block, Target && target)
  {
    const std::string line = Line();
    std::size_t       at = 0;
    auto              word_ = [&]() {
      while (at < line.size() && IsSpace(line[at]))
        ++at;
      const std::size_t s = at;
      while (at < line.size() && !IsSpace(line[at]))
        ++at;
      return line.substr(s, at - s);
    };
    const std::string name = word_(), typeName = word_(), componentsWord = word_();
    ValueType         type;
    if (name.empty() || !FindType(Lower(typeName), type))
    {
      Fail(block + " needs a name and a type this reader takes");
    }
    std::int64_t components = 1;
    if (!componentsWord.empty() && (!ParseInteger(componentsWord, components) || components < 1 || components > 4))
    {
      Fail(block + " has a component count that is not 1 to 4: \"" + Printable(componentsWord) + "\"");
    }
    Expect("lookup_table", block);
    if (Token().empty())
    {
      Fail(block + "'s LOOKUP_TABLE has no name");
    }
    ReadArray(name, n, static_cast<std::uint64_t>(components), type, block, target());
  }
};
} // namespace

LegacyPolyData
ParseLegacyPolyData(const std::string & text, const std::string & name)
{
  return Parser(text, name).Parse();
}

LegacyPolyData
ReadLegacyPolyData(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError("cannot open contour file " + path);
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
  {
    throw InputError("cannot read contour file " + path);
  }
  return ParseLegacyPolyData(text, path);
}

} // namespace dgi
