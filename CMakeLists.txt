cmake_minimum_required(VERSION 3.25)
project(graspsim VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the tick budget is measured on optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRASPSIM_WERROR "Treat warnings as errors (CI sets this)" OFF)
set(GRASPSIM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

# Determinism (docs/architecture.md): no FMA contraction, no fast-math, no -march=native.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic)
if(GRASPSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(GRASPSIM_SANITIZE)
  add_compile_options(-fsanitize=${GRASPSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GRASPSIM_SANITIZE})
endif()

find_package(glm CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Every module includes its headers as "<folder>/<file>.hpp" from the repository root.
set(GRASPSIM_INCLUDE_ROOT ${PROJECT_SOURCE_DIR})

# graspsim_module(<target> <name>): a module library, found by other projects as graspsim::<name>
# after `cmake --install` (find_package(graspsim)): its headers from the repository root here,
# from <prefix>/include there.
include(GNUInstallDirs)
function(graspsim_module target name)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${GRASPSIM_INCLUDE_ROOT}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT graspsimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
# Data files (hand synergies, DH tables) are found relative to this at run time.
set(GRASPSIM_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

# CTest before the modules: CGAL's CMake files declare option(BUILD_TESTING ... OFF), which
# would otherwise win on a fresh configure and silently build no tests.
if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
endif()

# The Python module `graspsim` (python/README.md): on where pybind11 and the Debian interpreter's
# headers are found. Never under a sanitizer: an extension built with ASan loads into a python
# that is not, and works only with the sanitizer's runtime preloaded (LD_PRELOAD=libasan.so), so
# the sanitized build leaves the module and its tests out.
set(GRASPSIM_PYTHON_FOUND OFF)
if(NOT GRASPSIM_SANITIZE)
  # the Debian interpreter, which has numpy and pytest: not a pyenv shim found first on PATH
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.10 CONFIG QUIET)
    if(pybind11_FOUND)
      set(GRASPSIM_PYTHON_FOUND ON)
    endif()
  endif()
endif()
option(GRASPSIM_PYTHON "Build the Python module graspsim (pybind11)" ${GRASPSIM_PYTHON_FOUND})
if(GRASPSIM_PYTHON AND GRASPSIM_SANITIZE)
  message(STATUS "graspsim: the Python module is left out of a sanitized build (GRASPSIM_SANITIZE)")
  set(GRASPSIM_PYTHON OFF)
elseif(GRASPSIM_PYTHON AND NOT GRASPSIM_PYTHON_FOUND)
  message(FATAL_ERROR "GRASPSIM_PYTHON is ON but pybind11 or the Python 3 headers were not found: install pybind11-dev and "
                      "python3-dev (scripts/setup.sh does), or configure with -DGRASPSIM_PYTHON=OFF")
endif()

# Layers, lowest first (docs/architecture.md): each folder links only the ones above it here.
add_subdirectory(sim)
add_subdirectory(contact)
add_subdirectory(avatar)
add_subdirectory(haptics)
add_subdirectory(scenes)
if(GRASPSIM_PYTHON)
  add_subdirectory(python)
endif()

# The installed tree: the module libraries, their headers, and graspsimConfig.cmake, which finds
# what the libraries link (their PRIVATE dependencies are linked by whoever links a static library).
foreach(module sim contact avatar haptics)
  install(DIRECTORY ${module} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT graspsimTargets NAMESPACE graspsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspsim)
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/graspsimConfig.cmake CONTENT [[
# graspsim: find_package(graspsim) gives graspsim::sim, ::contact, ::avatar, ::haptics (and
# ::haptics_hw, the Falcon and SpaceMouse backends, when it was built).
include(CMakeFindDependencyMacro)
find_dependency(Threads)
find_dependency(glm CONFIG)
find_dependency(Eigen3 3.4 CONFIG)
find_dependency(nlohmann_json 3 CONFIG)
find_dependency(CGAL)
find_dependency(embree 3)
find_dependency(TinyGLTF CONFIG)
find_dependency(PkgConfig)
pkg_check_modules(LIBUSB IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HIDAPI IMPORTED_TARGET hidapi-hidraw)
include(${CMAKE_CURRENT_LIST_DIR}/graspsimTargets.cmake)
]] @ONLY)
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/graspsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/graspsimConfig.cmake ${PROJECT_BINARY_DIR}/graspsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/graspsim)

if(PROJECT_IS_TOP_LEVEL)
  if(BUILD_TESTING)
    find_package(GTest CONFIG REQUIRED)
    add_subdirectory(tests)
  endif()
  option(GRASPSIM_BENCHMARKS "Build the Google Benchmark programs" ON)
  if(GRASPSIM_BENCHMARKS)
    find_package(benchmark CONFIG REQUIRED)
    add_subdirectory(bench)
  endif()
endif()
