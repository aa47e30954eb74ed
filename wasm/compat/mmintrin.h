// Eigen 3.4's SSE path includes <mmintrin.h> (MMX) before <emmintrin.h>; Emscripten ships the
// SSE headers that map onto WASM SIMD but no MMX one, so clang's x86-only header would be found.
// Eigen uses no MMX intrinsic: the SSE header is all it needs here.
#pragma once
#include <xmmintrin.h>
