// Removing what re-skinning replaced, renumbering, and laying out the kept views
// (gltf_compact.h).
#include "skinning/gltf_compact.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "framework/error.h"
#include "skinning/big_arrays.h"

namespace autorig::gltf_detail {

bool index_of(const json& value, std::size_t& index) {
  if (value.is_number_unsigned()) {
    index = value.get<std::size_t>();
    return true;
  }
  if (value.is_number_integer() && value.get<long long>() >= 0) {
    index = value.get<long long>();
    return true;
  }
  if (value.is_number_float()) {
    const double d = value.get<double>();
    if (d >= 0 && d < 9.0e15 && d == std::floor(d)) {
      index = static_cast<std::size_t>(d);
      return true;
    }
  }
  return false;
}

namespace {

json* member(json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

template <class Visit>
void each_element(json* array, Visit&& visit) {
  if (array && array->is_array())
    for (json& element : *array) visit(element);
}

template <class Visit>
void each_member_value(json* object, Visit&& visit) {
  if (object && object->is_object())
    for (json& value : *object) visit(value);
}

// Calls visit(value) at every accessor index of the document: primitives' attributes, indices and
// morph targets, skins' inverseBindMatrices, animation samplers' input and output, and
// EXT_mesh_gpu_instancing's node attributes (the one extension of the registry that names
// accessors; KHR_draco_mesh_compression's attributes are Draco ids, not accessors).
template <class Visit>
void for_each_accessor_reference(json& doc, Visit&& visit) {
  each_element(member(doc, "meshes"), [&](json& mesh) {
    each_element(member(mesh, "primitives"), [&](json& primitive) {
      each_member_value(member(primitive, "attributes"), visit);
      if (json* indices = member(primitive, "indices")) visit(*indices);
      each_element(member(primitive, "targets"),
                   [&](json& target) { each_member_value(&target, visit); });
    });
  });
  each_element(member(doc, "skins"), [&](json& skin) {
    if (json* matrices = member(skin, "inverseBindMatrices")) visit(*matrices);
  });
  each_element(member(doc, "animations"), [&](json& animation) {
    each_element(member(animation, "samplers"), [&](json& sampler) {
      for (const char* key : {"input", "output"})
        if (json* index = member(sampler, key)) visit(*index);
    });
  });
  each_element(member(doc, "nodes"), [&](json& node) {
    json* extensions = member(node, "extensions");
    json* instancing = extensions ? member(*extensions, "EXT_mesh_gpu_instancing") : nullptr;
    each_member_value(instancing ? member(*instancing, "attributes") : nullptr, visit);
  });
}

// Calls visit(value) at every "bufferView" key inside an "extensions" object below `value`;
// extras are the application's and never read.
template <class Visit>
void visit_extension_views(json& value, bool in_extension, Visit& visit) {
  if (value.is_array()) {
    for (json& element : value) visit_extension_views(element, in_extension, visit);
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      if (it.key() == "extras") continue;
      if (in_extension && it.key() == "bufferView")
        visit(it.value());
      else
        visit_extension_views(it.value(), in_extension || it.key() == "extensions", visit);
    }
  }
}

// Calls visit(value) at every bufferView index: accessors' and their sparse indices' and values',
// images', and any "bufferView" in an extension.
template <class Visit>
void for_each_view_reference(json& doc, Visit&& visit) {
  each_element(member(doc, "accessors"), [&](json& accessor) {
    if (json* view = member(accessor, "bufferView")) visit(*view);
    if (json* sparse = member(accessor, "sparse"))
      for (const char* part : {"indices", "values"})
        if (json* of = member(*sparse, part))
          if (json* view = member(*of, "bufferView")) visit(*view);
  });
  each_element(member(doc, "images"), [&](json& image) {
    if (json* view = member(image, "bufferView")) visit(*view);
  });
  visit_extension_views(doc, false, visit);
}

// How many references each of `count` indices has.
template <class ForEach>
std::vector<std::size_t> reference_counts(json& doc, std::size_t count, ForEach for_each) {
  std::vector<std::size_t> refs(count, 0);
  for_each(doc, [&](json& value) {
    std::size_t i = 0;
    if (index_of(value, i) && i < count) ++refs[i];
  });
  return refs;
}

// Removes the entries of doc[key] marked in `removed` and renumbers the references to the others.
// An index that was out of range stays as it was (and out of range).
template <class ForEach>
void remove_and_renumber(json& doc, const char* key, const std::vector<bool>& removed,
                         ForEach for_each) {
  std::vector<std::size_t> renumbered(removed.size());
  json kept = json::array();
  json& array = doc[key];
  for (std::size_t i = 0; i < removed.size(); ++i) {
    renumbered[i] = kept.size();
    if (!removed[i]) kept.push_back(std::move(array[i]));
  }
  array = std::move(kept);
  for_each(doc, [&](json& value) {
    std::size_t i = 0;
    if (index_of(value, i) && i < removed.size()) value = renumbered[i];
  });
}

// Bytes of one element of accessor `a`, matrix columns padded to 4 bytes as the spec lays them out.
std::size_t element_size(const Document& doc, std::size_t a) {
  const Accessor& accessor = doc.accessors[a];
  const std::size_t size = component_size(accessor.component_type);  // load_document checked it
  const json& type = doc.doc.at("accessors").at(a).at("type");
  const int rows = type == "MAT2" ? 2 : type == "MAT3" ? 3 : type == "MAT4" ? 4 : 0;
  if (rows == 0) return accessor.components * size;
  const std::size_t r = rows;
  return r * ((r * size + 3) & ~std::size_t{3});
}

// Bytes of a bufferView that an accessor uses: `count` elements of `size` bytes, `stride` apart.
struct Elements {
  std::size_t offset, stride, size, count;
};

// What accessor `a` of the input uses of its bufferView `view`: its elements, sparse indices and
// sparse values, each in the view.
std::vector<Elements> elements_in_view(const Document& doc, std::size_t a, int view) {
  const Accessor& accessor = doc.accessors[a];
  std::vector<Elements> out;
  const std::size_t element = element_size(doc, a);
  if (accessor.buffer_view == view) {
    const std::size_t stride = doc.buffer_views[view].byte_stride;
    out.push_back({accessor.byte_offset, stride ? stride : element, element, accessor.count});
  }
  if (accessor.sparse && accessor.sparse_indices_view == view) {
    // The sparse indices' type is not checked by load_document: an unknown one counts as 4 bytes.
    const int known = component_size(accessor.sparse_indices_type);
    const std::size_t size = known ? known : 4;
    out.push_back({accessor.sparse_indices_offset, size, size, accessor.sparse_count});
  }
  if (accessor.sparse && accessor.sparse_values_view == view)
    out.push_back({accessor.sparse_values_offset, element, element, accessor.sparse_count});
  return out;
}

// Calls copy(at, size) for each element of `elements`, clipped to a view of `length` bytes.
template <class Copy>
void each_element_range(const Elements& elements, std::size_t length, Copy&& copy) {
  for (std::size_t i = 0; i < elements.count; ++i) {
    const std::size_t at = elements.offset + i * elements.stride;
    if (at >= length) break;
    copy(at, std::min(elements.size, length - at));
  }
}

// A view whose bytes an extension keeps elsewhere in a buffer (EXT_meshopt_compression) would
// lose them: only the views' own bytes are laid out.
void refuse_views_kept_elsewhere(const Document& doc, json& out, const std::string& path) {
  for (std::size_t v = 0; v < doc.buffer_views.size(); ++v) {
    json* extensions = member(out["bufferViews"][v], "extensions");
    if (extensions && extensions->is_object())
      for (auto it = extensions->begin(); it != extensions->end(); ++it)
        if (member(it.value(), "buffer"))
          throw Error(
              path, pointer("bufferViews", v) + "/extensions/" + it.key(),
              "re-skinning a file with " + it.key() + " is not supported; export without it");
  }
}

// The `replaced` input accessors that nothing in `out` references any more, by accessor.
std::vector<bool> unreferenced_accessors(const Document& doc, json& out,
                                         const std::vector<std::size_t>& replaced) {
  const std::size_t input_accessors = doc.accessors.size();
  std::vector<std::size_t> accessor_refs =
      reference_counts(out, out["accessors"].size(),
                       [](json& d, auto&& visit) { for_each_accessor_reference(d, visit); });
  std::vector<bool> removed_accessor(out["accessors"].size(), false);
  for (std::size_t a : replaced)
    if (a < input_accessors && accessor_refs[a] == 0) removed_accessor[a] = true;
  return removed_accessor;
}

// How the input's accessors use the views: the input accessors on each input view, whether a
// removed one is among them, and how many references the kept ones make to it.
struct ViewUse {
  std::vector<std::vector<std::size_t>> accessors_on;
  std::vector<bool> used_by_removed;
  std::vector<std::size_t> kept_accessor_refs;
};

ViewUse view_use(const Document& doc, std::size_t view_count,
                 const std::vector<bool>& removed_accessor) {
  ViewUse use;
  use.accessors_on.resize(doc.buffer_views.size());
  use.used_by_removed.assign(view_count, false);
  use.kept_accessor_refs.assign(view_count, 0);
  for (std::size_t a = 0; a < doc.accessors.size(); ++a) {
    const Accessor& accessor = doc.accessors[a];
    for (int view : {accessor.buffer_view, accessor.sparse ? accessor.sparse_indices_view : -1,
                     accessor.sparse ? accessor.sparse_values_view : -1}) {
      if (view < 0) continue;
      std::vector<std::size_t>& on = use.accessors_on[view];
      if (on.empty() || on.back() != a) on.push_back(a);
      if (removed_accessor[a])
        use.used_by_removed[view] = true;
      else
        ++use.kept_accessor_refs[view];
    }
  }
  return use;
}

// What becomes of the input views a removed accessor used, once the accessors are removed: a
// view nothing references any more is removed; one that only kept accessors reference besides is
// scrubbed (kept, with the removed accessor's bytes zeroed); else an image or an extension has
// it all, and it stays as it is.
struct ViewFate {
  std::vector<bool> removed, scrubbed;
};

// The views the reader unhooked (decoded Draco streams, gltf_draco.h) are removed likewise when
// nothing references them.
template <class ForEach>
ViewFate view_fate(const Document& doc, json& out, const ViewUse& use,
                   ForEach each_view_reference) {
  const std::size_t input_views = doc.buffer_views.size();
  std::vector<std::size_t> view_refs =
      reference_counts(out, out["bufferViews"].size(), each_view_reference);
  ViewFate fate{std::vector<bool>(out["bufferViews"].size(), false),
                std::vector<bool>(input_views, false)};
  std::vector<bool> unhooked(input_views, false);
  for (std::size_t v : doc.unhooked_views)
    if (v < input_views) unhooked[v] = true;
  for (std::size_t v = 0; v < input_views; ++v) {
    if (!use.used_by_removed[v] && !unhooked[v]) continue;
    if (view_refs[v] == 0)
      fate.removed[v] = true;
    else if (use.used_by_removed[v] && view_refs[v] == use.kept_accessor_refs[v])
      fate.scrubbed[v] = true;
  }
  return fate;
}

// A copy of input view `v` with what the removed accessors used zeroed, then what the kept ones
// use restored (they may alias).
std::vector<unsigned char> scrubbed_copy(const Document& doc, std::size_t v,
                                         const std::vector<std::size_t>& accessors_on,
                                         const std::vector<bool>& removed_accessor) {
  const BufferView& view = doc.buffer_views[v];
  const unsigned char* source = doc.buffers[view.buffer].data + view.byte_offset;
  std::vector<unsigned char> copy;
  reserve_big(copy, view.byte_length);
  copy.assign(source, source + view.byte_length);
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t a : accessors_on) {
      if (removed_accessor[a] != (pass == 0)) continue;
      for (const Elements& elements : elements_in_view(doc, a, static_cast<int>(v)))
        each_element_range(elements, view.byte_length, [&](std::size_t at, std::size_t size) {
          if (pass == 0)
            std::memset(copy.data() + at, 0, size);
          else
            std::memcpy(copy.data() + at, source + at, size);
        });
    }
  return copy;
}

}  // namespace

