// read_skinned_fbx: a skinned FBX through Assimp, into the SkinnedFile the glTF reader makes, in
// the same bind space:
// - the reference space is the first skinned mesh's own (node-local) space, as glTF's is the first
//   skin's; another skinned mesh is brought into it through the first bone it shares with a mesh
//   already placed (its offset matrix against that mesh's), or, sharing none, through the node
//   transforms (with a warning);
// - joints: the union of the meshes' bones by node, mesh by mesh in the hierarchy's order; a
//   joint's bind matrix is the inverse of its offset matrix in the first mesh that lists it,
//   mapped into the reference space; parents are the nearest ancestor node that is a joint; names
//   the node names;
// - the mesh: every skinned mesh and every unskinned mesh hung under a joint, node by node (depth
//   first); an unskinned mesh is placed by its joint's bind matrix and the node transforms from the
//   joint down to it, and is rigidly bound to that joint in the answer key;
// - one object per node: Assimp splits an FBX geometry by material into several meshes of one node,
//   and those are one object for welding, as a glTF mesh's primitives are.
// Post-processing is Triangulate and JoinIdenticalVertices only (see docs/rigid-skinning.md, "FBX
// input"): Assimp's FBX importer emits one vertex per polygon corner, and joining corners equal in
// every attribute gives back the file's vertices split at seams, as a glTF exporter writes them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/input_limits.h"
#include "skinning/answer_key.h"
#include "skinning/big_arrays.h"
#include "skinning/fbx_records.h"
#include "skinning/gltf_io.h"
#include "skinning/skinned_read_detail.h"
#include "skinning/skinned_skeleton.h"

// Debian's Assimp is built with its assertions on (ASSIMP_BUILD_DEBUG), and a failed one aborts
// the process: a corrupt FBX whose skin cluster names a control point the mesh lacks would kill
// autorig in FBXConverter. This definition takes the place of the library's own (the executable's
// symbol wins at dynamic link time) and turns the failed check into the exception Assimp's
// importers already catch, so the file is refused with an error like any other broken one.
namespace autorig::fbx_detail {
thread_local std::string failed_check;  // the last failed check's text, for the error message
}  // namespace autorig::fbx_detail

namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char* file, int line) {
  autorig::fbx_detail::failed_check = std::string("Assimp's check '") + expression + "' failed (" +
                                      file + ":" + std::to_string(line) + ")";
  throw std::runtime_error(autorig::fbx_detail::failed_check);
}
}  // namespace Assimp

