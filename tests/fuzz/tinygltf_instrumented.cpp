// tinygltf compiled into the fuzzer instead of Debian's libtinygltf.so, so that its JSON and buffer
// parsing is instrumented too and the fuzzer can steer into it. Images are not decoded here: the loader
// installs its own image callback and decodes with its private stb_image (engine/scene/image_decode.cpp).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
