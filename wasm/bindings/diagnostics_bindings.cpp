// Diagnostics for the CLI, the page and the tests: the input limits of src/core/limits.h and the
// heap in use (dlmalloc's mallinfo, for leak tests).
#include <emscripten/bind.h>
#include <malloc.h>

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

}  // namespace

EMSCRIPTEN_BINDINGS(rigless_diagnostics) {
  emscripten::function("coreLimits", &coreLimits);
  emscripten::function("coreHeap", &coreHeap);
}