namespace autorig {

namespace {

using skinned_read_detail::inverse_or_throw;
using skinned_read_detail::list_names;
using skinned_read_detail::SkinBinds;
using skinned_read_detail::UnitedJoints;

using Mat4 = Eigen::Matrix4d;

// A vertex's weights (their sum in double) further than this from 1 are reported. FBX has no
// validator to follow: this is a float weight's precision with room for a few (the glTF reader
// uses the Khronos validator's tolerance instead).
constexpr double weight_sum_tolerance = 1e-6;

constexpr std::string_view binary_magic{"Kaydara FBX Binary  \0", 21};
// A binary FBX ends with a footer whose last 16 bytes are these (the FBX SDK, Blender and Assimp
// write them); a file cut anywhere, even in the footer that Assimp does not need, lacks them.
constexpr std::string_view binary_footer{
    "\xf8\x5a\x8c\x6a\xde\xf5\xd9\x7e\xec\xe9\x0c\xe3\x75\x8f\x29\x0b", 16};

// Binary FBX opens with its magic; ASCII FBX has no magic, but every exporter writes the
// FBXHeaderExtension section (and usually a "; FBX" comment) at the top.
bool looks_like_fbx(std::string_view bytes, bool binary) {
  if (binary) return true;
  std::string_view head = bytes.substr(0, 4096);
  if (head.find('\0') != std::string_view::npos) return false;
  return head.find("FBXHeaderExtension") != std::string_view::npos || head.rfind("; FBX", 0) == 0;
}

// Refuses what is no FBX, and a binary FBX (`binary`: it opens with the magic) cut short.
void check_fbx_bytes(const std::string& bytes, bool binary, const std::string& path) {
  if (!looks_like_fbx(bytes, binary))
    throw Error(path, "",
                "not an FBX file: expected a binary FBX (starting \"Kaydara FBX Binary\") or an "
                "ASCII FBX (with an FBXHeaderExtension)");
  if (binary &&
      (bytes.size() < binary_magic.size() + binary_footer.size() ||
       std::string_view(bytes).substr(bytes.size() - binary_footer.size()) != binary_footer))
    throw Error(path, "",
                "the FBX cannot be read: it is truncated (a binary FBX ends with its footer, and "
                "these " +
                    std::to_string(bytes.size()) + " bytes do not)");
}

// A name as the file spells it: the key that ties a bone to its node.
std::string raw_name(const aiString& s) {
  return std::string(s.data, s.length);
}

// A name as autorig shows and writes it: FBX strings are bytes, and one that is not UTF-8 would
// break every JSON and glTF output, so each byte that is no part of a UTF-8 sequence becomes
// U+FFFD (docs/architecture.md, "Input limits").
std::string name_of(const aiString& s) {
  return valid_utf8(raw_name(s));
}

// Debian's Assimp 5.2 gives the clusters of two bones of one name the same aiBone (its converter
// keys bones by name), then frees it twice (Assimp issue 5085): its own check of repeated bone
// names deletes the scene that way, and so would the importer. Each repeated pointer is cleared
// (so that every bone is freed once) and the file refused, before any post-processing step runs.
void refuse_repeated_bones(const aiScene& scene, const std::string& path) {
  std::unordered_set<const aiBone*> seen;
  std::string repeated, mesh_name;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      if (!mesh.mBones[b] || seen.insert(mesh.mBones[b]).second) continue;
      if (repeated.empty()) {
        repeated = name_of(mesh.mBones[b]->mName);
        mesh_name = name_of(mesh.mName);
      }
      mesh.mBones[b] = nullptr;
    }
  }
  if (!repeated.empty())
    throw Error(path, "mesh '" + mesh_name + "'",
                "two bones are named '" + repeated +
                    "': the FBX's bone (LimbNode) names must be unique; rename one");
}

// The scene as Assimp reads it (owned by `importer`), or an Error saying why not.
const aiScene* import_scene(Assimp::Importer& importer, const std::string& bytes,
                            const std::string& path) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);  // no $AssimpFbx$ nodes
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_CAMERAS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_LIGHTS, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_READ_TEXTURES, false);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_REMOVE_EMPTY_BONES, false);  // keep every bone listed
  const unsigned flags =
      aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  fbx_detail::failed_check.clear();
  try {
    // Read first, the steps (the check of the scene first) once its repeated bones are cleared.
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, "fbx");
    // Assimp marks a scene without meshes incomplete: say what is missing rather than "corrupt".
    if (scene && scene->mRootNode && scene->mNumMeshes == 0)
      throw Error(path, "", "the FBX has no mesh: expected a skinned mesh");
    if (scene) {
      refuse_repeated_bones(*scene, path);
      scene = importer.ApplyPostProcessing(flags);
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path, "", std::string("the FBX cannot be read: ") + e.what());
  }
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string why =
        fbx_detail::failed_check.empty() ? importer.GetErrorString() : fbx_detail::failed_check;
    throw Error(path, "",
                "the FBX cannot be read (truncated or corrupt?)" + (why.empty() ? "" : ": " + why));
  }
  return scene;
}

Mat4 to_eigen(const aiMatrix4x4& m) {
  Mat4 out;
  const ai_real* rows[4] = {&m.a1, &m.b1, &m.c1, &m.d1};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = static_cast<double>(rows[r][c]);
  return out;
}

// The hierarchy flattened depth first, parents before children.
struct NodeTable {
  std::vector<const aiNode*> node;
  std::vector<int> parent;
  std::vector<Mat4> global;                      // the node's transform to the scene root
  std::unordered_map<std::string, int> by_name;  // the first node of each raw name
  std::unordered_map<const aiNode*, int> index;
};

