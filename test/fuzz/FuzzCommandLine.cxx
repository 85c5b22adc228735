// libFuzzer harness: the command line's whole argument parsing, in process: Slicer's additions
// (dgi::SlicerCommandLine: --xml, --returnparameterfile, --processinformationaddress,
// underscore spellings) and then dgi::ParseCommandLine (TCLAP with the tool's option set and
// the checks of every value; SlicerModule/dgiCommandLineOptions.cxx). The input is the argument
// list, one argument per line. Valid outcomes: options, dgi::InputError, a TCLAP::ArgException
// (TCLAP refused it) or TCLAP::ExitException (--help, --version).
#include "dgiCommandLineOptions.h"
#include "dgiImageIO.h"
#include "dgiSlicerCommandLine.h"

#include <tclap/ArgException.h> // not CmdLine.h: see IO/dgiCommandLine.h

#include <cmath>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  if (size > 2048)
  {
    return -1;
  }
  std::vector<std::string> arguments{ "DiscGuidedInterpolation" };
  {
    std::string current;
    for (std::size_t i = 0; i < size; ++i)
    {
      if (data[i] == '\n')
      {
        arguments.push_back(current);
        current.clear();
      }
      else
      {
        current += static_cast<char>(data[i]);
      }
    }
    if (!current.empty())
    {
      arguments.push_back(current);
    }
  }
  if (arguments.size() > 64)
  {
    return -1;
  }
  std::vector<char *> argv;
  for (auto & a : arguments)
  {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  // --help and --version print on stdout: keep the fuzzer's output readable.
  std::ostringstream sink;
  std::streambuf *   out = std::cout.rdbuf(sink.rdbuf());
  try
  {
    dgi::SlicerCommandLine slicer(static_cast<int>(arguments.size()), argv.data());
    if (!slicer.PrintXml())
    {
      const dgi::CommandLineOptions options = dgi::ParseCommandLine(slicer.Argc(), slicer.Argv());
      // What the parser lets through, the tool relies on.
      if (options.output.empty() || (options.sections.empty() && options.input.empty()) ||
          !(options.surfaceSpacing >= 0.0) || options.threads < 0 || options.axis < -1 || options.axis > 2)
      {
        __builtin_trap();
      }
      if (!options.sections.empty() && options.reference.empty() &&
          !(options.spacing > 0.0 && std::isfinite(options.spacing)))
      {
        __builtin_trap();
      }
    }
  }
  catch (const dgi::InputError &)
  {}
  catch (const TCLAP::ArgException &)
  {}
  catch (const TCLAP::ExitException &)
  {}
  std::cout.rdbuf(out);
  return 0;
}
