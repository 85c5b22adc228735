// Transcribed from SlicerExecutionModel, CMake/SEMCommandLineLibraryWrapper.cxx (commit
// 6e167626e4178128634002ec8baf0af76df4c9ce, https://github.com/Slicer/SlicerExecutionModel,
// Apache 2.0, Copyright (c) Insight Software Consortium): the executable SEMMacroBuildCLI links
// against a CLI's library, whose main was renamed ModuleEntryPoint. Only the comments are ours.

#if defined(_WIN32) && !defined(MODULE_STATIC)
#  define MODULE_IMPORT __declspec(dllimport)
#else
#  define MODULE_IMPORT
#endif

extern "C" MODULE_IMPORT int
ModuleEntryPoint(int, char *[]);

int
main(int argc, char ** argv)
{
  return ModuleEntryPoint(argc, argv);
}