void remove_replaced_and_lay_out(const Document& doc, json& out,
                                 const std::vector<std::size_t>& replaced, BinaryChunk& bin,
                                 const std::string& path) {
  refuse_views_kept_elsewhere(doc, out, path);
  const std::vector<bool> removed_accessor = unreferenced_accessors(doc, out, replaced);
  const std::size_t input_views = doc.buffer_views.size();
  const ViewUse use = view_use(doc, out["bufferViews"].size(), removed_accessor);
  remove_and_renumber(out, "accessors", removed_accessor,
                      [](json& d, auto&& visit) { for_each_accessor_reference(d, visit); });
  auto each_view_reference = [](json& d, auto&& visit) { for_each_view_reference(d, visit); };
  const ViewFate fate = view_fate(doc, out, use, each_view_reference);

  // The kept input views, in order.
  json& views = out["bufferViews"];
  for (std::size_t v = 0; v < input_views; ++v) {
    if (fate.removed[v]) continue;
    const BufferView& view = doc.buffer_views[v];
    views[v]["buffer"] = 0;
    views[v]["byteOffset"] =
        fate.scrubbed[v]
            ? bin.own(scrubbed_copy(doc, v, use.accessors_on[v], removed_accessor))
            : bin.borrow(doc.buffers[view.buffer].data + view.byte_offset, view.byte_length);
  }
  remove_and_renumber(out, "bufferViews", fate.removed, each_view_reference);
}

}  // namespace autorig::gltf_detail
