// Included before every WASM source of the SIMD build (-include, see the Makefile).
// clang reports itself as gcc 4.2, so Eigen 3.4 takes it for a gcc older than 6.3 and works around
// that gcc's pmin/pmax bug with x86 inline assembly, which does not compile to WASM. clang has no
// such bug: Eigen is told the compiler is past it, so pmin/pmax use the _mm_min_ps/_mm_max_ps
// intrinsics that Emscripten maps onto WASM SIMD. Eigen's GEBP "+x,m" asm stays off because
// EIGEN_GNUC_AT_LEAST(6,0) still reads clang's own __GNUC__ (4).
#pragma once
#ifdef __cplusplus
#include <Eigen/src/Core/util/Macros.h>
#undef EIGEN_COMP_GNUC
#define EIGEN_COMP_GNUC 63
#endif
