# The code a Slicer extension compiles (ITKModule, IO, SlicerModule) builds on Windows and macOS
# too, where Slicer's build machines build extensions: POSIX-only headers appear only inside a
# preprocessor guard (clang-format writes a guarded include as "#  include", an unguarded one
# as "#include"), and GNU-only link options only inside a CMake condition naming the platform.
#   cmake -DSOURCE=<repository> -P CheckPortability.cmake
set(posix "unistd\\.h|sys/[a-z]+\\.h|fcntl\\.h|pthread\\.h|dlfcn\\.h|signal\\.h|mach/[a-z_]+\\.h")
file(GLOB_RECURSE files ${SOURCE}/ITKModule/*.h ${SOURCE}/ITKModule/*.hxx ${SOURCE}/ITKModule/*.cxx
     ${SOURCE}/IO/*.h ${SOURCE}/IO/*.cxx ${SOURCE}/SlicerModule/*.h ${SOURCE}/SlicerModule/*.cxx)
list(FILTER files EXCLUDE REGEX "/test/")
set(bad "")
foreach(f ${files})
  file(STRINGS "${f}" lines REGEX "^#include <(${posix})>")
  foreach(line ${lines})
    string(APPEND bad "${f}: ${line}\n")
  endforeach()
endforeach()
# SlicerExecutionModel's copy of TCLAP, the one a Slicer extension (and a standalone SEM build)
# compiles with, defines CmdLine's members in tclap/CmdLine.h without inline (SEM 6e167626,
# tclap/include/tclap/CmdLine.h: "void CmdLine::add( Arg& a )"): two files of the command line
# that include it do not link. Only dgiCommandLineOptions.cxx may.
foreach(f ${files})
  file(STRINGS "${f}" lines REGEX "^#[ ]*include <tclap/CmdLine\\.h>")
  if(lines AND NOT f MATCHES "/SlicerModule/dgiCommandLineOptions\\.cxx$")
    string(APPEND bad "${f}: includes <tclap/CmdLine.h> (only SlicerModule/dgiCommandLineOptions.cxx may)\n")
  endif()
endforeach()
file(GLOB_RECURSE lists ${SOURCE}/CMakeLists.txt ${SOURCE}/*/CMakeLists.txt)
foreach(f ${lists})
  file(READ "${f}" text)
  if(text MATCHES "LINKER:--as-needed" AND NOT text MATCHES "NOT APPLE AND NOT WIN32\\)\n[ ]*target_link_options\\([^\n]*LINKER:--as-needed")
    string(APPEND bad "${f}: LINKER:--as-needed without a platform guard\n")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "not portable to Slicer's Windows and macOS build machines:\n${bad}")
endif()
# Negative control: the pattern finds an unguarded include.
string(REGEX MATCH "^#include <(${posix})>" hit "#include <unistd.h>")
if(NOT hit)
  message(FATAL_ERROR "negative control: the check does not see an unguarded <unistd.h>")
endif()
message(STATUS "POSIX headers and GNU link options are guarded in the extension's code, and one file includes tclap/CmdLine.h")
