// libFuzzer harness: USD import through TinyUSDZ (USDA text; USDC and USDZ are told by their magic),
// and export + re-import of what loads. Built by `make -C wasm fuzz`.
#include "fuzz_load.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz_load(data, size, "fuzz.usda");
  return 0;
}
