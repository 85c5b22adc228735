// Small text helpers of the tools' input and output: messages on one line, file extensions,
// integer lists of options.
#ifndef dgiText_h
#define dgiText_h

#include <string>
#include <vector>

namespace dgi
{

/** One line: an exception's description with its line breaks and ITK's location prefix removed. */
std::string
OneLine(const std::string & message);

/** True if `text` ends with `suffix` (lower case), ignoring the case of `text`. */
bool
EndsWithIgnoringCase(const std::string & text, const std::string & suffix);

/** `text` in lower case (ASCII). */
std::string
Lower(std::string text);

/** Parses "1,2,5" into integers; throws InputError naming the option on anything else. */
std::vector<long long>
ParseIntegerList(const std::string & text, const std::string & option);

/** A label as a user gives it: any value of any integer label type, from -2^63 (int64) to
 * 2^64 - 1 (uint64), which no one built-in type holds. */
struct LabelValue
{
  bool               Negative = false;
  unsigned long long Magnitude = 0;

  static LabelValue
  FromSigned(long long v)
  {
    LabelValue l;
    l.Negative = v < 0;
    l.Magnitude = v < 0 ? 0ull - static_cast<unsigned long long>(v) : static_cast<unsigned long long>(v);
    return l;
  }
  static LabelValue
  FromUnsigned(unsigned long long v)
  {
    LabelValue l;
    l.Magnitude = v;
    return l;
  }
  std::string
  ToString() const
  {
    return (Negative ? "-" : "") + std::to_string(Magnitude);
  }
  bool
  operator==(const LabelValue & other) const
  {
    return Negative == other.Negative && Magnitude == other.Magnitude;
  }
};

/** Parses "1,2,18446744073709551615" into labels (-2^63 to 2^64 - 1); throws InputError naming
 * the option on anything else. */
std::vector<LabelValue>
ParseLabelList(const std::string & text, const std::string & option);

} // namespace dgi

#endif
