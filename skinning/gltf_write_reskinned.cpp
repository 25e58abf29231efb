// write_reskinned_glb (gltf_io.h): the input document with new weights, written as GLB through a
// StagedFile (framework/file_io.h), so a failure leaves no file; the binary chunk is streamed from
// where the bytes already are (the input's buffers are not copied, glb_container.h).
//
// Re-skinning edits the input's JSON as it was written (gltf_document.h): each skinned triangle
// primitive gets new JOINTS_0/WEIGHTS_0 accessors (and JOINTS_1/WEIGHTS_1 ... only when a vertex
// has more than 4 influences) in new bufferViews; its old JOINTS_n/WEIGHTS_n are dropped from the
// primitive. A joint that a primitive's skin lacks is appended to that skin, with a new
// inverseBindMatrices accessor holding the old matrices and one in that skin's mesh space per new
// joint. A skin the input left without inverseBindMatrices gets the ones the reader took as its
// bind pose (the joints' world transforms, gltf_read.cpp), so the output displays as skinned.
//
// What the edit replaced is then removed and every index renumbered (gltf_compact.h), so the
// output never depends on the input's weights. The binary chunk holds the kept views in order,
// then the new ones. Input buffers other than the GLB's own (a .gltf's .bin files or data URIs)
// are merged into the one GLB buffer, whose byteLength is the padded chunk length; images
// referenced by a relative URI stay references, valid next to the input.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "framework/error.h"
#include "framework/file_io.h"
#include "skinning/glb_container.h"
#include "skinning/gltf_append.h"
#include "skinning/gltf_compact.h"
#include "skinning/gltf_document.h"
#include "skinning/gltf_io.h"
#include "skinning/gltf_source.h"
#include "skinning/gltf_weights_encode.h"

