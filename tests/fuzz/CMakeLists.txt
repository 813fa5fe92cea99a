# libFuzzer target for the glTF loader (clang only: the `fuzz` preset). Run it through CTest with
#   ctest --preset fuzz -L fuzz            (RT_FUZZ_SECONDS, default 60)
# or directly with tools/fuzz.sh. It is a separate build, so the default test run never includes it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RT_BUILD_FUZZERS needs clang with libFuzzer (configure with the fuzz preset)")
endif()

# Paths from this file, so the directory also builds inside a scratch project.
get_filename_component(RT_ROOT ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)

set(RT_FUZZ_SECONDS 60 CACHE STRING "Seconds the CTest fuzz run lasts")
set(RT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The scene code again, instrumented for coverage and sanitized; tinygltf is compiled in (only ASan:
# its own integer conversions of hostile numbers are not this project's to fix, and would stop the run).
file(GLOB RT_FUZZ_SCENE_SOURCES CONFIGURE_DEPENDS ${RT_ROOT}/engine/scene/*.cpp)
add_library(rt_scene_fuzz STATIC ${RT_FUZZ_SCENE_SOURCES} tinygltf_instrumented.cpp)
target_include_directories(rt_scene_fuzz PUBLIC ${RT_ROOT})
target_link_libraries(rt_scene_fuzz PUBLIC glm::glm)
target_compile_definitions(rt_scene_fuzz PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL
                           TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE)
target_compile_options(rt_scene_fuzz PRIVATE -fsanitize=fuzzer-no-link ${RT_FUZZ_SANITIZERS})
set_source_files_properties(tinygltf_instrumented.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=undefined")

add_executable(fuzz_gltf_loader fuzz_gltf_loader.cpp)
target_compile_options(fuzz_gltf_loader PRIVATE -fsanitize=fuzzer ${RT_FUZZ_SANITIZERS})
target_link_options(fuzz_gltf_loader PRIVATE -fsanitize=fuzzer ${RT_FUZZ_SANITIZERS})
target_link_libraries(fuzz_gltf_loader PRIVATE rt_scene_fuzz)

# New inputs go to the build tree; the committed fixtures and built-in scenes are the seeds.
set(RT_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
file(MAKE_DIRECTORY ${RT_FUZZ_CORPUS})
add_test(NAME fuzz_gltf_loader
         COMMAND fuzz_gltf_loader -max_total_time=${RT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                 -max_len=65536 -dict=${RT_ROOT}/tests/fixtures/gltf/gltf.dict
                 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
                 ${RT_FUZZ_CORPUS} ${RT_ROOT}/tests/fixtures/gltf ${RT_ROOT}/scenes)
math(EXPR RT_FUZZ_TIMEOUT "${RT_FUZZ_SECONDS} + 120")
set_tests_properties(fuzz_gltf_loader PROPERTIES LABELS fuzz TIMEOUT ${RT_FUZZ_TIMEOUT})
