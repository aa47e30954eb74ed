#include "gltf_accessor.h"

#include "../core/limits.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace rigless {

namespace {

Status fail(int index, const std::string& msg) {
  return Status::error("accessor " + std::to_string(index) + ": " + msg);
}

double read_component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_INT: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return normalized ? v / 4294967295.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
}

// Locates `count` elements of `element_size` bytes in buffer view `view_index` starting at
// `offset`; fills the first byte and the stride, or says what is out of bounds.
Status locate(const tinygltf::Model& model, int index, int view_index, size_t offset, size_t count, size_t element_size,
              size_t component_size, const unsigned char*& first, size_t& stride) {
  if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size()))
    return fail(index, "bufferView " + std::to_string(view_index) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  const std::string where = "bufferView " + std::to_string(view_index);
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
    return fail(index, where + " refers to missing buffer " + std::to_string(view.buffer));
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    return fail(index, where + " (bytes " + std::to_string(view.byteOffset) + "+" + std::to_string(view.byteLength) +
                           ") exceeds buffer " + std::to_string(view.buffer) + " of " + std::to_string(data.size()) +
                           " bytes");
  stride = view.byteStride ? view.byteStride : element_size;
  if (stride < element_size || stride % component_size != 0)
    return fail(index, where + " has byteStride " + std::to_string(stride) + " unfit for " +
                           std::to_string(element_size) + "-byte elements");
  if (count == 0) {
    first = nullptr;
    return Status::success();
  }
  const uint64_t need =
      uint64_t(offset) + uint64_t(count - 1) * stride + element_size;  // 64-bit: no overflow in wasm32
  if (need > view.byteLength)
    return fail(index, std::to_string(count) + " elements from byte " + std::to_string(offset) + " need " +
                           std::to_string(need) + " bytes but " + where + " has " + std::to_string(view.byteLength));
  first = data.data() + view.byteOffset + offset;
  return Status::success();
}

}  // namespace

Status read_accessor(const tinygltf::Model& model, int index, int& components, std::vector<double>& out) {
  out.clear();
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    return Status::error("accessor " + std::to_string(index) + " does not exist (the file has " +
                         std::to_string(model.accessors.size()) + ")");
  const tinygltf::Accessor& a = model.accessors[index];
  const int nc = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
  const int cs = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
  if (nc <= 0) return fail(index, "unknown type " + std::to_string(a.type));
  if (cs <= 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
    return fail(index, "unknown componentType " + std::to_string(a.componentType));
  if (components != 0 && components != nc)
    return fail(index, "has " + std::to_string(nc) + " components per element, expected " + std::to_string(components));
  components = nc;
  if (a.count > limits::kAccessorElements)
    return fail(index, "count " + std::to_string(a.count) + " is too large (the limit is " +
                           std::to_string(limits::kAccessorElements) + " elements)");
  const size_t element_size = static_cast<size_t>(nc) * cs;
  // Bounds are checked before allocating, so a hostile count cannot exhaust memory: with a
  // bufferView the data must exist; without one (zeros plus sparse values) the size is capped.
  const unsigned char* p = nullptr;
  size_t stride = 0;
  if (a.bufferView >= 0) {
    Status s = locate(model, index, a.bufferView, a.byteOffset, a.count, element_size, cs, p, stride);
    if (!s) return s;
  } else if (a.count > (size_t(1) << 24) / nc) {
    return fail(index, "count " + std::to_string(a.count) + " is too large for an accessor without a bufferView");
  }
  out.assign(a.count * nc, 0.0);
  if (a.bufferView >= 0) {
    for (size_t i = 0; i < a.count; ++i, p += stride)
      for (int c = 0; c < nc; ++c) out[i * nc + c] = read_component(p + c * cs, a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) {
    const int n = a.sparse.count;
    if (n < 0 || static_cast<size_t>(n) > a.count)
      return fail(index, "sparse count " + std::to_string(n) + " is invalid");
    const int ict = a.sparse.indices.componentType;
    const int ics = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(ict));
    if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      return fail(index, "sparse indices have invalid componentType " + std::to_string(ict));
    const unsigned char* ip = nullptr;
    const unsigned char* vp = nullptr;
    size_t istride = 0, vstride = 0;
    Status s = locate(model, index, a.sparse.indices.bufferView,
                      static_cast<size_t>(std::max(0, a.sparse.indices.byteOffset)), n, ics, ics, ip, istride);
    if (!s) return Status::error(s.message + " (sparse indices)");
    s = locate(model, index, a.sparse.values.bufferView, static_cast<size_t>(std::max(0, a.sparse.values.byteOffset)),
               n, element_size, cs, vp, vstride);
    if (!s) return Status::error(s.message + " (sparse values)");
    // Sparse index and value views are tightly packed by definition.
    for (int k = 0; k < n; ++k) {
      const double target = read_component(ip + static_cast<size_t>(k) * ics, ict, false);
      if (target >= static_cast<double>(a.count))
        return fail(index, "sparse index " + std::to_string(k) + " = " + std::to_string(static_cast<uint64_t>(target)) +
                               " is out of range of " + std::to_string(a.count) + " elements");
      const size_t t = static_cast<size_t>(target);
      for (int c = 0; c < nc; ++c)
        out[t * nc + c] =
            read_component(vp + static_cast<size_t>(k) * element_size + c * cs, a.componentType, a.normalized);
    }
  }
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i])) return fail(index, "element " + std::to_string(i / nc) + " is not finite");
  return Status::success();
}

Status read_accessor(const tinygltf::Model& model, int index, int components, std::vector<double>& out,
                     const char* what) {
  int nc = components;
  Status s = read_accessor(model, index, nc, out);
  if (!s) return Status::error(std::string(what) + ": " + s.message);
  return s;
}

}  // namespace rigless
