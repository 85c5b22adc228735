// The one way our command-line tools end: a result code, or one line on stderr and status 1.
#ifndef dgiCommandLine_h
#define dgiCommandLine_h

#include "dgiImageIO.h"

#include "itkMacro.h"

// Its exceptions only: SlicerExecutionModel's copy of TCLAP defines CmdLine's members in
// CmdLine.h without inline, so a program may include CmdLine.h in one file only (for the
// command line, dgiCommandLineOptions.cxx).
#include <tclap/ArgException.h>

#include <iostream>
#include <new>
#include <string>

namespace dgi
{

/** Runs a tool's body and turns every failure into one line on stderr ("name: prefix message")
 * and exit status 1: bad options (TCLAP), bad input (InputError), ITK errors, exhausted memory.
 * --help and --version end with TCLAP's own status. The body's TCLAP::CmdLine must have
 * exception handling off. */
template <typename TBody>
int
RunCommandLineTool(const std::string & name, TBody body, const std::string & prefix = "")
{
  try
  {
    return body();
  }
  catch (const TCLAP::ExitException & e)
  {
    return e.getExitStatus();
  }
  catch (const TCLAP::ArgException & e)
  {
    const std::string id = OneLine(e.argId());
    std::cerr << name << ": " << prefix << OneLine(e.error()) << (id.empty() ? std::string() : " (" + id + ")")
              << std::endl;
  }
  catch (const Interrupted & e)
  {
    std::cerr << name << ": interrupted" << std::endl;
    return 128 + e.Signal;
  }
  catch (const InputError & e)
  {
    std::cerr << name << ": " << prefix << OneLine(e.what()) << std::endl;
  }
  catch (const itk::ExceptionObject & e)
  {
    std::cerr << name << ": " << prefix << OneLine(e.GetDescription()) << std::endl;
  }
  catch (const std::bad_alloc &)
  {
    std::cerr << name << ": " << prefix << "out of memory" << std::endl;
  }
  catch (const std::exception & e)
  {
    std::cerr << name << ": " << prefix << OneLine(e.what()) << std::endl;
  }
  return 1;
}

} // namespace dgi

#endif