NodeTable flatten(const aiNode* root, const std::string& path) {
  NodeTable t;
  std::vector<std::pair<const aiNode*, int>> stack{{root, -1}};
  while (!stack.empty()) {
    auto [n, parent] = stack.back();
    stack.pop_back();
    if (!n || t.index.count(n))
      throw Error(path, "", "the node hierarchy is broken (a cycle or an empty node)");
    const int i = static_cast<int>(t.node.size());
    t.node.push_back(n);
    t.parent.push_back(parent);
    Mat4 local = to_eigen(n->mTransformation);
    t.global.push_back(parent >= 0 ? Mat4(t.global[parent] * local) : local);
    t.by_name.emplace(raw_name(n->mName), i);
    t.index.emplace(n, i);
    for (unsigned c = n->mNumChildren; c-- > 0;) stack.emplace_back(n->mChildren[c], i);
  }
  return t;
}

struct Part {
  int node;        // in NodeTable
  unsigned mesh;   // in aiScene::mMeshes
  int skin = -1;   // a skinned part: its place among the skinned parts (its SkinBinds)
  int joint = -1;  // an unskinned part: the joint it hangs under (skeleton index)
  Mat4 to_ref = Mat4::Identity();
  bool skinned() const { return skin >= 0; }
};

// What the steps after the skeleton need of the file.
struct FbxScene {
  const aiScene* scene;
  NodeTable nodes;
  std::string path;
  std::string mesh_where(unsigned m) const {
    return "mesh " + std::to_string(m) + " '" + name_of(scene->mMeshes[m]->mName) + "'";
  }
};

std::size_t triangle_count(const aiMesh& m) {
  std::size_t n = 0;
  for (unsigned f = 0; f < m.mNumFaces; ++f) n += m.mFaces[f].mNumIndices == 3;
  return n;
}

// Every mesh instance, node by node; the skinned ones numbered in that order.
std::vector<Part> mesh_parts(const FbxScene& fbx) {
  std::vector<Part> parts;
  int skinned = 0;
  for (std::size_t n = 0; n < fbx.nodes.node.size(); ++n)
    for (unsigned k = 0; k < fbx.nodes.node[n]->mNumMeshes; ++k) {
      const unsigned m = fbx.nodes.node[n]->mMeshes[k];
      if (m >= fbx.scene->mNumMeshes)
        throw Error(fbx.path, "", "a node uses a mesh that does not exist");
      parts.push_back({static_cast<int>(n), m});
      if (fbx.scene->mMeshes[m]->mNumBones > 0) parts.back().skin = skinned++;
    }
  if (skinned == 0)
    throw Error(fbx.path, "",
                "the FBX has no bones (no mesh is skinned): expected a skinned mesh to re-skin");
  return parts;
}

// Each skinned mesh's bones: their nodes and bind matrices in that mesh's space (a node listed
// twice keeps its first).
std::vector<SkinBinds> read_bone_binds(const FbxScene& fbx, const std::vector<Part>& parts) {
  std::vector<SkinBinds> skins;
  for (const Part& part : parts) {
    if (!part.skinned()) continue;
    const aiMesh& m = *fbx.scene->mMeshes[part.mesh];
    SkinBinds& binds = skins.emplace_back();
    binds.where = fbx.mesh_where(part.mesh);
    for (unsigned b = 0; b < m.mNumBones; ++b) {
      const std::string bone = name_of(m.mBones[b]->mName);
      auto found = fbx.nodes.by_name.find(raw_name(m.mBones[b]->mName));
      if (found == fbx.nodes.by_name.end())
        throw Error(fbx.path, binds.where, "bone '" + bone + "' has no node in the hierarchy");
      binds.joint_nodes.push_back(found->second);
      binds.bind.emplace(found->second,
                         inverse_or_throw(to_eigen(m.mBones[b]->mOffsetMatrix), fbx.path,
                                          binds.where + " bone '" + bone + "'"));
    }
  }
  return skins;
}

// Every skinned part's to_ref: through a shared bone where there is one, else through the node
// transforms (with a warning). Returns them per skin.
std::vector<Mat4> align_meshes(const FbxScene& fbx, const std::vector<SkinBinds>& skins,
                               std::vector<Part>& parts, SkinnedFile& out) {
  const skinned_read_detail::SkinAlignment alignment =
      skinned_read_detail::align_skins(skins, fbx.path);
  std::vector<Mat4> to_ref = alignment.to_ref;
  const Part& first =
      *std::find_if(parts.begin(), parts.end(), [](const Part& p) { return p.skinned(); });
  const Mat4 ref_from_scene =
      inverse_or_throw(fbx.nodes.global[first.node], fbx.path,
                       "node '" + name_of(fbx.nodes.node[first.node]->mName) + "'");
  for (Part& part : parts) {
    if (!part.skinned()) continue;
    if (!alignment.aligned[part.skin]) {
      to_ref[part.skin] = ref_from_scene * fbx.nodes.global[part.node];
      out.warnings.push_back(fbx.mesh_where(part.mesh) +
                             " shares no bone with the first skinned mesh: placed by its node's "
                             "transform");
    }
    part.to_ref = to_ref[part.skin];
  }
  return to_ref;
}

