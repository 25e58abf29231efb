// Internal to skinning/: a glTF as read_skinned_gltf hands it to write_reskinned_glb, through
// SkinnedFile::document. The writer edits the parsed file (gltf_document.h) and needs what the
// reader computed from it: the bind space (which skin maps how into the reference space, each
// joint's bind matrix there), where each node went in the skeleton, and the inverse bind matrices
// the reader took for a skin that had none.
#pragma once

#include <memory>
#include <vector>

#include "skinning/gltf_document.h"

namespace autorig::gltf_detail {

struct ReskinState {
  std::vector<Mat4> to_ref;           // per skin: its mesh (bind) space into the first skin's space
  std::vector<Mat4> joint_bind;       // per skeleton joint: its bind matrix in that reference space
  std::vector<int> skeleton_of_node;  // per node: skeleton index, or -1 for a node that is no joint
  // Per skin without inverseBindMatrices: the ones the reader took (the inverses of the joints'
  // world transforms, column-major floats, 16 a joint), for the writer to write; else empty.
  std::vector<std::vector<float>> repaired_ibm;
};

struct GltfSource {
  std::unique_ptr<Document> document;  // the file as parsed
  ReskinState state;                   // what the reader computed from it
};

}  // namespace autorig::gltf_detail
