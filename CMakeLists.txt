cmake_minimum_required(VERSION 3.25)
project(penumbra VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(PENUMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENUMBRA_BENCH "Build the Google Benchmark programs in bench/" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings and sanitizers as INTERFACE targets, linked by every project target.
add_library(penumbra_warnings INTERFACE)
target_compile_options(penumbra_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local)
add_library(penumbra_sanitizers INTERFACE)
if(PENUMBRA_SANITIZE)
  target_compile_options(penumbra_sanitizers INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -fsanitize-recover=vptr)
  target_link_options(penumbra_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
add_library(penumbra_options INTERFACE)
target_link_libraries(penumbra_options INTERFACE penumbra_warnings penumbra_sanitizers)

# Dependencies (Debian 12 packages, see scripts/install-deps.sh and docs/dependencies.md)
find_package(PkgConfig REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenEXR REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# penumbra_add_library(name SOURCES... DEPS...): one library per src/ folder.
function(penumbra_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(penumbra_${name} STATIC ${ARG_SOURCES})
  target_include_directories(penumbra_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(penumbra_${name} PUBLIC ${ARG_DEPS} penumbra_options PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# CTest before the sources: CGAL's config declares option(BUILD_TESTING ... OFF) if it comes first.
include(CTest)

add_subdirectory(src)
add_subdirectory(tools)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(PENUMBRA_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
