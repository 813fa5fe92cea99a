cmake_minimum_required(VERSION 3.25)
project(rendertool VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RT_BUILD_BENCH "Build rendertool-bench (needs Embree 3)" ON)
option(RT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(RT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

find_package(Vulkan 1.3 REQUIRED)
find_program(GLSLANG_VALIDATOR NAMES glslangValidator REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Warnings live in one interface target so every project target gets the same set.
add_library(rt_warnings INTERFACE)
target_compile_options(rt_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers)
if(RT_WARNINGS_AS_ERRORS)
    target_compile_options(rt_warnings INTERFACE -Werror)
endif()

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(app)

if(RT_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
