// The two ways a tool's run ends early: bad input (one line, status 1) and a signal.
#ifndef dgiInputError_h
#define dgiInputError_h

#include <stdexcept>

namespace dgi
{

/** A problem with the user's input or options: the tools print its message on one line and
 * exit with status 1. */
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** The run was interrupted by a signal (SIGINT, SIGTERM): the tools print "interrupted" and
 * exit with status 128 + the signal's number, leaving no output. */
class Interrupted : public std::runtime_error
{
public:
  explicit Interrupted(int signal)
    : std::runtime_error("interrupted")
    , Signal(signal)
  {}
  int Signal;
};

} // namespace dgi

#endif
