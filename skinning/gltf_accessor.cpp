// Accessor decoding for the glTF reader and writer: the component type switched once outside
// the element loop, every byte range checked before it is read, any sub-range of elements
// decodable on its own (the reader decodes big attributes in slices).
#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "framework/error.h"
#include "skinning/gltf_document.h"

namespace autorig::gltf_detail {

int component_size(int type) {
  switch (type) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case kUnsignedInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

const Accessor& accessor(const Document& doc, int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= doc.accessors.size())
    throw Error(doc.path, "", "accessor " + std::to_string(index) + " does not exist");
  return doc.accessors[index];
}

std::string misfit_in_view(int view, std::size_t length, std::size_t offset, std::size_t count,
                           std::size_t element_size, std::size_t stride) {
  if (count == 0) return "";
  const bool fits =
      offset <= length && element_size <= length - offset &&
      (count - 1) <= (length - offset - element_size) / std::max<std::size_t>(stride, 1);
  if (fits) return "";
  return std::to_string(count) + " elements of " + std::to_string(element_size) +
         " bytes (stride " + std::to_string(stride) + ") from byte " + std::to_string(offset) +
         " do not fit in bufferView " + std::to_string(view) + " (" + std::to_string(length) +
         " bytes)";
}

namespace {

// The start of `count` elements of `element_size` bytes, `stride` apart, from byte `offset` of
// bufferView `view`; checked to lie inside the view (which load_document checked to lie inside
// its buffer).
const unsigned char* locate(const Document& doc, const std::string& where, int view,
                            std::size_t offset, std::size_t count, std::size_t element_size,
                            std::size_t stride) {
  const BufferView& bv = doc.buffer_views.at(view);
  const std::string misfit =
      misfit_in_view(view, bv.byte_length, offset, count, element_size, stride);
  if (!misfit.empty()) throw Error(doc.path, where, misfit);
  return doc.buffers[bv.buffer].data + bv.byte_offset + offset;
}

template <class T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

template <class T, class Out, class Convert>
void copy_elements(const unsigned char* base, std::size_t stride, std::size_t count, int components,
                   Out* out, Convert convert) {
  const std::size_t n = components;
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* element = base + i * stride;
    for (std::size_t c = 0; c < n; ++c) out[i * n + c] = convert(load<T>(element + c * sizeof(T)));
  }
}

template <class T>
float as_float(T v, bool normalized) {
  if (!normalized) return static_cast<float>(v);
  if constexpr (std::is_same_v<T, std::uint32_t>)
    return static_cast<float>(static_cast<double>(v) / 4294967295.0);
  else if constexpr (std::is_unsigned_v<T>)
    return static_cast<float>(v) / static_cast<float>(std::numeric_limits<T>::max());
  else
    return std::max(static_cast<float>(v) / static_cast<float>(std::numeric_limits<T>::max()),
                    -1.0f);
}

template <class T>
void copy_floats(const unsigned char* base, std::size_t stride, std::size_t count, int components,
                 float* out, bool normalized) {
  if (normalized)
    copy_elements<T>(base, stride, count, components, out, [](T v) { return as_float(v, true); });
  else
    copy_elements<T>(base, stride, count, components, out, [](T v) { return as_float(v, false); });
}

// Decodes `count` elements at `base` into out, as floats or as unsigned integers.
template <class Out>
void decode_run(const Document& doc, const std::string& where, const unsigned char* base,
                std::size_t stride, std::size_t count, int components, int component_type,
                bool normalized, Out* out) {
  if constexpr (std::is_same_v<Out, float>) {
    switch (component_type) {
      case kFloat:
        copy_elements<float>(base, stride, count, components, out, [](float v) { return v; });
        return;
      case kUnsignedByte:
        copy_floats<std::uint8_t>(base, stride, count, components, out, normalized);
        return;
      case kUnsignedShort:
        copy_floats<std::uint16_t>(base, stride, count, components, out, normalized);
        return;
      case kByte:
        copy_floats<std::int8_t>(base, stride, count, components, out, normalized);
        return;
      case kShort:
        copy_floats<std::int16_t>(base, stride, count, components, out, normalized);
        return;
      case kUnsignedInt:
        copy_floats<std::uint32_t>(base, stride, count, components, out, normalized);
        return;
      default:
        break;
    }
  } else {
    switch (component_type) {
      case kUnsignedByte:
        copy_elements<std::uint8_t>(base, stride, count, components, out,
                                    [](std::uint8_t v) { return std::uint32_t{v}; });
        return;
      case kUnsignedShort:
        copy_elements<std::uint16_t>(base, stride, count, components, out,
                                     [](std::uint16_t v) { return std::uint32_t{v}; });
        return;
      case kUnsignedInt:
        copy_elements<std::uint32_t>(base, stride, count, components, out,
                                     [](std::uint32_t v) { return v; });
        return;
      default:
        throw Error(
            doc.path, where,
            "expected unsigned integer components (UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT)");
    }
  }
  throw Error(doc.path, where, "unknown componentType " + std::to_string(component_type));
}

template <class Out>
void decode(const Document& doc, int index, int components, Out* out, std::size_t first,
            std::size_t count) {
  const Accessor& a = accessor(doc, index);
  const std::string where = pointer("accessors", index);
  const int size = component_size(a.component_type);
  if (a.components != components)
    throw Error(doc.path, where,
                "expected " + std::to_string(components) +
                    " components per element, the accessor has " + std::to_string(a.components));
  if (first > a.count || count > a.count - first)
    throw Error(doc.path, where,
                "the accessor has " + std::to_string(a.count) + " elements, " +
                    std::to_string(first + count) + " are needed");
  const std::size_t element_size = components * size;
  const std::size_t n = components;

  if (a.buffer_view >= 0) {
    const BufferView& bv = doc.buffer_views[a.buffer_view];
    const std::size_t stride = bv.byte_stride ? bv.byte_stride : element_size;
    if (stride < element_size)
      throw Error(doc.path, where,
                  "byteStride " + std::to_string(stride) + " is smaller than an element (" +
                      std::to_string(element_size) + " bytes)");
    if (a.byte_offset % size != 0 || stride % size != 0)
      throw Error(doc.path, where, "the accessor is not aligned to its component size");
    const unsigned char* base =
        locate(doc, where, a.buffer_view, a.byte_offset, a.count, element_size, stride);
    decode_run(doc, where, base + first * stride, stride, count, components, a.component_type,
               a.normalized, out);
  } else {
    std::fill(out, out + count * n, Out{0});  // no bufferView: zeros (then sparse values, if any)
  }

  if (a.sparse) {
    const std::string sparse_where = where + "/sparse";
    const int index_type = a.sparse_indices_type;
    if (index_type != kUnsignedByte && index_type != kUnsignedShort && index_type != kUnsignedInt)
      throw Error(doc.path, sparse_where + "/indices", "sparse indices must be unsigned integers");
    const std::size_t index_size = component_size(index_type);
    const unsigned char* indices =
        locate(doc, sparse_where + "/indices", a.sparse_indices_view, a.sparse_indices_offset,
               a.sparse_count, index_size, index_size);
    const unsigned char* values =
        locate(doc, sparse_where + "/values", a.sparse_values_view, a.sparse_values_offset,
               a.sparse_count, element_size, element_size);
    Out substitute[16];
    for (std::size_t i = 0; i < a.sparse_count; ++i) {
      std::uint32_t at = 0;
      decode_run(doc, sparse_where + "/indices", indices + i * index_size, index_size, 1, 1,
                 index_type, false, &at);
      if (at >= a.count)
        throw Error(doc.path, sparse_where + "/indices",
                    "index " + std::to_string(at) + " is out of range (the accessor has " +
                        std::to_string(a.count) + " elements)");
      if (at < first || at >= first + count) continue;
      decode_run(doc, sparse_where + "/values", values + i * element_size, element_size, 1,
                 components, a.component_type, a.normalized, substitute);
      std::copy_n(substitute, n, out + (at - first) * n);
    }
  }
}

}  // namespace

void decode_floats(const Document& doc, int index, int components, float* out, std::size_t first,
                   std::size_t count) {
  decode(doc, index, components, out, first, count);
}

void decode_uints(const Document& doc, int index, int components, std::uint32_t* out,
                  std::size_t first, std::size_t count) {
  decode(doc, index, components, out, first, count);
}

}  // namespace autorig::gltf_detail
