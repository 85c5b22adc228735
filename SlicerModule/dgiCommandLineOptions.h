// The DiscGuidedInterpolation command line's options: parsed (TCLAP) and checked, before any
// file is read. main() in DiscGuidedInterpolation.cxx runs them; the fuzz harness
// test/fuzz/FuzzCommandLine.cxx parses arbitrary argument lists with the same code.
#ifndef dgiCommandLineOptions_h
#define dgiCommandLineOptions_h

#include "dgiText.h"

#include <string>
#include <vector>

namespace dgi
{

/** What the command line asks for. */
struct CommandLineOptions
{
  std::string             input;
  std::string             output;
  std::string             method;
  std::string             labelSlices = "auto";
  int                     axis = -1;
  std::vector<LabelValue> labels; // -2^63 .. 2^64 - 1
  // --labels with names (of structures or segments): every item as given, numbers included,
  // resolved against the input's names; labelsError is the refusal where the input has none.
  std::vector<std::string> labelNames;
  std::string              labelsError;
  bool                     skipInvalidContours = false; // structure sets: leave defective contours out
  std::string              rtstructOut;                 // structure sets: the interpolated structures as one
  double                   contourSpacing = 0.0;        // and their planes' spacing in mm (0: the grid's)
  std::vector<long long>   slices;
  int                      threads = 0;
  std::string              debugDir;
  std::string              surface;
  double                   surfaceSpacing = 0.0;
  bool                     plainSurface = false;
  bool                     surfacePerLabel = false; // one model file per label instead of one for all
  std::string              report;
  bool                     progress = false;
  std::string              sections;        // oriented sections: a list or a tracked sequence
  std::string              reference;       // their output grid: an image's geometry
  double                   spacing = 0.0;   // or the sections' bounding box at this spacing
  unsigned long long       memoryLimit = 0; // bytes (--memory-limit; default 80% of physical memory)
  unsigned long long       baseMemory = 0;  // resident memory of the tool before reading anything
  mutable double           heldBytes = 0.0; // images the tool holds besides the filter's input
};

/** Parses and checks the tool's arguments (argv[0] first; Slicer's additions already taken off
 * by SlicerCommandLine). Throws InputError on an unknown option, a bad value or a missing or
 * extra file argument, TCLAP::ArgException on what TCLAP refuses, and TCLAP::ExitException after
 * printing --help or --version on stdout. Reads no file. */
CommandLineOptions
ParseCommandLine(int argc, char * argv[]);

} // namespace dgi

#endif
