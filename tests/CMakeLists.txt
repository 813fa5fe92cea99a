find_package(GTest REQUIRED)
include(GoogleTest)

# Test binaries find the shared scenes and the project's own fixtures through these definitions.
set(RT_TEST_DEFS RT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RT_SHARED_SCENES_DIR="${CMAKE_SOURCE_DIR}/../shared/scenes"
    RT_RENDERTOOL_EXE="$<TARGET_FILE:rendertool>")

file(GLOB RT_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(rt_test_support STATIC ${RT_TEST_SUPPORT})
target_link_libraries(rt_test_support PUBLIC rt_engine GTest::gtest)
target_compile_definitions(rt_test_support PUBLIC ${RT_TEST_DEFS})

# unit: CPU only, no device.
file(GLOB RT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(rt_unit_tests ${RT_UNIT_TESTS})
target_link_libraries(rt_unit_tests PRIVATE rt_scene rt_io rt_app rt_test_support GTest::gtest_main rt_warnings)
add_dependencies(rt_unit_tests rendertool)
gtest_discover_tests(rt_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# gpu: each pass against a CPU reference on the default device, validation layer on.
file(GLOB RT_GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
add_executable(rt_gpu_tests ${RT_GPU_TESTS})
target_link_libraries(rt_gpu_tests PRIVATE rt_engine rt_test_support GTest::gtest rt_warnings)
add_dependencies(rt_gpu_tests rendertool)
gtest_discover_tests(rt_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)

# image: whole renders compared with reference EXRs.
file(GLOB RT_IMAGE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/image/*.cpp)
if(RT_IMAGE_TESTS)
    add_executable(rt_image_tests ${RT_IMAGE_TESTS})
    target_link_libraries(rt_image_tests PRIVATE rt_engine rt_test_support GTest::gtest_main rt_warnings)
    gtest_discover_tests(rt_image_tests PROPERTIES LABELS image DISCOVERY_TIMEOUT 60)
endif()

# unit: the benchmark tools' summaries (tools/bench_summary.py), run by the Python that tools/setup.sh installs.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
    add_test(NAME BenchSummary.SpreadAndSideBySide
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_bench_summary.py
                     ${PROJECT_SOURCE_DIR}/tools/bench_summary.py)
    set_tests_properties(BenchSummary.SpreadAndSideBySide PROPERTIES LABELS unit)
    # The Mitsuba peer renderer's tools (tools/mitsuba): the converter needs only python3; the render
    # test needs build/mitsuba-venv (tools/mitsuba_setup.sh) and is skipped (exit 77) without it.
    add_test(NAME MitsubaTools.Convert
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_mitsuba_tools.py
                     ${PROJECT_SOURCE_DIR} convert)
    add_test(NAME MitsubaTools.Render
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_mitsuba_tools.py
                     ${PROJECT_SOURCE_DIR} render)
    set_tests_properties(MitsubaTools.Convert MitsubaTools.Render PROPERTIES LABELS unit)
    set_tests_properties(MitsubaTools.Render PROPERTIES SKIP_RETURN_CODE 77)
endif()

# unit: the batch timing runs and the comparison report (tools/batch, tools/comparison.py). They use
# Debian's python3-numpy, -matplotlib, -distributed and -skimage (tools/setup.sh), which only Debian's own
# interpreter imports, so they run under /usr/bin/python3 whatever python3 comes first on the PATH. The
# runner and Dask tests render with tests/tools/fake_rendertool.py, plus a few tiny images with rendertool.
find_program(RT_DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RT_DEBIAN_PYTHON3)
    foreach(part Runner Report Dask)
        string(TOLOWER ${part} file)
        add_test(NAME BatchTools.${part}
                 COMMAND ${RT_DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_batch_${file}.py
                         ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:rendertool>)
        set_tests_properties(BatchTools.${part} PROPERTIES LABELS unit TIMEOUT 180)
    endforeach()
endif()

if(RT_BUILD_FUZZERS)
    add_subdirectory(fuzz)
endif()
