# Builds the C++ core twice from the same sources:
#   make wasm    -> js/generated/rigless_core.{mjs,wasm} (Emscripten, for the page, tests and CLI)
#   make native  -> build/native/librigless.a and the native tools in tests/native (g++)
#   make asan    -> the native tests under AddressSanitizer + UBSan
#   make fuzz    -> libFuzzer harnesses of the importers (clang-14), see scripts/fuzz.mjs
# Objects are rebuilt only when a source or header they include changed (-MMD).

SRCS := $(sort $(wildcard src/*/*.cpp))
# The Emscripten bindings (the only Emscripten code): one file per module, conversions in marshal.cpp.
BINDING_SRCS := $(sort $(wildcard bindings/*.cpp))
BUILD := build
INCLUDE := $(BUILD)/include
# ufbx (FBX reader, C): fetched by scripts/fetch_ufbx.mjs into the build tree, compiled as C.
UFBX_DIR := $(BUILD)/third_party/ufbx
# TinyUSDZ 0.9.4 (USD reader, C++, Apache-2.0): fetched by scripts/fetch_tinyusdz.mjs into the
# build tree. Only what the importer links (the objects a native link of import_usd pulls from
# the archive): readers, composition, prims; not the stage converters (sconv-*), physics, the
# command-line parser, images, audio, MaterialX (usdMtlx.cc is its stub without
# TINYUSDZ_USE_USDMTLX), the USDA writer or validation. usdc-writer.cc is kept: built with the
# writers off it is the stub that tinyusdz.cc calls. Warnings off, C++17 without exceptions like ours.
TINYUSDZ_DIR := $(BUILD)/third_party/tinyusdz/src
TINYUSDZ_SRCS := ascii-parser-basetype.cc \
  ascii-parser-entry.cc ascii-parser-props.cc ascii-parser-timesamples-array.cc \
  ascii-parser-timesamples.cc ascii-parser.cc asset-resolution.cc \
  composition.cc composition-reconstruct.cc core/instance-key.cc crate-format.cc \
  crate-reader-arrays.cc crate-reader-paths.cc \
  crate-reader-timesamples.cc crate-reader-values.cc crate-reader.cc enum-handlers.cc hash-util.cc \
  integerCoding.cpp io-util.cc layer.cc linear-algebra.cc lz4-compression.cc lz4/lz4.c \
  parser-timing.cc path-util.cc pprint-ar.cc pprint-enum.cc pprint-geom.cc pprint-light.cc pprint-media.cc \
  pprint-meta.cc pprint-physics.cc pprint-shader.cc pprint-skel.cc pprinter.cc \
  prim-reconstruct-ar.cc prim-reconstruct-media.cc prim-reconstruct-physics.cc \
  prim-reconstruct-shader.cc prim-reconstruct.cc prim-types.cc primvar.cc \
  stage.cc str-util.cc timesamples-inst-array-basic.cc \
  timesamples-inst-array-role.cc timesamples-inst-scalar-role.cc \
  timesamples-pprint.cc timesamples.cc tiny-format.cc tiny-string.cc \
  tinyusdz.cc usdGeom.cc usdLux.cc usdMtlx.cc \
  usda-reader.cc usdc-reader-prim.cc usdc-reader-property.cc usdc-reader-reconstruct.cc \
  usdc-reader.cc usdc-writer.cc value-eval-util.cc value-pprint.cc value-types.cc xform.cc
TINYUSDZ_FLAGS := -std=c++17 -fno-exceptions -w -DNDEBUG -DTINYUSDZ_PRODUCTION_BUILD \
                  -DTINYUSDZ_DISABLE_MODULE_USDA_WRITER -DTINYUSDZ_DISABLE_MODULE_USDC_WRITER -I$(TINYUSDZ_DIR)
tinyusdz_objs = $(patsubst %,$(BUILD)/$(1)/tinyusdz/%.o,$(TINYUSDZ_SRCS))
DEFS := -DTINYGLTF_NO_STB_IMAGE -DTINYGLTF_NO_STB_IMAGE_WRITE -DTINYGLTF_NO_EXTERNAL_IMAGE \
        -DTINYGLTF_NOEXCEPTION -DJSON_NOEXCEPTION -DEIGEN_MPL2_ONLY
# Generated headers are ours: -I, not -isystem, so that -MMD lists them and an edit recompiles.
GENERATED := $(BUILD)/generated
CXXFLAGS_COMMON := -std=c++17 -Wall -Wextra -Wno-unused-parameter -I$(GENERATED) -isystem /usr/include/eigen3 -isystem $(INCLUDE) -isystem $(UFBX_DIR) -isystem $(TINYUSDZ_DIR) $(DEFS)
# ufbx without the parts the importer does not call (subdivision, NURBS tessellation, geometry caches).
UFBX_CFLAGS := -std=c99 -DUFBX_NO_SUBDIVISION -DUFBX_NO_TESSELLATION -DUFBX_NO_GEOMETRY_CACHE

EMXX ?= em++
EMCC ?= emcc
export NODE_PATH := /usr/share/nodejs
# WASM SIMD with Eigen's vector paths on: -msse4.1 makes Emscripten define __SSE*__ and map the SSE
# intrinsics Eigen uses onto WASM SIMD; compat/ holds what Eigen 3.4 needs besides (docs/toolchain.md).
WASM_SIMD := -msimd128 -msse4.1 -isystem compat -include compat/eigen_wasm_simd.h
WASM_FLAGS := $(CXXFLAGS_COMMON) -O3 -fno-exceptions
# SIMD where the tests pass with it: with it on in src/preroll and src/samples the pre-roll tests
# fail (10 of 46 in tests/unit/preroll*.test.mjs), so those, src/io and src/autorig (not verified
# yet) stay scalar. Eigen's fixed-size types have one layout either way (no static alignment on
# wasm32), so the two kinds of object link together.
$(BUILD)/wasm/src/core/%.o: WASM_FLAGS += $(WASM_SIMD)
$(BUILD)/wasm/src/ground/%.o: WASM_FLAGS += $(WASM_SIMD)
$(BUILD)/wasm/src/ik/%.o: WASM_FLAGS += $(WASM_SIMD)
$(BUILD)/wasm/src/terrain/%.o: WASM_FLAGS += $(WASM_SIMD)
$(BUILD)/wasm/bindings/%.o: WASM_FLAGS += $(WASM_SIMD)
WASM_LINK := -O3 -lembind -sMODULARIZE=1 -sEXPORT_ES6=1 -sENVIRONMENT=web,worker -sALLOW_MEMORY_GROWTH=1 \
             -sEXPORT_NAME=createRiglessCore -sINITIAL_MEMORY=33554432 -sTOTAL_STACK=1048576
WASM_OUT := js/generated/rigless_core.mjs

NATIVE_CXX ?= g++
NATIVE_FLAGS := $(CXXFLAGS_COMMON) -O3
ASAN_FLAGS := $(CXXFLAGS_COMMON) -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

NATIVE_DIR := ../tests/native
NATIVE_TOOLS := $(patsubst $(NATIVE_DIR)/%.cpp,$(BUILD)/native/bin/%,$(wildcard $(NATIVE_DIR)/*.cpp))
ASAN_TOOLS := $(patsubst $(NATIVE_DIR)/%.cpp,$(BUILD)/asan/bin/%,$(wildcard $(NATIVE_DIR)/*.cpp))

.PHONY: all wasm native asan clean
all: wasm
wasm: $(WASM_OUT)
native: $(NATIVE_TOOLS)
asan: $(ASAN_TOOLS)

$(UFBX_DIR)/ufbx.h:
	node ../scripts/fetch_ufbx.mjs
$(UFBX_DIR)/ufbx.c: $(UFBX_DIR)/ufbx.h
$(TINYUSDZ_DIR)/tinyusdz.hh:
	node ../scripts/fetch_tinyusdz.mjs
$(addprefix $(TINYUSDZ_DIR)/,$(TINYUSDZ_SRCS)): $(TINYUSDZ_DIR)/tinyusdz.hh
# Our USD importer includes TinyUSDZ's headers: fetched first (order only, so nothing else rebuilds).
$(foreach b,wasm native asan fuzz,$(BUILD)/$(b)/src/io/usd_import%.o): | $(TINYUSDZ_DIR)/tinyusdz.hh

# The C++ side of the parameter table, generated from wasm/js/params/terrain.mjs (the one
# definition). The script rewrites the header only when its text changes, so an edit that leaves
# it as it was (or a newer mtime alone) recompiles nothing.
PARAM_TABLES := $(GENERATED)/rigless/terrain_params_table.h
$(PARAM_TABLES): ../scripts/gen_params.mjs js/params/terrain.mjs
	@node ../scripts/gen_params.mjs $(GENERATED)

$(INCLUDE)/.stamp: $(UFBX_DIR)/ufbx.h
	mkdir -p $(INCLUDE)
	ln -sf /usr/include/tiny_gltf.h $(INCLUDE)/tiny_gltf.h
	ln -sfn /usr/include/nlohmann $(INCLUDE)/nlohmann
	touch $@

$(BUILD)/wasm/%.o: %.cpp $(INCLUDE)/.stamp | $(PARAM_TABLES)
	@mkdir -p $(dir $@)
	$(EMXX) $(WASM_FLAGS) -MMD -MP -c $< -o $@

$(BUILD)/wasm/ufbx.o: $(UFBX_DIR)/ufbx.c
	@mkdir -p $(dir $@)
	$(EMCC) $(UFBX_CFLAGS) -O3 -c $< -o $@

$(BUILD)/wasm/tinyusdz/%.o: $(TINYUSDZ_DIR)/%
	@mkdir -p $(dir $@)
	$(EMXX) $(TINYUSDZ_FLAGS) -Os -c $< -o $@

$(WASM_OUT): $(patsubst %.cpp,$(BUILD)/wasm/%.o,$(SRCS) $(BINDING_SRCS)) $(BUILD)/wasm/ufbx.o $(call tinyusdz_objs,wasm)
	@mkdir -p $(dir $@)
	$(EMXX) $^ $(WASM_LINK) -o $@

$(BUILD)/native/%.o: %.cpp $(INCLUDE)/.stamp | $(PARAM_TABLES)
	@mkdir -p $(dir $@)
	$(NATIVE_CXX) $(NATIVE_FLAGS) -MMD -MP -c $< -o $@

# Archives are made afresh: `ar rcs` on an old one keeps members of deleted sources (a stale
# scaffold gltf.o once shadowed the real export_glb in native tools).
NATIVE_CC ?= gcc
$(BUILD)/native/ufbx.o: $(UFBX_DIR)/ufbx.c
	@mkdir -p $(dir $@)
	$(NATIVE_CC) $(UFBX_CFLAGS) -O2 -c $< -o $@

$(BUILD)/native/tinyusdz/%.o: $(TINYUSDZ_DIR)/%
	@mkdir -p $(dir $@)
	$(NATIVE_CXX) $(TINYUSDZ_FLAGS) -O1 -c $< -o $@

$(BUILD)/native/librigless.a: $(patsubst %.cpp,$(BUILD)/native/%.o,$(SRCS)) $(BUILD)/native/ufbx.o $(call tinyusdz_objs,native)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/native/bin/%: $(NATIVE_DIR)/%.cpp $(BUILD)/native/librigless.a
	@mkdir -p $(dir $@)
	$(NATIVE_CXX) $(NATIVE_FLAGS) -Isrc $^ -o $@

$(BUILD)/asan/%.o: %.cpp $(INCLUDE)/.stamp | $(PARAM_TABLES)
	@mkdir -p $(dir $@)
	$(NATIVE_CXX) $(ASAN_FLAGS) -MMD -MP -c $< -o $@

$(BUILD)/asan/ufbx.o: $(UFBX_DIR)/ufbx.c
	@mkdir -p $(dir $@)
	$(NATIVE_CC) $(UFBX_CFLAGS) -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -c $< -o $@

$(BUILD)/asan/tinyusdz/%.o: $(TINYUSDZ_DIR)/%
	@mkdir -p $(dir $@)
	$(NATIVE_CXX) $(TINYUSDZ_FLAGS) -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -c $< -o $@

$(BUILD)/asan/librigless.a: $(patsubst %.cpp,$(BUILD)/asan/%.o,$(SRCS)) $(BUILD)/asan/ufbx.o $(call tinyusdz_objs,asan)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/asan/bin/%: $(NATIVE_DIR)/%.cpp $(BUILD)/asan/librigless.a
	@mkdir -p $(dir $@)
	$(NATIVE_CXX) $(ASAN_FLAGS) -Isrc $^ -o $@

# make fuzz -> build/fuzz/bin/fuzz_{bvh,obj,glb,fbx}: libFuzzer harnesses of tests/fuzz over the
# importers (src/core + src/io only), under ASan + UBSan; run by scripts/fuzz.mjs (npm run fuzz).
FUZZ_CXX ?= clang++-14
FUZZ_FLAGS := $(CXXFLAGS_COMMON) -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
FUZZ_DIR := ../tests/fuzz
FUZZ_SRCS := $(sort $(wildcard src/core/*.cpp src/io/*.cpp))
FUZZ_TOOLS := $(patsubst $(FUZZ_DIR)/%.cpp,$(BUILD)/fuzz/bin/%,$(wildcard $(FUZZ_DIR)/fuzz_*.cpp))
.PHONY: fuzz
fuzz: $(FUZZ_TOOLS)

$(BUILD)/fuzz/%.o: %.cpp $(INCLUDE)/.stamp | $(PARAM_TABLES)
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

FUZZ_CC ?= clang-14
$(BUILD)/fuzz/ufbx.o: $(UFBX_DIR)/ufbx.c
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(UFBX_CFLAGS) -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -c $< -o $@

$(BUILD)/fuzz/tinyusdz/%.o: $(TINYUSDZ_DIR)/%
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(TINYUSDZ_FLAGS) -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,fuzzer-no-link -c $< -o $@

$(BUILD)/fuzz/librigless_io.a: $(patsubst %.cpp,$(BUILD)/fuzz/%.o,$(FUZZ_SRCS)) $(BUILD)/fuzz/ufbx.o $(call tinyusdz_objs,fuzz)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/fuzz/bin/%: $(FUZZ_DIR)/%.cpp $(FUZZ_DIR)/fuzz_load.h $(BUILD)/fuzz/librigless_io.a
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer -Isrc $< $(BUILD)/fuzz/librigless_io.a -o $@

clean:
	rm -rf $(BUILD) js/generated

-include $(shell find $(BUILD) -path $(BUILD)/third_party -prune -o -name '*.d' -print 2>/dev/null)
