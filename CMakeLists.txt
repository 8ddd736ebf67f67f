cmake_minimum_required(VERSION 3.25)
project(hfembree VERSION 0.1.0 LANGUAGES CXX)

# Built on its own, hfembree picks C++17 and a Release build. Used through add_subdirectory it leaves both
# to the parent project (the library asks for C++17 itself, target_compile_features) and builds only the
# core library unless told otherwise.
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
  endif()
endif()

# The core library (hfembree::hfembree) needs Embree alone; each part below adds its own dependencies.
option(HFE_BUILD_IO "Build hfembree_io (hfembree::io), the terrain loaders and writers; needs OpenImageIO"
       ${PROJECT_IS_TOP_LEVEL})
option(HFE_BUILD_TOOLS "Build viewer_offline, hf_terrain and hf_bench; needs HFE_BUILD_IO, TBB, CLI11, nlohmann-json"
       ${PROJECT_IS_TOP_LEVEL})
option(HFE_BUILD_TESTS "Build the GoogleTest suite; needs GoogleTest and TBB" ${PROJECT_IS_TOP_LEVEL})
option(HFE_INSTALL "Generate install rules and the CMake package (hfembreeConfig.cmake)" ${PROJECT_IS_TOP_LEVEL})
option(HFE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The libFuzzer targets of tests/fuzz/ (clang only): everything is then instrumented for libFuzzer, ASan and
# UBSan, and the Python module is not built. scripts/fuzz.sh configures such a build (build-fuzz/).
option(HFE_BUILD_FUZZERS "Build the libFuzzer targets (tests/fuzz; needs clang)" OFF)
# The Python module hfembree (python/; pybind11, Python 3 and numpy from Debian). Not under the sanitizers:
# an instrumented extension cannot be loaded into the uninstrumented interpreter. Defaults to HFE_BUILD_TOOLS,
# so that the core-only build (-DHFE_BUILD_IO=OFF -DHFE_BUILD_TOOLS=OFF -DHFE_BUILD_TESTS=OFF) needs Embree alone.
option(HFE_BUILD_PYTHON "Build the Python module hfembree (needs pybind11, python3-dev, numpy)" ${HFE_BUILD_TOOLS})
set(hfe_build_python ${HFE_BUILD_PYTHON})
if(HFE_BUILD_PYTHON AND (HFE_SANITIZE OR HFE_BUILD_FUZZERS))
  message(STATUS "hfembree: HFE_SANITIZE or HFE_BUILD_FUZZERS is on, so the Python module (HFE_BUILD_PYTHON) is not built")
  set(hfe_build_python OFF)
endif()
if(HFE_BUILD_TOOLS AND NOT HFE_BUILD_IO)
  message(FATAL_ERROR "HFE_BUILD_TOOLS needs HFE_BUILD_IO (the tools read and write terrain files)")
endif()
set(HFE_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the public data (CS348B scenes, DEMs); tests that need it skip where it is absent")

if(HFE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HFE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HFE_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT HFE_BUILD_TOOLS)
    message(FATAL_ERROR "HFE_BUILD_FUZZERS needs HFE_BUILD_TOOLS (the scene parser's target)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies, each looked up only when the part that uses it is built. OpenImageIO and TBB are found here
# because both src/ and tests/ use their targets; CLI11, nlohmann-json and GoogleTest by their folders.
# The core: Embree 4 where it is found, else Embree 3; HFE_EMBREE_VERSION=3|4 asks for one (embree_DIR names
# a copy outside the system's, e.g. ../shared/embree4/lib/cmake/embree-4.3.3). The differences of the two APIs
# live in cmake/embree.h.in (hfembree/embree.h: the headers, for everyone) and src/core/embree_api.h (the glue of the
# core, the tools and the tests).
set(HFE_EMBREE_VERSION "" CACHE STRING "Embree major version to build against: 3 or 4 (empty: 4 if found, else 3)")
if(HFE_EMBREE_VERSION STREQUAL "")
  find_package(embree 4 QUIET)
  if(NOT embree_FOUND)
    find_package(embree 3 REQUIRED)
  endif()
elseif(HFE_EMBREE_VERSION MATCHES "^[34]$")
  find_package(embree ${HFE_EMBREE_VERSION} REQUIRED)
else()
  message(FATAL_ERROR "HFE_EMBREE_VERSION must be 3, 4 or empty, not '${HFE_EMBREE_VERSION}'")
endif()
set(hfe_embree_major ${embree_VERSION_MAJOR})
message(STATUS "hfembree: Embree ${embree_VERSION} (${embree_DIR})")
if(HFE_BUILD_IO)
  find_package(PNG REQUIRED)  # hfembree_io's PNG files (Debian libpng-dev)
  find_package(OpenEXR CONFIG REQUIRED)  # hfembree_io's EXR files (Debian libopenexr-dev)
  # Every other image format: hfembree_io's plugin (loaded at run time) and the tests, as their oracle.
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/OpenImageIO.cmake)
  find_package(fmt REQUIRED)  # the numbers in messages, of hfembree_io and the tools (Debian libfmt-dev)
endif()
if(HFE_BUILD_TOOLS OR HFE_BUILD_TESTS OR hfe_build_python)
  find_package(TBB REQUIRED)  # the terrain generator, the tracer, the benchmark, the tests, the Python module
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/HfeInternalHeaders.cmake)  # hfe_internal_headers()
add_subdirectory(src)

if(HFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HFE_BUILD_TESTS OR HFE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(hfe_build_python)
  add_subdirectory(python)
endif()