// The skeleton: the union of the bones by node, in mesh order, parents first.
JointsAsRig read_skeleton(const FbxScene& fbx, const UnitedJoints& joints, SkinnedFile& out) {
  std::vector<std::string> node_names;
  for (const aiNode* node : fbx.nodes.node) node_names.push_back(name_of(node->mName));
  for (const int node : joints.nodes)
    if (node_names[node].size() > max_name_bytes)
      throw Error(fbx.path, "",
                  "bone '" + valid_utf8(node_names[node].substr(0, 40)) + "...' has a name of " +
                      std::to_string(node_names[node].size()) + " bytes; a name is at most " +
                      std::to_string(max_name_bytes));
  JointsAsRig built = skinned_read_detail::rig_of_joints(
      joints, node_names, std::filesystem::path(fbx.path).stem().string(), fbx.path);
  out.rig = built.rig;
  out.joint_node.resize(joints.nodes.size());
  for (std::size_t index = 0; index < joints.nodes.size(); ++index)
    out.joint_node[index] = joints.nodes[built.input_of[index]];
  std::vector<std::string> renamed;
  for (const RenamedJoint& r : built.renamed)
    renamed.push_back("'" + r.name + "' as '" + r.unique + "'");
  if (!renamed.empty()) out.warnings.push_back("joint names made unique: " + list_names(renamed));
  return built;
}

// The parts the mesh keeps: the skinned ones, and the unskinned ones under a joint, each placed
// rigidly on the nearest joint above it; the others are left out with a warning.
std::vector<Part> hang_unskinned_parts(const FbxScene& fbx, std::vector<Part> parts,
                                       const UnitedJoints& joints, const JointsAsRig& built,
                                       SkinnedFile& out) {
  std::vector<std::string> left_out;
  std::vector<Part> kept;
  for (Part& part : parts) {
    if (!part.skinned()) {
      int above = part.node;  // the nearest ancestor-or-self node that is a joint
      while (above >= 0 && joints.of_node[above] < 0) above = fbx.nodes.parent[above];
      if (above < 0) {
        left_out.push_back(name_of(fbx.scene->mMeshes[part.mesh]->mName));
        continue;
      }
      const int u = joints.of_node[above];
      part.joint = built.skeleton_of[u];
      part.to_ref = joints.bind[u] *
                    inverse_or_throw(fbx.nodes.global[above], fbx.path,
                                     "node '" + out.rig.skeleton[part.joint].id + "'") *
                    fbx.nodes.global[part.node];
    }
    kept.push_back(part);
  }
  if (!left_out.empty())
    out.warnings.push_back(std::to_string(left_out.size()) +
                           " unskinned meshes under no bone left out: " + list_names(left_out));
  return kept;
}

// The mesh's and the answer key's arrays, each allocated once for every part.
void allocate(const FbxScene& fbx, const std::vector<Part>& kept, SkinnedFile& out) {
  std::size_t total_vertices = 0, total_triangles = 0, other_faces = 0;
  for (const Part& part : kept) {
    const aiMesh& m = *fbx.scene->mMeshes[part.mesh];
    total_vertices += m.mNumVertices;
    const std::size_t triangles = triangle_count(m);
    total_triangles += triangles;
    other_faces += m.mNumFaces - triangles;
  }
  if (total_vertices > max_mesh_vertices || total_triangles > max_mesh_triangles)
    throw Error(fbx.path, "",
                "the meshes have " + std::to_string(total_vertices) + " vertices and " +
                    std::to_string(total_triangles) + " triangles; the most autorig reads is " +
                    std::to_string(max_mesh_vertices) + " and " +
                    std::to_string(max_mesh_triangles));
  if (other_faces)
    out.warnings.push_back(std::to_string(other_faces) +
                           " point and line faces left out (vertices kept)");
  Mesh& mesh = out.mesh;
  mesh.file = fbx.path;
  reserve_big(mesh.positions, total_vertices);
  reserve_big(mesh.object, total_vertices);
  reserve_big(mesh.face_vertices, 3 * total_triangles);
  reserve_big(mesh.face_start, total_triangles + 1);
  mesh.face_start.push_back(0);
  reserve_big(out.answer_key.start, total_vertices + 1);
}

