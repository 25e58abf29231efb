// Internal to skinning/: after re-skinning (gltf_write_reskinned.cpp), the removal of what the
// edit replaced and the renumbering of what is left, so that the output never depends on the
// input's weights (a file whose weights were wiped or scrambled re-skins to the same bytes).
//
// The replaced accessors that nothing else references any more are removed, with the bufferViews
// that only they used, and every accessor and bufferView index is renumbered (primitives'
// attributes, indices and morph targets, skins, animation samplers, EXT_mesh_gpu_instancing;
// accessors' and sparse bufferViews, images, and any "bufferView" inside an extension, such as
// KHR_draco_mesh_compression's). The kept input views are laid out in the binary chunk in order;
// bytes that no kept view covers are dropped. Kept views are borrowed from the input, not copied,
// except one that also held a removed accessor (interleaved attributes): it is copied with that
// accessor's elements zeroed. The views the reader unhooked when it decoded Draco streams
// (Document::unhooked_views, gltf_draco.h) are removed too when nothing references them. Everything
// else stays as it was, including accessors and views the input itself left unused (they may
// belong to an extension we do not know). Accessor indices
// inside extensions other than EXT_mesh_gpu_instancing cannot be known, so they are not
// renumbered. A bufferView whose bytes an extension keeps elsewhere (EXT_meshopt_compression) is
// refused.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "skinning/glb_container.h"
#include "skinning/gltf_document.h"

namespace autorig::gltf_detail {

// A JSON value used as an index: a non-negative whole number (the reader accepts 3.0 too).
bool index_of(const json& value, std::size_t& index);

// `out` is `doc`'s JSON after the edit, with new accessors and bufferViews appended. Removes the
// `replaced` accessors of the input that nothing in `out` references any more, and the
// bufferViews that only they used; renumbers every reference; then lays out in `bin` the input's
// kept views in order (borrowed, or copied with the removed accessors' elements zeroed where a
// view holds other data too), setting their buffer to 0 and their byteOffset. The new views are
// the caller's to place after them (place_new_views, gltf_append.h). Throws Error naming `path`.
void remove_replaced_and_lay_out(const Document& doc, json& out,
                                 const std::vector<std::size_t>& replaced, BinaryChunk& bin,
                                 const std::string& path);

}  // namespace autorig::gltf_detail
