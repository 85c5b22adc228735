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

} // namespace dgi

#endif