namespace autorig {

using gltf_detail::add_accessor;
using gltf_detail::add_view;
using gltf_detail::append_matrix;
using gltf_detail::BinaryChunk;
using gltf_detail::Document;
using gltf_detail::json;
using gltf_detail::kFloat;
using gltf_detail::Mat4;
using gltf_detail::NewViews;

namespace {

// Skin-local index of every skeleton joint, per skin (-1: not in the skin), and the skeleton
// joints appended to each skin because its primitives' new weights use them.
struct SkinJoints {
  std::vector<std::vector<int>> local;
  std::vector<std::vector<int>> appended;
};

SkinJoints skin_joints(const Document& doc, const gltf_detail::ReskinState& state,
                       const SkinnedFile& file, const Weights& weights, std::size_t joint_count) {
  const std::size_t skin_count = doc.skins.size();
  SkinJoints out{std::vector<std::vector<int>>(skin_count, std::vector<int>(joint_count, -1)),
                 std::vector<std::vector<int>>(skin_count)};
  std::vector<std::vector<int>>& local = out.local;
  std::vector<std::vector<int>>& appended = out.appended;
  for (std::size_t s = 0; s < skin_count; ++s)
    for (std::size_t k = 0; k < doc.skins[s].joints.size(); ++k) {
      int j = state.skeleton_of_node[doc.skins[s].joints[k]];
      if (local[s][j] < 0) local[s][j] = static_cast<int>(k);
    }
  for (const SkinnedPrimitive& prim : file.primitives) {
    const int s = prim.skin;
    for (std::uint32_t i = weights.start[prim.first_vertex];
         i < weights.start[prim.first_vertex + prim.vertex_count]; ++i) {
      const int j = weights.influences[i].joint;
      if (local[s][j] >= 0) continue;
      local[s][j] = static_cast<int>(doc.skins[s].joints.size() + appended[s].size());
      appended[s].push_back(j);
    }
  }
  return out;
}

// Skin s's inverse bind matrices for its own joints, as the output keeps them: the input's, or
// `repaired` (the ones the reader took for a skin without them), or identities.
std::vector<unsigned char> kept_inverse_binds(const Document& doc, std::size_t s, std::size_t total,
                                              const std::vector<float>& repaired) {
  std::vector<unsigned char> matrices;
  matrices.reserve(total * 64);
  const gltf_detail::Skin& skin = doc.skins[s];
  if (skin.inverse_bind_matrices >= 0) {
    std::vector<float> old(skin.joints.size() * 16);
    gltf_detail::decode_floats(doc, skin.inverse_bind_matrices, 16, old.data(), 0,
                               skin.joints.size());
    const auto* b = reinterpret_cast<const unsigned char*>(old.data());
    matrices.insert(matrices.end(), b, b + skin.joints.size() * 64);
  } else if (repaired.size() == skin.joints.size() * 16) {
    const auto* b = reinterpret_cast<const unsigned char*>(repaired.data());
    matrices.insert(matrices.end(), b, b + repaired.size() * 4);
  } else {
    for (std::size_t k = 0; k < skin.joints.size(); ++k) append_matrix(matrices, Mat4::Identity());
  }
  return matrices;
}

// Appends each skin's new joints to it, and gives a new inverseBindMatrices accessor to a skin
// that gained joints or had none; the accessors replaced are added to `replaced`.
void extend_skins(const Document& doc, const gltf_detail::ReskinState& state,
                  const SkinnedFile& file, const SkinJoints& joints_of, json& out, NewViews& added,
                  std::vector<std::size_t>& replaced, const std::string& path) {
  const std::vector<std::vector<int>>& appended = joints_of.appended;
  for (std::size_t s = 0; s < doc.skins.size(); ++s) {
    const std::size_t total = doc.skins[s].joints.size() + appended[s].size();
    if (total > 65536)
      throw Error(path, gltf_detail::pointer("skins", s), "more than 65536 joints in one skin");
    // A skin without inverseBindMatrices gets the ones the reader took (gltf_read.cpp).
    static const std::vector<float> none;
    const std::vector<float>& repaired =
        s < state.repaired_ibm.size() ? state.repaired_ibm[s] : none;
    if (appended[s].empty() && repaired.empty()) continue;
    std::vector<unsigned char> matrices = kept_inverse_binds(doc, s, total, repaired);
    const gltf_detail::Skin& skin = doc.skins[s];
    json& joints = out["skins"][s]["joints"];
    for (int j : appended[s]) {
      // The joint's bind matrix in this skin's mesh space is inverse(to_ref) * bind; its inverse:
      append_matrix(matrices, state.joint_bind[j].inverse() * state.to_ref[s]);
      joints.push_back(file.joint_node[j]);
    }
    if (skin.inverse_bind_matrices >= 0) replaced.push_back(skin.inverse_bind_matrices);
    int view = add_view(out, added, std::move(matrices), 0);
    out["skins"][s]["inverseBindMatrices"] = add_accessor(out, view, kFloat, total, "MAT4");
  }
}

// New weights per primitive. A mesh used by a second skinned node is copied for that node, so
// each node keeps weights of its own.
void set_primitive_weights(const Document& doc, const SkinnedFile& file, const Weights& weights,
                           const SkinJoints& joints_of, json& out, NewViews& added,
                           std::vector<std::size_t>& replaced) {
  std::vector<int> mesh_owner(doc.meshes.size(), -1);  // the node whose weights the mesh carries
  std::vector<int> mesh_of_node(doc.nodes.size(), -1);
  for (const SkinnedPrimitive& prim : file.primitives) {
    const int node = prim.node;
    auto& owner = mesh_owner[prim.mesh];
    if (mesh_of_node[node] < 0) {
      if (owner < 0 || owner == prim.node) {
        owner = prim.node;
        mesh_of_node[node] = prim.mesh;
      } else {
        out["meshes"].push_back(doc.doc.at("meshes").at(prim.mesh));
        mesh_of_node[node] = static_cast<int>(out["meshes"].size() - 1);
        out["nodes"][node]["mesh"] = mesh_of_node[node];
      }
    }
    const int s = prim.skin;
    bool bytes = doc.skins[s].joints.size() + joints_of.appended[s].size() <= 256;
    json& attributes =
        out["meshes"][mesh_of_node[node]]["primitives"][prim.primitive]["attributes"];
    set_skin_attributes(out, added, attributes,
                        gltf_detail::encode(weights, prim.first_vertex, prim.vertex_count,
                                            joints_of.local[s], bytes),
                        prim.vertex_count, replaced);
  }
}

// The input's buffers become the one GLB buffer (the first buffer's other fields kept).
void set_one_buffer(json& out, const BinaryChunk& bin) {
  json buffer = out.contains("buffers") && out["buffers"].is_array() && !out["buffers"].empty()
                    ? out["buffers"][0]
                    : json::object();
  buffer.erase("uri");
  buffer["byteLength"] = bin.padded_size();
  out["buffers"] = json::array({buffer});
}

}  // namespace

void write_reskinned_glb(const SkinnedFile& file, const Weights& weights, StagedFile& output) {
  const std::string& path = output.path();
  if (!file.document)
    throw Error(path, "",
                "the skinned file has no document to rewrite (it was not read from glTF)");
  const Document& doc = *file.document->document;
  const gltf_detail::ReskinState& state = file.document->state;
  const std::size_t joint_count = file.rig.skeleton.size();
  gltf_detail::check_weights(weights, file.mesh.vertex_count(), joint_count, path);

  json out = doc.doc;
  NewViews added;
  std::vector<std::size_t> replaced;  // input accessors the edit stops using
  if (!out.contains("accessors")) out["accessors"] = json::array();
  if (!out.contains("bufferViews")) out["bufferViews"] = json::array();
  const SkinJoints joints_of = skin_joints(doc, state, file, weights, joint_count);
  extend_skins(doc, state, file, joints_of, out, added, replaced, path);
  set_primitive_weights(doc, file, weights, joints_of, out, added, replaced);

  // The input's buffers become the one GLB buffer, without what the old weights used.
  BinaryChunk bin;
  gltf_detail::remove_replaced_and_lay_out(doc, out, replaced, bin, path);
  gltf_detail::place_new_views(out, added, bin);
  set_one_buffer(out, bin);
  gltf_detail::write_glb(output, out, bin);
}

void write_reskinned_glb(const SkinnedFile& file, const Weights& weights, const std::string& path) {
  StagedFile output(path);
  write_reskinned_glb(file, weights, output);
  output.commit();
}

}  // namespace autorig
