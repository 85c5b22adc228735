# nlohmann_json, the header-only JSON library of the command line's report (Debian:
# nlohmann-json3-dev). Slicer's SDK does not ship it, and Slicer's extension build machines
# configure with nothing but Slicer_DIR and the compilers: in a Slicer extension build where
# find_package does not find it, it is fetched at configure time, pinned to the commit of
# release v3.11.2 (the version of Debian 12). The standalone build never downloads anything.
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  if(NOT DGI_SLICER_EXTENSION)
    message(FATAL_ERROR "nlohmann_json not found (the command line's JSON report needs it): "
                        "install nlohmann-json3-dev, or give -Dnlohmann_json_DIR=<its CMake folder>")
  endif()
  set(DGI_NLOHMANN_JSON_REPOSITORY "https://github.com/nlohmann/json.git" CACHE STRING
      "Where a Slicer extension build fetches nlohmann_json when it is not installed")
  message(STATUS "nlohmann_json not found: fetching v3.11.2 from ${DGI_NLOHMANN_JSON_REPOSITORY}")
  include(FetchContent)
  FetchContent_Declare(nlohmann_json
    GIT_REPOSITORY ${DGI_NLOHMANN_JSON_REPOSITORY}
    GIT_TAG bc889afb4c5bf1c0d8ee29ef35eaaf4c8bef8a5d # v3.11.2
  )
  set(JSON_Install OFF CACHE INTERNAL "")
  set(JSON_BuildTests OFF CACHE INTERNAL "")
  FetchContent_MakeAvailable(nlohmann_json)
endif()
