# rt_scene and rt_io never see Vulkan, so their tests need no device. rt_engine is everything on the GPU.
file(GLOB RT_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
list(REMOVE_ITEM RT_SCENE_SOURCES)
add_library(rt_scene STATIC ${RT_SCENE_SOURCES})
target_include_directories(rt_scene PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rt_scene PUBLIC glm::glm TinyGLTF::TinyGLTF PRIVATE rt_warnings)
target_compile_definitions(rt_scene PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL)

file(GLOB RT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/stats/*.cpp)
add_library(rt_io STATIC ${RT_IO_SOURCES})
target_include_directories(rt_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rt_io PUBLIC OpenEXR::OpenEXR PRIVATE rt_warnings)

file(GLOB RT_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/vk/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/prims/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/passes/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/bvh/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/trace/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/shading/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/raysort/*.cpp)
add_library(rt_engine STATIC ${RT_ENGINE_SOURCES})
target_include_directories(rt_engine PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rt_engine PUBLIC Vulkan::Vulkan glm::glm rt_scene rt_io rt_shaders Threads::Threads
                      PRIVATE rt_warnings)
