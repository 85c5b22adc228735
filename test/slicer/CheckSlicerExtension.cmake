# The Slicer extension branch of the CMake code, without a Slicer: configures the project with
# -DSlicer_DIR pointing at test/slicer/FakeSlicer (macros that check their arguments as Slicer's
# do and record them), then checks what was recorded and the generated ExtensionsIndex entry:
#   - the CLI is built by SEMMacroBuildCLI as an executable from the configured XML;
#   - the segment-editor effect by slicerMacroBuildScriptedModule, its files present;
#   - the extension description is complete, consistent with the .s4ext and with the CLI's
#     category, and its icon is a 128x128 PNG in the repository.
# Configuring only (nothing is compiled).
#
#   cmake -DSOURCE=<repository> -DWORK=<folder> -DVERSION=<project version> -P CheckSlicerExtension.cmake
cmake_minimum_required(VERSION 3.19) # string(JSON)
foreach(v SOURCE WORK VERSION)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "CheckSlicerExtension.cmake needs -D${v}=...")
  endif()
endforeach()
set(homepage "https://example.org/dgi-test/DiscGuidedInterpolation")
file(REMOVE_RECURSE "${WORK}")

# As Slicer's extension build machines configure it: a CMakeCache.txt holding only what
# Extensions/CMake/SlicerBlockBuildPackageAndUploadExtension.cmake writes (Slicer 583e9b3, the
# "cmakecache_content" block: the extension flag, build type, generator, make program, compilers,
# C++ standard, CTest model, git, Slicer_DIR, track qualifier), then a plain configure. It must
# succeed: no homepage given (taken from the checkout's git remote when it is a web URL), no
# nlohmann_json or pybind11 settings.
find_program(GIT git)
file(MAKE_DIRECTORY "${WORK}/factory")
file(WRITE "${WORK}/factory/CMakeCache.txt" "DiscGuidedInterpolation_BUILD_SLICER_EXTENSION:BOOL=ON
CMAKE_BUILD_TYPE:STRING=Release
CMAKE_CXX_STANDARD:STRING=17
CMAKE_CXX_STANDARD_REQUIRED:BOOL=ON
CMAKE_CXX_EXTENSIONS:BOOL=OFF
CTEST_MODEL:STRING=Experimental
GIT_EXECUTABLE:FILEPATH=${GIT}
Slicer_DIR:PATH=${CMAKE_CURRENT_LIST_DIR}/FakeSlicer
Slicer_EXTENSIONS_TRACK_QUALIFIER:STRING=main
")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${WORK}/factory"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring with the cache of Slicer's build machines failed:\n${out}\n${err}")
endif()
file(STRINGS "${WORK}/factory/CMakeCache.txt" factory_homepage REGEX "^DGI_HOMEPAGE:")
string(REGEX REPLACE "^DGI_HOMEPAGE:[A-Z]+=" "" factory_homepage "${factory_homepage}")
if(factory_homepage STREQUAL "" AND NOT err MATCHES "DGI_HOMEPAGE")
  message(FATAL_ERROR "an extension without a homepage configured without saying how to set one: ${err}")
endif()
if(NOT factory_homepage STREQUAL "" AND NOT EXISTS "${WORK}/factory/DiscGuidedInterpolation.json")
  message(FATAL_ERROR "a homepage (${factory_homepage}) but no ExtensionsIndex entry")
endif()

execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${WORK}/build"
                        -DSlicer_DIR=${CMAKE_CURRENT_LIST_DIR}/FakeSlicer -DDGI_HOMEPAGE=${homepage}
                        -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring as a Slicer extension failed:\n${out}\n${err}")
endif()
set(record "${WORK}/build/FakeSlicerRecord.cmake")
if(NOT EXISTS "${record}")
  message(FATAL_ERROR "the extension did not include \${Slicer_EXTENSION_CPACK}")
endif()
include("${record}")

function(expect what actual expected)
  if(NOT "${actual}" STREQUAL "${expected}")
    message(FATAL_ERROR "${what}: got '${actual}', expected '${expected}'")
  endif()
endfunction()

# The CLI.
expect("CLI modules" "${RECORD_CLIS}" "DiscGuidedInterpolation")
expect("CLI built as an executable (EXECUTABLE_ONLY)" "${RECORD_CLI_DiscGuidedInterpolation_EXECUTABLE_ONLY}" "TRUE")
# The CLI's parts (IO/dgiParts.h), loaded from its own folder: installed into the CLI modules'
# folder of Slicer's package.
file(READ "${WORK}/build/IO/cmake_install.cmake" io_install)
foreach(part VTK DICOM)
  if(NOT io_install MATCHES "lib/Slicer-5.2/cli-modules\"[^\n]*TYPE MODULE[^\n]*DiscGuidedInterpolation${part}")
    message(FATAL_ERROR "the ${part} part of the CLI is not installed beside it (lib/Slicer-5.2/cli-modules):\n${io_install}")
  endif()
endforeach()
file(READ "${RECORD_CLI_DiscGuidedInterpolation_XML}" xml)
string(REGEX MATCH "<version>([^<]*)</version>" _ "${xml}")
expect("version in the CLI's XML" "${CMAKE_MATCH_1}" "${VERSION}")
string(REGEX MATCH "<documentation-url>([^<]*)</documentation-url>" _ "${xml}")
expect("documentation-url in the CLI's XML" "${CMAKE_MATCH_1}" "${homepage}")
string(REGEX MATCH "<category>([^<]*)</category>" _ "${xml}")
set(cli_category "${CMAKE_MATCH_1}")

# The segment-editor effect.
expect("scripted modules" "${RECORD_SCRIPTED}" "SegmentEditorDiscGuidedFillBetweenSlices")
foreach(f ${RECORD_SCRIPTED_SegmentEditorDiscGuidedFillBetweenSlices_SCRIPTS}
          ${RECORD_SCRIPTED_SegmentEditorDiscGuidedFillBetweenSlices_RESOURCES})
  if(NOT EXISTS "${RECORD_SCRIPTED_SegmentEditorDiscGuidedFillBetweenSlices_DIR}/${f}")
    message(FATAL_ERROR "effect file ${f} is missing")
  endif()
endforeach()

# The extension description and its ExtensionsIndex entry.
expect("extension name" "${RECORD_EXTENSION_NAME}" "DiscGuidedInterpolation")
expect("extension homepage" "${RECORD_EXTENSION_HOMEPAGE}" "${homepage}")
expect("extension category = CLI category" "${RECORD_EXTENSION_CATEGORY}" "${cli_category}")
set(s4ext "${WORK}/build/DiscGuidedInterpolation.s4ext")
if(NOT EXISTS "${s4ext}")
  message(FATAL_ERROR "no ExtensionsIndex entry ${s4ext}")
endif()
file(STRINGS "${s4ext}" lines REGEX "^[a-z_]+ ")
set(keys)
foreach(line ${lines})
  string(REGEX MATCH "^([a-z_]+) (.*)$" _ "${line}")
  set(S4EXT_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
  list(APPEND keys ${CMAKE_MATCH_1})
endforeach()
foreach(key scm scmurl scmrevision depends build_subdirectory homepage contributors category iconurl status description
            screenshoturls enabled)
  if(NOT key IN_LIST keys)
    message(FATAL_ERROR "the .s4ext has no '${key}' line")
  endif()
endforeach()
expect(".s4ext scm" "${S4EXT_scm}" "git")
expect(".s4ext scmurl" "${S4EXT_scmurl}" "${homepage}")
expect(".s4ext homepage" "${S4EXT_homepage}" "${RECORD_EXTENSION_HOMEPAGE}")
expect(".s4ext category" "${S4EXT_category}" "${RECORD_EXTENSION_CATEGORY}")
expect(".s4ext contributors" "${S4EXT_contributors}" "${RECORD_EXTENSION_CONTRIBUTORS}")
expect(".s4ext description" "${S4EXT_description}" "${RECORD_EXTENSION_DESCRIPTION}")
expect(".s4ext depends" "${S4EXT_depends}" "${RECORD_EXTENSION_DEPENDS}")
expect(".s4ext iconurl" "${S4EXT_iconurl}" "${RECORD_EXTENSION_ICONURL}")
expect(".s4ext status" "${S4EXT_status}" "${RECORD_EXTENSION_STATUS}")

# The JSON entry of Slicer 5.8's ExtensionsIndex, checked against the rules of
# Schemas/slicer-extension-catalog-entry-schema-v1.0.2.json (Slicer 583e9b3): the required keys,
# no key the schema does not list, each key's type, scm_type in its enumeration, tier 1 to 5;
# and consistent with the .s4ext.
set(json_entry "${WORK}/build/DiscGuidedInterpolation.json")
if(NOT EXISTS "${json_entry}")
  message(FATAL_ERROR "no JSON ExtensionsIndex entry ${json_entry}")
endif()
file(READ "${json_entry}" entry)
string(JSON n ERROR_VARIABLE json_error LENGTH "${entry}")
if(json_error)
  message(FATAL_ERROR "the JSON entry does not parse: ${json_error}")
endif()
set(schema_types "$schema=STRING;category=STRING;scm_url=STRING;scm_revision=STRING;scm_type=STRING;"
                 "build_dependencies=ARRAY;dicom_support_rule=STRING;build_subdirectory=STRING;enabled=BOOLEAN;tier=NUMBER")
set(json_keys)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON key MEMBER "${entry}" ${i})
  list(APPEND json_keys "${key}")
  string(JSON type TYPE "${entry}" "${key}")
  set(known OFF)
  foreach(pair ${schema_types})
    string(REPLACE "=" ";" pair "${pair}")
    list(GET pair 0 name)
    list(GET pair 1 expected_type)
    if(name STREQUAL key)
      set(known ON)
      expect("JSON entry type of ${key}" "${type}" "${expected_type}")
    endif()
  endforeach()
  if(NOT known)
    message(FATAL_ERROR "the JSON entry has '${key}', which the schema does not allow (additionalProperties false)")
  endif()
endforeach()
foreach(key $schema category scm_url)
  if(NOT key IN_LIST json_keys)
    message(FATAL_ERROR "the JSON entry lacks the required '${key}'")
  endif()
endforeach()
string(JSON scm_type GET "${entry}" scm_type)
if(NOT scm_type MATCHES "^(git|local)$")
  message(FATAL_ERROR "scm_type '${scm_type}' is not git or local")
endif()
string(JSON tier GET "${entry}" tier)
if(tier LESS 1 OR tier GREATER 5)
  message(FATAL_ERROR "tier ${tier} is not within 1..5")
endif()
string(JSON v GET "${entry}" scm_url)
expect("JSON scm_url = .s4ext scmurl" "${v}" "${S4EXT_scmurl}")
string(JSON v GET "${entry}" scm_revision)
expect("JSON scm_revision = .s4ext scmrevision" "${v}" "${S4EXT_scmrevision}")
string(JSON v GET "${entry}" category)
expect("JSON category" "${v}" "${RECORD_EXTENSION_CATEGORY}")
string(JSON v GET "${entry}" build_subdirectory)
expect("JSON build_subdirectory = .s4ext" "${v}" "${S4EXT_build_subdirectory}")
string(JSON ndeps LENGTH "${entry}" build_dependencies)
if(RECORD_EXTENSION_DEPENDS STREQUAL "NA")
  expect("JSON build_dependencies (depends NA)" "${ndeps}" "0")
endif()

# The icon the URL points at: a 128x128 PNG in the repository.
string(REPLACE "${homepage}/raw/main/" "" icon "${RECORD_EXTENSION_ICONURL}")
if(NOT EXISTS "${SOURCE}/${icon}")
  message(FATAL_ERROR "the icon URL ${RECORD_EXTENSION_ICONURL} names no file of the repository")
endif()
file(READ "${SOURCE}/${icon}" head LIMIT 24 HEX)
string(SUBSTRING "${head}" 0 16 signature)
string(SUBSTRING "${head}" 32 16 size)
expect("icon PNG signature" "${signature}" "89504e470d0a1a0a")
expect("icon size (width, height)" "${size}" "0000008000000080")
message(STATUS "the Slicer extension configures: CLI ${RECORD_CLIS}, effect ${RECORD_SCRIPTED}, .s4ext consistent")