// A part's positions (mapped into the reference space) and triangles.
void read_part_mesh(const FbxScene& fbx, const Part& part, Mesh& mesh) {
  const aiMesh& m = *fbx.scene->mMeshes[part.mesh];
  const std::string where = fbx.mesh_where(part.mesh);
  const std::size_t n = m.mNumVertices, base = mesh.positions.size();
  const bool identity = part.to_ref == Mat4::Identity();
  const Eigen::Matrix3d linear = part.to_ref.topLeftCorner<3, 3>();
  const Eigen::Vector3d shift = part.to_ref.block<3, 1>(0, 3);
  for (std::size_t v = 0; v < n; ++v) {
    const aiVector3D& a = m.mVertices[v];
    Vec3f q(static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z));
    if (!q.allFinite())
      throw Error(fbx.path, where,
                  "vertex " + std::to_string(v) + " has a position that is not finite");
    if (!identity) q = (linear * q.cast<double>() + shift).cast<float>();
    mesh.positions.push_back(q);
  }
  mesh.object.insert(mesh.object.end(), n, static_cast<std::uint32_t>(part.node));
  for (unsigned f = 0; f < m.mNumFaces; ++f) {
    const aiFace& face = m.mFaces[f];
    if (face.mNumIndices != 3) continue;
    for (unsigned c = 0; c < 3; ++c) {
      if (face.mIndices[c] >= n)
        throw Error(fbx.path, where,
                    "face " + std::to_string(f) + " uses vertex " +
                        std::to_string(face.mIndices[c]) + " of " + std::to_string(n));
      mesh.face_vertices.push_back(static_cast<std::uint32_t>(base + face.mIndices[c]));
    }
    mesh.face_start.push_back(static_cast<std::uint32_t>(mesh.face_vertices.size()));
  }
}

// A skinned part's answer key: the bones' vertex lists regrouped per vertex (counted first, each
// vertex's weights in bone order), merged by joint and renormalised.
void read_part_weights(const FbxScene& fbx, const Part& part, const SkinBinds& binds,
                       const UnitedJoints& joints, const JointsAsRig& built, AnswerKey& key) {
  const aiMesh& m = *fbx.scene->mMeshes[part.mesh];
  const std::size_t n = m.mNumVertices;
  std::vector<std::uint32_t> count(n + 1, 0);
  for (unsigned b = 0; b < m.mNumBones; ++b) {
    const aiBone& bone = *m.mBones[b];
    for (unsigned w = 0; w < bone.mNumWeights; ++w) {
      const aiVertexWeight& vw = bone.mWeights[w];
      if (vw.mVertexId >= n)
        throw Error(fbx.path, fbx.mesh_where(part.mesh),
                    "bone '" + name_of(bone.mName) + "' weights vertex " +
                        std::to_string(vw.mVertexId) + " of " + std::to_string(n));
      ++count[vw.mVertexId + 1];
    }
  }
  for (std::size_t v = 0; v < n; ++v) count[v + 1] += count[v];
  const std::vector<std::uint32_t> start = count;
  std::vector<Influence> raw(count[n]);
  for (unsigned b = 0; b < m.mNumBones; ++b) {
    const aiBone& bone = *m.mBones[b];
    const int joint = built.skeleton_of[joints.of_node[binds.joint_nodes[b]]];
    for (unsigned w = 0; w < bone.mNumWeights; ++w)
      raw[count[bone.mWeights[w].mVertexId]++] = {joint,
                                                  static_cast<float>(bone.mWeights[w].mWeight)};
  }
  for (std::size_t v = 0; v < n; ++v) {
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) key.add(raw[i].joint, raw[i].weight);
    const double sum = key.end_vertex();
    if (sum > 0) key.check_sum(std::abs(sum - 1.0), weight_sum_tolerance);
  }
}

