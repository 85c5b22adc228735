# How SlicerExecutionModel's SEMMacroBuildCLI compiles and links a CLI module, transcribed from
# CMake/SEMMacroBuildCLI.cmake (commit 6e167626e4178128634002ec8baf0af76df4c9ce,
# https://github.com/Slicer/SlicerExecutionModel): the CLI's sources become the library
# <name>Lib (STATIC with EXECUTABLE_ONLY, else SHARED) compiled with -Dmain=ModuleEntryPoint,
# and the executable <name> is the library wrapper (CMake/SEMCommandLineLibraryWrapper.cxx,
# transcribed beside this file) compiled with -DMODULE_STATIC (EXECUTABLE_ONLY) and linked
# against the library. Left out: GenerateCLP (the description is validated against the
# schema by SlicerModule.ValidatesAgainstTheSchema), output folders, IPO, install rules.
#
#   dgi_sem_build_cli(NAME <name> SOURCES <files> [EXECUTABLE_ONLY] [TARGET_LIBRARIES <libs>]
#                     [INCLUDE_DIRECTORIES <dirs>])
set(DGI_SEM_WRAPPER_CXX ${CMAKE_CURRENT_LIST_DIR}/SEMCommandLineLibraryWrapper.cxx)
function(dgi_sem_build_cli)
  cmake_parse_arguments(SEM "EXECUTABLE_ONLY" "NAME" "SOURCES;TARGET_LIBRARIES;INCLUDE_DIRECTORIES" ${ARGN})
  set(CLP ${SEM_NAME})
  if(NOT SEM_EXECUTABLE_ONLY)
    set(cli_library_type SHARED)
    set(cli_executable_compile_flags "")
  else()
    set(cli_library_type STATIC)
    set(cli_executable_compile_flags "-DMODULE_STATIC")
  endif()
  add_library(${CLP}Lib ${cli_library_type} ${SEM_SOURCES})
  set_target_properties(${CLP}Lib PROPERTIES COMPILE_FLAGS "-Dmain=ModuleEntryPoint")
  if(SEM_INCLUDE_DIRECTORIES)
    target_include_directories(${CLP}Lib PRIVATE ${SEM_INCLUDE_DIRECTORIES})
  endif()
  if(SEM_TARGET_LIBRARIES)
    target_link_libraries(${CLP}Lib ${SEM_TARGET_LIBRARIES})
  endif()
  add_executable(${CLP} ${DGI_SEM_WRAPPER_CXX})
  set_target_properties(${CLP} PROPERTIES COMPILE_FLAGS "${cli_executable_compile_flags}")
  target_link_libraries(${CLP} ${CLP}Lib)
endfunction()
