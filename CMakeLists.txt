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

add_library(mpml3d_warnings INTERFACE)
target_compile_options(mpml3d_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${MPML3D_WERROR}>:-Werror>)
add_library(mpml3d::warnings ALIAS mpml3d_warnings)

if(MPML3D_FUZZ)
  # Coverage feedback for libFuzzer in every library the fuzzers link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MPML3D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)
set(CMAKE_AUTOMOC OFF)

enable_testing()

add_subdirectory(runtime)
add_subdirectory(viewport)
add_subdirectory(editor)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(resources/generator)