// The mesh and the answer key, part by part (an unskinned part rigidly on its joint), and the
// warnings about the file's weights.
void read_parts(const FbxScene& fbx, const std::vector<Part>& kept,
                const std::vector<SkinBinds>& skins, const UnitedJoints& joints,
                const JointsAsRig& built, SkinnedFile& out) {
  allocate(fbx, kept, out);
  AnswerKey key(out.answer_key, out.rig.skeleton.size());
  std::size_t rigid_parts = 0;
  std::vector<std::string> not_finite_at, negative_at;
  for (std::size_t p = 0; p < kept.size(); ++p) {
    const Part& part = kept[p];
    const std::size_t n = fbx.scene->mMeshes[part.mesh]->mNumVertices;
    out.primitives.push_back(
        {part.node, static_cast<int>(part.mesh), 0, part.skinned() ? static_cast<int>(p) : -1,
         static_cast<std::uint32_t>(out.mesh.positions.size()), static_cast<std::uint32_t>(n)});
    read_part_mesh(fbx, part, out.mesh);
    if (part.skinned()) {
      const AnswerKeyRepairs before = key.repairs();
      read_part_weights(fbx, part, skins[part.skin], joints, built, key);
      if (key.repairs().not_finite > before.not_finite)
        not_finite_at.push_back(fbx.mesh_where(part.mesh));
      if (key.repairs().negative > before.negative)
        negative_at.push_back(fbx.mesh_where(part.mesh));
      continue;
    }
    ++rigid_parts;
    for (std::size_t v = 0; v < n; ++v) {
      key.add(part.joint, 1.0f);
      key.end_vertex();
    }
  }
  out.answer_key_sums = key.off_sums();
  out.not_finite_weights = {key.not_finite_vertices(), list_names(not_finite_at, 4)};
  out.negative_weights = {key.negative_vertices(), list_names(negative_at, 4)};
  const AnswerKeyRepairs& r = key.repairs();
  if (rigid_parts)
    out.warnings.push_back(std::to_string(rigid_parts) +
                           " unskinned meshes under bones bound rigidly to their bone");
  if (r.off_sum)
    out.warnings.push_back(std::to_string(r.off_sum) +
                           " vertices have weights that do not sum to 1 (off by up to " +
                           std::to_string(r.worst_sum_error) + "): renormalised");
  if (r.negative)
    out.warnings.push_back(std::to_string(r.negative) + " negative weights taken as 0");
  if (r.unweighted)
    out.warnings.push_back(std::to_string(r.unweighted) + " vertices have no weight in the file");
  std::vector<std::string> unused;
  for (std::size_t j = 0; j < out.rig.skeleton.size(); ++j)
    if (!key.joint_has_weight()[j]) unused.push_back(out.rig.skeleton[j].id);
  if (!unused.empty())
    out.warnings.push_back(std::to_string(unused.size()) + " of " +
                           std::to_string(out.rig.skeleton.size()) +
                           " joints carry no weight in the file: " + list_names(unused));
}

}  // namespace

SkinnedFile read_skinned_fbx(const std::string& path) {
  const std::string bytes = read_file(path);
  const bool binary = bytes.substr(0, binary_magic.size()) == binary_magic;
  check_fbx_bytes(bytes, binary, path);
  fbx_detail::refuse_oversized_arrays(bytes, binary, path);
  fbx_detail::refuse_model_cycles(bytes, binary, path);
  Assimp::Importer importer;
  const aiScene* scene = import_scene(importer, bytes, path);
  SkinnedFile out;
  const FbxScene fbx{scene, flatten(scene->mRootNode, path), path};
  std::vector<Part> parts = mesh_parts(fbx);
  const std::vector<SkinBinds> skins = read_bone_binds(fbx, parts);
  const std::vector<Mat4> to_ref = align_meshes(fbx, skins, parts, out);
  const UnitedJoints joints = skinned_read_detail::unite_joints(skins, to_ref, fbx.nodes.parent);
  const JointsAsRig built = read_skeleton(fbx, joints, out);
  const std::vector<Part> kept = hang_unskinned_parts(fbx, std::move(parts), joints, built, out);
  read_parts(fbx, kept, skins, joints, built, out);
  return out;
}

}  // namespace autorig
