configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/version.h @ONLY)
# The commit, looked up at every build (a configure-time lookup goes stale with every later commit).
set(RT_GIT_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/app/git_commit.h)
add_custom_target(rt_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${RT_GIT_COMMIT_HEADER}
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
                  BYPRODUCTS ${RT_GIT_COMMIT_HEADER}
                  VERBATIM)

add_library(rt_app STATIC cli_options.cpp render_job.cpp progress_bar.cpp interrupt.cpp)
target_include_directories(rt_app PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(rt_app PUBLIC rt_engine CLI11::CLI11 PRIVATE rt_warnings)
target_compile_definitions(rt_app PUBLIC RT_DEFAULT_SCENE="${CMAKE_SOURCE_DIR}/scenes/cornell_box.gltf")
add_dependencies(rt_app rt_git_commit)

add_executable(rendertool main.cpp)
target_link_libraries(rendertool PRIVATE rt_app rt_warnings)

add_executable(rendertool-compare compare_main.cpp)
target_link_libraries(rendertool-compare PRIVATE rt_io rt_warnings)

if(RT_BUILD_BENCH)
    file(GLOB RT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
    if(RT_BENCH_SOURCES)
        find_package(embree 3 CONFIG REQUIRED)
        add_executable(rendertool-bench ${RT_BENCH_SOURCES})
        target_link_libraries(rendertool-bench PRIVATE rt_app embree Threads::Threads rt_warnings)
    endif()
endif()
