// The one translation unit that compiles tinygltf's implementation (flags: see the Makefile).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
