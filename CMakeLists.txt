cmake_minimum_required(VERSION 3.25)
project(mpml3d-studio VERSION 0.1.0 DESCRIPTION "MPML3D Studio" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MPML3D_WERROR "Treat warnings as errors" OFF)
option(MPML3D_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MPML3D_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(MPML3D_BENCH "Build the Google Benchmark targets" ON)
# Measured (CPU time, line tables only): clang makes a precompiled <QtTest> in 4.4 s, and a
# test then compiles in 1.6 s rather than 4.6 s. GCC takes 17 s to make it and 24 s for the
# IDE's Qt Widgets and QScintilla, which the few targets that share them barely win back.
# Hence on with clang (the asan preset) only.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(_pch_default ON)
else()
  set(_pch_default OFF)
endif()
option(MPML3D_PCH "Precompile the Qt headers of the Qt-heavy targets" ${_pch_default})

add_library(mpml3d_warnings INTERFACE)
target_compile_options(mpml3d_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${MPML3D_WERROR}>:-Werror>)
add_library(mpml3d::warnings ALIAS mpml3d_warnings)

if(MPML3D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)
set(CMAKE_AUTOMOC OFF)

# Qt's headers are most of the work of compiling an IDE source or a test (a 100-line test
# spends three quarters of its compile time in <QtTest>): a target with many such sources
# parses them once, and targets with the same flags reuse its result.
#   mpml3d_precompile(TARGET HEADER...)    TARGET precompiles the HEADERs
#   mpml3d_reuse_pch(FROM TARGET...)       the TARGETs use FROM's precompiled headers
function(mpml3d_precompile target)
  if(MPML3D_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
function(mpml3d_reuse_pch from)
  if(MPML3D_PCH)
    foreach(target IN LISTS ARGN)
      target_precompile_headers(${target} REUSE_FROM ${from})
    endforeach()
  endif()
endfunction()

# Each module publishes its public headers, and only those, in an include folder of its
# own: <build>/include/TARGET/<path from BASE>, links to the sources. A target that does
# not link a module cannot include its headers, and no module sees another one's private
# headers (*_p.h, and those named after PRIVATE), which its own sources include by their
# relative name. There is no include path to the repository's root.
#   mpml3d_publish_headers(TARGET BASE DIR [PRIVATE HEADER...])
function(mpml3d_publish_headers target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "BASE" "PRIVATE")
  get_target_property(_sources ${target} SOURCES)
  get_target_property(_dir ${target} SOURCE_DIR)
  set(_root ${PROJECT_BINARY_DIR}/include/${target})
  file(REMOVE_RECURSE ${_root})
  foreach(_file IN LISTS _sources)
    if(NOT _file MATCHES "\\.h$" OR _file MATCHES "_p\\.h$" OR _file IN_LIST arg_PRIVATE)
      continue()
    endif()
    cmake_path(ABSOLUTE_PATH _file BASE_DIRECTORY ${_dir} OUTPUT_VARIABLE _abs)
    file(RELATIVE_PATH _rel ${arg_BASE} ${_abs})
    cmake_path(GET _rel PARENT_PATH _parent)
    file(MAKE_DIRECTORY ${_root}/${_parent})
    file(CREATE_LINK ${_abs} ${_root}/${_rel} SYMBOLIC)
  endforeach()
  get_target_property(_type ${target} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE ${_root})
  else()
    target_include_directories(${target} PUBLIC ${_root})
  endif()
endfunction()

enable_testing()

add_subdirectory(runtime)
add_subdirectory(viewport/audio)
add_subdirectory(viewport)
add_subdirectory(editor)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(resources/generator)
include(app/Packaging.cmake)

if(MPML3D_FUZZ)
  # Coverage feedback for libFuzzer in the fuzzers (tests/fuzz) and the libraries they
  # exercise; the rest (the IDE, the viewport, the tests) would only compile and run slower
  # for it. A fuzzer of another library adds that library here.
  get_property(_fuzzers DIRECTORY tests/fuzz PROPERTY BUILDSYSTEM_TARGETS)
  foreach(_target IN ITEMS mpml3d_anim mpml3d_formats mpml3d_speech mpml3d_language mpml3d_plot
                          mpml3d_player mpml3d_documents LISTS _fuzzers)
    target_compile_options(${_target} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
