// Internal to skinning/: Draco-compressed geometry (KHR_draco_mesh_compression) in a glTF being
// re-skinned, decoded with Google's Draco library (Debian libdraco-dev) into plain accessors.
//
// The primitives decoded are the ones read_skinned_gltf reads: triangle primitives of meshes that
// a node with a skin uses. For each, its Draco stream is decoded and every attribute that the
// extension's "attributes" names (POSITION, NORMAL, TEXCOORD_n, JOINTS_n, WEIGHTS_n ...) becomes
// the data of the accessor the primitive names for it, in that accessor's componentType, with its
// min and max set to what was decoded; so do the indices. The decoded bytes live in one new buffer
// of the Document, in new bufferViews (vertex attributes padded to 4 bytes an element); the
// primitive loses the extension, and so do extensionsUsed and extensionsRequired once no primitive
// uses it. The bufferViews the decoding stopped using (the Draco streams, and any uncompressed
// fallback the accessors had) are listed in Document::unhooked_views, for the writer to drop when
// nothing else uses them. The rest of the reader and the writer then see an uncompressed file, and
// the re-skinned output is one: valid wherever glTF 2.0 is, at the size of its decoded geometry.
// Draco primitives of other meshes are left compressed, as they were.
//
// A broken stream, or one that does not match its accessors (counts, components, a missing
// attribute id), is an Error naming the primitive.
#pragma once

#include "skinning/gltf_document.h"

namespace autorig::gltf_detail {

void decode_draco_primitives(Document& doc);

}  // namespace autorig::gltf_detail
