// Diagnostics for the CLI, the page and the tests: the input limits of src/core/limits.h, the
// heap in use (dlmalloc's mallinfo, for leak tests) and the vector instruction sets of the build.
#include <emscripten/bind.h>
#include <malloc.h>

#include <Eigen/Core>
#include <string>

#include "../src/core/limits.h"

namespace {

using emscripten::val;

val coreLimits() {
  namespace L = rigless::limits;
  val o = val::object();
  o.set("fileBytes", double(L::kFileBytes));
  o.set("vertices", double(L::kVertices));
  o.set("triangles", double(L::kTriangles));
  o.set("frames", double(L::kFrames));
  o.set("joints", double(L::kJoints));
  o.set("clipTransforms", double(L::kClipTransforms));
  o.set("accessorElements", double(L::kAccessorElements));
  o.set("linkChars", double(L::kLinkChars));
  return o;
}

// { allocated: bytes in live malloc blocks, footprint: bytes malloc holds from sbrk }.
val coreHeap() {
  const struct mallinfo m = mallinfo();
  val o = val::object();
  o.set("allocated", double(m.uordblks));
  o.set("footprint", double(m.arena));
  return o;
}

// The build is for WASM SIMD (wasm/Makefile) and must give Eigen its vector paths there: a flag
// change that silently drops them fails here, at compile time, instead of in a benchmark.
#if defined(__wasm_simd128__) && !defined(EIGEN_VECTORIZE_SSE2)
#error "WASM SIMD build without Eigen's vector paths (EIGEN_VECTORIZE_SSE2): see docs/toolchain.md"
#endif

// Eigen's name for the vector instruction sets it compiled to ("SSE, SSE2, ...": on WASM, the SSE
// intrinsics Emscripten maps onto WASM SIMD), or "none".
std::string simdInstructionSets() {
#ifdef EIGEN_VECTORIZE
  return Eigen::SimdInstructionSetsInUse();
#else
  return "none";
#endif
}

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_diagnostics) {
  emscripten::function("simdInstructionSets", &simdInstructionSets);
  emscripten::function("coreLimits", &coreLimits);
  emscripten::function("coreHeap", &coreHeap);
}
