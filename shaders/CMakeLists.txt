# Every shaders/**/*.comp becomes SPIR-V at build time and is embedded in rt_shaders, looked up by its
# path stem ("prims/scan_reduce"). glslangValidator writes a depfile, so an edited include rebuilds its users.
file(GLOB_RECURSE RT_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)

set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(spv_headers)
set(registry_includes "")
set(registry_entries "")
foreach(src IN LISTS RT_SHADER_SOURCES)
    file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
    string(REGEX REPLACE "\\.comp$" "" stem ${rel})
    string(MAKE_C_IDENTIFIER "kSpv_${stem}" var)
    set(out ${generated_dir}/${stem}.spv.h)
    get_filename_component(out_dir ${out} DIRECTORY)
    add_custom_command(
        OUTPUT ${out}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
        COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -g0 --quiet
                -I${CMAKE_CURRENT_SOURCE_DIR} --vn ${var} --depfile ${out}.d -o ${out} ${src}
        DEPENDS ${src}
        DEPFILE ${out}.d
        COMMENT "glslang ${rel}"
        VERBATIM)
    list(APPEND spv_headers ${out})
    string(APPEND registry_includes "#include \"${stem}.spv.h\"\n")
    string(APPEND registry_entries "    {\"${stem}\", {${var}, sizeof(${var}) / sizeof(uint32_t)}},\n")
endforeach()

configure_file(${CMAKE_CURRENT_SOURCE_DIR}/shader_registry.cpp.in ${generated_dir}/shader_registry.cpp @ONLY)

add_library(rt_shaders STATIC ${generated_dir}/shader_registry.cpp ${spv_headers})
target_include_directories(rt_shaders PRIVATE ${generated_dir} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rt_shaders PRIVATE rt_warnings)
