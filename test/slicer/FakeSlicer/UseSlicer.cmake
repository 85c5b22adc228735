# Fake UseSlicer.cmake (see SlicerConfig.cmake). Slicer's UseSlicer.cmake.in gives every
# extension metadata its default where it is not defined (all are optional, see
# Extensions/CMake/SlicerExtensionDescriptionSpec.cmake, Slicer 583e9b3): nothing is required
# here. The project's own promise, checked here, is to describe itself before using Slicer:
# category, contributors, description and dependencies.
foreach(v EXTENSION_CATEGORY EXTENSION_CONTRIBUTORS EXTENSION_DESCRIPTION EXTENSION_DEPENDS)
  if("${${v}}" STREQUAL "")
    message(FATAL_ERROR "FakeSlicer: ${v} is not set before include(\${Slicer_USE_FILE})")
  endif()
endforeach()
set_property(GLOBAL PROPERTY FAKE_SLICER_RECORD "set(RECORD_USE_FILE ON)\n")

# The CLI modules' folders, as UseSlicer.cmake.in sets the build tree's (Slicer 583e9b3,
# "Set SlicerExecutionModel_DEFAULT_CLI_*_OUTPUT_DIRECTORY variables") and as Slicer's build
# of SlicerExecutionModel bakes the install destination into its config
# (SuperBuild/External_SlicerExecutionModel.cmake: -DSlicerExecutionModel_DEFAULT_CLI_INSTALL_
# RUNTIME_DESTINATION=${Slicer_INSTALL_CLIMODULES_BIN_DIR}; SlicerExecutionModelConfig.cmake.in).
set(SlicerExecutionModel_DEFAULT_CLI_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${Slicer_CLIMODULES_BIN_DIR}")
set(SlicerExecutionModel_DEFAULT_CLI_INSTALL_RUNTIME_DESTINATION "${Slicer_INSTALL_CLIMODULES_BIN_DIR}")

function(fake_slicer_record text)
  set_property(GLOBAL APPEND_STRING PROPERTY FAKE_SLICER_RECORD "${text}\n")
endfunction()

# SEMMacroBuildCLI: NAME.cxx in the current source folder, the XML (CLI_XML_FILE or NAME.xml),
# a library of the sources with main renamed ModuleEntryPoint and the wrapper executable calling
# it, as SlicerExecutionModel builds them (test/slicer/sem/SEMBuildCLI.cmake).
macro(SEMMacroBuildCLI)
  cmake_parse_arguments(FAKE_SEM "EXECUTABLE_ONLY;NO_INSTALL;VERBOSE"
    "NAME;LOGO_HEADER;FOLDER;CLI_XML_FILE;RUNTIME_OUTPUT_DIRECTORY;LIBRARY_OUTPUT_DIRECTORY;ARCHIVE_OUTPUT_DIRECTORY"
    "ADDITIONAL_SRCS;TARGET_LIBRARIES;LINK_DIRECTORIES;INCLUDE_DIRECTORIES" ${ARGN})
  if(FAKE_SEM_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "FakeSlicer: SEMMacroBuildCLI: unknown arguments ${FAKE_SEM_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT FAKE_SEM_NAME)
    message(FATAL_ERROR "FakeSlicer: SEMMacroBuildCLI: NAME is mandatory")
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${FAKE_SEM_NAME}.cxx)
    message(FATAL_ERROR "FakeSlicer: SEMMacroBuildCLI: ${FAKE_SEM_NAME}.cxx not in ${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  if(NOT FAKE_SEM_CLI_XML_FILE)
    set(FAKE_SEM_CLI_XML_FILE ${CMAKE_CURRENT_SOURCE_DIR}/${FAKE_SEM_NAME}.xml)
  endif()
  if(NOT EXISTS ${FAKE_SEM_CLI_XML_FILE})
    message(FATAL_ERROR "FakeSlicer: SEMMacroBuildCLI: XML file ${FAKE_SEM_CLI_XML_FILE} does not exist")
  endif()
  foreach(src ${FAKE_SEM_ADDITIONAL_SRCS})
    if(NOT IS_ABSOLUTE ${src})
      set(src ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    endif()
    if(NOT EXISTS ${src})
      message(FATAL_ERROR "FakeSlicer: SEMMacroBuildCLI: source ${src} does not exist")
    endif()
  endforeach()
  find_path(FAKE_SLICER_TCLAP_DIR tclap/CmdLine.h REQUIRED) # Slicer's GenerateCLP brings TCLAP
  # Compiled and linked as SEMMacroBuildCLI does (transcribed in test/slicer/sem/SEMBuildCLI.cmake).
  if(FAKE_SEM_EXECUTABLE_ONLY)
    set(_fake_executable_only EXECUTABLE_ONLY)
  else()
    set(_fake_executable_only)
  endif()
  dgi_sem_build_cli(NAME ${FAKE_SEM_NAME} ${_fake_executable_only}
    SOURCES ${FAKE_SEM_NAME}.cxx ${FAKE_SEM_ADDITIONAL_SRCS}
    TARGET_LIBRARIES ${FAKE_SEM_TARGET_LIBRARIES}
    INCLUDE_DIRECTORIES ${FAKE_SLICER_TCLAP_DIR} ${FAKE_SEM_INCLUDE_DIRECTORIES})
  fake_slicer_record("list(APPEND RECORD_CLIS ${FAKE_SEM_NAME})")
  fake_slicer_record("set(RECORD_CLI_${FAKE_SEM_NAME}_XML \"${FAKE_SEM_CLI_XML_FILE}\")")
  fake_slicer_record("set(RECORD_CLI_${FAKE_SEM_NAME}_EXECUTABLE_ONLY ${FAKE_SEM_EXECUTABLE_ONLY})")
endmacro()
include(${CMAKE_CURRENT_LIST_DIR}/../sem/SEMBuildCLI.cmake)

# slicerMacroBuildScriptedModule: NAME, SCRIPTS (".py" added when missing) and RESOURCES,
# relative to the current source folder.
macro(slicerMacroBuildScriptedModule)
  cmake_parse_arguments(FAKE_SCRIPTED "WITH_GENERIC_TESTS;VERBOSE" "NAME" "SCRIPTS;RESOURCES" ${ARGN})
  if(FAKE_SCRIPTED_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "FakeSlicer: slicerMacroBuildScriptedModule: unknown arguments ${FAKE_SCRIPTED_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT FAKE_SCRIPTED_NAME OR NOT FAKE_SCRIPTED_SCRIPTS)
    message(FATAL_ERROR "FakeSlicer: slicerMacroBuildScriptedModule: NAME and SCRIPTS are mandatory")
  endif()
  set(_fake_files)
  foreach(script ${FAKE_SCRIPTED_SCRIPTS})
    if(NOT script MATCHES "\\.py$")
      set(script ${script}.py)
    endif()
    list(APPEND _fake_files ${script})
  endforeach()
  foreach(file ${_fake_files} ${FAKE_SCRIPTED_RESOURCES})
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
      message(FATAL_ERROR "FakeSlicer: slicerMacroBuildScriptedModule: ${file} not in ${CMAKE_CURRENT_SOURCE_DIR}")
    endif()
  endforeach()
  if(NOT "${FAKE_SCRIPTED_NAME}.py" IN_LIST _fake_files)
    message(FATAL_ERROR "FakeSlicer: slicerMacroBuildScriptedModule: the module file ${FAKE_SCRIPTED_NAME}.py is not among SCRIPTS")
  endif()
  fake_slicer_record("list(APPEND RECORD_SCRIPTED ${FAKE_SCRIPTED_NAME})")
  fake_slicer_record("set(RECORD_SCRIPTED_${FAKE_SCRIPTED_NAME}_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\")")
  fake_slicer_record("set(RECORD_SCRIPTED_${FAKE_SCRIPTED_NAME}_SCRIPTS \"${_fake_files}\")")
  fake_slicer_record("set(RECORD_SCRIPTED_${FAKE_SCRIPTED_NAME}_RESOURCES \"${FAKE_SCRIPTED_RESOURCES}\")")
endmacro()
