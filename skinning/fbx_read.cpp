// read_skinned_fbx: a skinned FBX through Assimp, into the SkinnedFile the glTF reader makes, in
// the same bind space:
// - the reference space is the first skinned mesh's own (node-local) space, as glTF's is the first
//   skin's; another skinned mesh is brought into it through the first bone it shares with a mesh
//   already placed (its offset matrix against that mesh's), or, sharing none, through the node
//   transforms (with a warning);
// - joints: the union of the meshes' bones by node, mesh by mesh in the hierarchy's order; a
// joint's
//   bind matrix is the inverse of its offset matrix in the first mesh that lists it, mapped into
//   the reference space; parents are the nearest ancestor node that is a joint; names the node
//   names;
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
#include <cstring>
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
#include "skinning/big_arrays.h"
#include "skinning/gltf_io.h"
#include "skinning/skinned_read_detail.h"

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
using skinned_read_detail::rotation_of;

using Mat4 = Eigen::Matrix4d;

constexpr double weight_sum_tolerance = 1e-6;  // as the glTF reader's

constexpr std::string_view binary_magic{"Kaydara FBX Binary  \0", 21};
// A binary FBX ends with a footer whose last 16 bytes are these (the FBX SDK, Blender and Assimp
// write them); a file cut anywhere, even in the footer that Assimp does not need, lacks them.
constexpr std::string_view binary_footer{
    "\xf8\x5a\x8c\x6a\xde\xf5\xd9\x7e\xec\xe9\x0c\xe3\x75\x8f\x29\x0b", 16};

// Binary FBX opens with its magic; ASCII FBX has no magic, but every exporter writes the
// FBXHeaderExtension section (and usually a "; FBX" comment) at the top.
bool looks_like_fbx(std::string_view bytes) {
  if (bytes.substr(0, binary_magic.size()) == binary_magic) return true;
  std::string_view head = bytes.substr(0, 4096);
  if (head.find('\0') != std::string_view::npos) return false;
  return head.find("FBXHeaderExtension") != std::string_view::npos || head.rfind("; FBX", 0) == 0;
}

Mat4 to_eigen(const aiMatrix4x4& m) {
  Mat4 out;
  const ai_real* rows[4] = {&m.a1, &m.b1, &m.c1, &m.d1};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = static_cast<double>(rows[r][c]);
  return out;
}

std::string name_of(const aiString& s) {
  return std::string(s.data, s.length);
}

// The hierarchy flattened depth first, parents before children.
struct NodeTable {
  std::vector<const aiNode*> node;
  std::vector<int> parent;
  std::vector<Mat4> global;                      // the node's transform to the scene root
  std::unordered_map<std::string, int> by_name;  // the first node of each name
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
    t.by_name.emplace(name_of(n->mName), i);
    t.index.emplace(n, i);
    for (unsigned c = n->mNumChildren; c-- > 0;) stack.emplace_back(n->mChildren[c], i);
  }
  return t;
}

struct Part {
  int node;       // in NodeTable
  unsigned mesh;  // in aiScene::mMeshes
  bool skinned;
  int joint = -1;  // an unskinned part: the joint it hangs under (skeleton index after ordering)
  Mat4 to_ref = Mat4::Identity();
};

std::size_t triangle_count(const aiMesh& m) {
  std::size_t n = 0;
  for (unsigned f = 0; f < m.mNumFaces; ++f) n += m.mFaces[f].mNumIndices == 3;
  return n;
}

}  // namespace

SkinnedFile read_skinned_fbx(const std::string& path) {
  const std::string bytes = read_file(path);
  if (!looks_like_fbx(bytes))
    throw Error(path, "",
                "not an FBX file: expected a binary FBX (starting \"Kaydara FBX Binary\") or an "
                "ASCII FBX (with an FBXHeaderExtension)");

  if (bytes.substr(0, binary_magic.size()) == binary_magic &&
      (bytes.size() < binary_magic.size() + binary_footer.size() ||
       std::string_view(bytes).substr(bytes.size() - binary_footer.size()) != binary_footer))
    throw Error(path, "",
                "the FBX cannot be read: it is truncated (a binary FBX ends with its footer, and "
                "these " +
                    std::to_string(bytes.size()) + " bytes do not)");

  Assimp::Importer importer;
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
    scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, "fbx");
  } catch (const std::exception& e) {
    throw Error(path, "", std::string("the FBX cannot be read: ") + e.what());
  }
  // Assimp marks a scene without meshes incomplete: say what is missing rather than "corrupt".
  if (scene && scene->mRootNode && scene->mNumMeshes == 0)
    throw Error(path, "", "the FBX has no mesh: expected a skinned mesh");
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string why =
        fbx_detail::failed_check.empty() ? importer.GetErrorString() : fbx_detail::failed_check;
    throw Error(path, "",
                "the FBX cannot be read (truncated or corrupt?)" + (why.empty() ? "" : ": " + why));
  }

  SkinnedFile out;
  const NodeTable nodes = flatten(scene->mRootNode, path);
  const std::size_t node_count = nodes.node.size();
  auto mesh_where = [&](unsigned m) {
    return "mesh " + std::to_string(m) + " '" + name_of(scene->mMeshes[m]->mName) + "'";
  };

  // Every mesh instance, node by node; the skinned ones first decide the skeleton.
  std::vector<Part> parts;
  for (std::size_t n = 0; n < node_count; ++n)
    for (unsigned k = 0; k < nodes.node[n]->mNumMeshes; ++k) {
      const unsigned m = nodes.node[n]->mMeshes[k];
      if (m >= scene->mNumMeshes) throw Error(path, "", "a node uses a mesh that does not exist");
      parts.push_back({static_cast<int>(n), m, scene->mMeshes[m]->mNumBones > 0});
    }
  std::vector<std::size_t> skinned;
  for (std::size_t p = 0; p < parts.size(); ++p)
    if (parts[p].skinned) skinned.push_back(p);
  if (skinned.empty())
    throw Error(path, "",
                "the FBX has no bones (no mesh is skinned): expected a skinned mesh to re-skin");

  // Each skinned mesh's bones: their nodes and bind matrices in that mesh's space.
  std::vector<std::unordered_map<int, Mat4>> bind(parts.size());
  std::vector<std::vector<int>> bone_nodes(parts.size());  // per part, bone k's node
  for (std::size_t p : skinned) {
    const aiMesh& m = *scene->mMeshes[parts[p].mesh];
    for (unsigned b = 0; b < m.mNumBones; ++b) {
      const std::string bone = name_of(m.mBones[b]->mName);
      auto found = nodes.by_name.find(bone);
      if (found == nodes.by_name.end())
        throw Error(path, mesh_where(parts[p].mesh),
                    "bone '" + bone + "' has no node in the hierarchy");
      bone_nodes[p].push_back(found->second);
      bind[p].emplace(found->second,
                      inverse_or_throw(to_eigen(m.mBones[b]->mOffsetMatrix), path,
                                       mesh_where(parts[p].mesh) + " bone '" + bone + "'"));
    }
  }

  // to_ref: through a shared bone where there is one, else through the node transforms.
  const std::size_t first = skinned.front();
  std::vector<std::size_t> placed{first};
  std::vector<bool> is_placed(parts.size(), false);
  is_placed[first] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t p : skinned) {
      if (is_placed[p]) continue;
      for (std::size_t r : std::vector<std::size_t>(placed)) {
        auto shared = std::find_if(bone_nodes[p].begin(), bone_nodes[p].end(),
                                   [&](int n) { return bind[r].count(n) > 0; });
        if (shared == bone_nodes[p].end()) continue;
        parts[p].to_ref = parts[r].to_ref * bind[r].at(*shared) *
                          inverse_or_throw(bind[p].at(*shared), path, mesh_where(parts[p].mesh));
        placed.push_back(p);
        is_placed[p] = true;
        changed = true;
        break;
      }
    }
  }
  const Mat4 ref_from_scene =
      inverse_or_throw(nodes.global[parts[first].node], path,
                       "node '" + name_of(nodes.node[parts[first].node]->mName) + "'");
  for (std::size_t p : skinned)
    if (!is_placed[p]) {
      parts[p].to_ref = ref_from_scene * nodes.global[parts[p].node];
      out.warnings.push_back(mesh_where(parts[p].mesh) +
                             " shares no bone with the first skinned mesh: placed by its node's "
                             "transform");
    }

  // The joints: the union of the bones by node, in mesh order.
  std::vector<int> union_nodes, union_of_node(node_count, -1);
  std::vector<Mat4> union_bind;
  for (std::size_t p : skinned)
    for (int n : bone_nodes[p])
      if (union_of_node[n] < 0) {
        union_of_node[n] = static_cast<int>(union_nodes.size());
        union_nodes.push_back(n);
        union_bind.push_back(parts[p].to_ref * bind[p].at(n));
      }
  const std::size_t joint_count = union_nodes.size();
  auto joint_above = [&](int n) {  // the nearest ancestor-or-self node that is a joint, or -1
    while (n >= 0 && union_of_node[n] < 0) n = nodes.parent[n];
    return n;
  };
  std::vector<int> union_parent(joint_count, -1);
  for (std::size_t j = 0; j < joint_count; ++j) {
    int p = joint_above(nodes.parent[union_nodes[j]]);
    union_parent[j] = p >= 0 ? union_of_node[p] : -1;
  }

  // Parents first: the union order, a joint listed before its parent moved after it (a node
  // tree has no cycle).
  const ParentsFirst sorted = parents_first(union_parent);
  const std::vector<int>& order = sorted.order;
  const std::vector<int>& skeleton_of_union = sorted.place;
  std::unordered_set<std::string> taken, used_ids;
  for (int n : union_nodes) taken.insert(name_of(nodes.node[n]->mName));
  std::vector<std::string> renamed;
  out.joint_node.resize(joint_count);
  for (int u : order) {
    const int n = union_nodes[u];
    const std::string node_name = name_of(nodes.node[n]->mName);
    std::string id = node_name.empty() ? "joint" + std::to_string(u) : node_name;
    if (used_ids.count(id)) {
      const std::string base = id;
      int k = 2;
      do id = base + "_" + std::to_string(k++);
      while (used_ids.count(id) || taken.count(id));
      renamed.push_back("'" + base + "' as '" + id + "'");
    }
    used_ids.insert(id);
    Joint joint;
    joint.id = id;
    const int up = union_parent[u];
    joint.parent = up >= 0 ? skeleton_of_union[up] : -1;
    const Mat4& m = union_bind[u];
    joint.position = m.block<3, 1>(0, 3);
    joint.orientation = rotation_of(m);
    const int index = out.rig.skeleton.add(std::move(joint));
    out.joint_node[index] = n;
  }
  if (!renamed.empty()) out.warnings.push_back("joint names made unique: " + list_names(renamed));
  out.rig.name = std::filesystem::path(path).stem().string();
  out.rig.chains = ChainSet(out.rig.skeleton, chains_from_hierarchy(out.rig.skeleton));

  // Unskinned meshes hang rigidly from the joint above them; others are left out.
  std::vector<std::string> left_out;
  std::vector<Part> kept;
  for (Part& part : parts) {
    if (!part.skinned) {
      const int above = joint_above(part.node);
      if (above < 0) {
        left_out.push_back(name_of(scene->mMeshes[part.mesh]->mName));
        continue;
      }
      const int u = union_of_node[above];
      part.joint = skeleton_of_union[u];
      part.to_ref = union_bind[u] *
                    inverse_or_throw(nodes.global[above], path,
                                     "node '" + out.rig.skeleton[part.joint].id + "'") *
                    nodes.global[part.node];
    }
    kept.push_back(part);
  }
  if (!left_out.empty())
    out.warnings.push_back(std::to_string(left_out.size()) +
                           " unskinned meshes under no bone left out: " + list_names(left_out));

  // The mesh, every array allocated once.
  std::size_t total_vertices = 0, total_triangles = 0, other_faces = 0;
  for (const Part& part : kept) {
    const aiMesh& m = *scene->mMeshes[part.mesh];
    total_vertices += m.mNumVertices;
    const std::size_t triangles = triangle_count(m);
    total_triangles += triangles;
    other_faces += m.mNumFaces - triangles;
  }
  if (total_vertices >= 0xFFFFFFFFull || 3 * total_triangles >= 0xFFFFFFFFull)
    throw Error(path, "", "the meshes have more than 4 billion vertices or indices");
  if (other_faces)
    out.warnings.push_back(std::to_string(other_faces) +
                           " point and line faces left out (vertices kept)");

  Mesh& mesh = out.mesh;
  mesh.file = path;
  reserve_big(mesh.positions, total_vertices);
  reserve_big(mesh.object, total_vertices);
  reserve_big(mesh.face_vertices, 3 * total_triangles);
  reserve_big(mesh.face_start, total_triangles + 1);
  mesh.face_start.push_back(0);
  Weights& key = out.answer_key;
  reserve_big(key.start, total_vertices + 1);
  key.start.push_back(0);

  std::vector<std::uint32_t> count;
  std::vector<Influence> raw;
  std::vector<std::uint32_t> raw_start;
  std::vector<char> joint_has_weight(joint_count, 0);
  std::size_t off_sum = 0, no_weight = 0, negative = 0, rigid_parts = 0;
  double worst_sum_error = 0;
  for (std::size_t p = 0; p < kept.size(); ++p) {
    const Part& part = kept[p];
    const aiMesh& m = *scene->mMeshes[part.mesh];
    const std::string where = mesh_where(part.mesh);
    const std::size_t n = m.mNumVertices, base = mesh.positions.size();
    out.primitives.push_back({part.node, static_cast<int>(part.mesh), 0,
                              part.skinned ? static_cast<int>(p) : -1,
                              static_cast<std::uint32_t>(base), static_cast<std::uint32_t>(n)});
    const bool identity = part.to_ref == Mat4::Identity();
    const Eigen::Matrix3d linear = part.to_ref.topLeftCorner<3, 3>();
    const Eigen::Vector3d shift = part.to_ref.block<3, 1>(0, 3);
    for (std::size_t v = 0; v < n; ++v) {
      const aiVector3D& a = m.mVertices[v];
      Vec3f q(static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(a.z));
      if (!q.allFinite())
        throw Error(path, where,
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
          throw Error(path, where,
                      "face " + std::to_string(f) + " uses vertex " +
                          std::to_string(face.mIndices[c]) + " of " + std::to_string(n));
        mesh.face_vertices.push_back(static_cast<std::uint32_t>(base + face.mIndices[c]));
      }
      mesh.face_start.push_back(static_cast<std::uint32_t>(mesh.face_vertices.size()));
    }

    if (!part.skinned) {  // rigid: every vertex on its joint
      ++rigid_parts;
      for (std::size_t v = 0; v < n; ++v) {
        key.influences.push_back({part.joint, 1.0f});
        key.start.push_back(static_cast<std::uint32_t>(key.influences.size()));
      }
      if (n) joint_has_weight[part.joint] = 1;
      continue;
    }

    // The bones' vertex lists, regrouped per vertex (counted first), merged by joint.
    count.assign(n + 1, 0);
    for (unsigned b = 0; b < m.mNumBones; ++b) {
      const aiBone& bone = *m.mBones[b];
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& vw = bone.mWeights[w];
        if (vw.mVertexId >= n)
          throw Error(path, where,
                      "bone '" + name_of(bone.mName) + "' weights vertex " +
                          std::to_string(vw.mVertexId) + " of " + std::to_string(n));
        if (!std::isfinite(vw.mWeight))
          throw Error(path, where,
                      "bone '" + name_of(bone.mName) + "' has a weight that is not finite");
        if (vw.mWeight < 0) ++negative;
        if (vw.mWeight > 0) ++count[vw.mVertexId + 1];
      }
    }
    for (std::size_t v = 0; v < n; ++v) count[v + 1] += count[v];
    raw_start.assign(count.begin(), count.end());
    raw.resize(count[n]);
    for (unsigned b = 0; b < m.mNumBones; ++b) {
      const aiBone& bone = *m.mBones[b];
      const int u = union_of_node[bone_nodes[p][b]];
      const int joint = skeleton_of_union[u];
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& vw = bone.mWeights[w];
        if (vw.mWeight > 0) raw[count[vw.mVertexId]++] = {joint, static_cast<float>(vw.mWeight)};
      }
    }
    for (std::size_t v = 0; v < n; ++v) {
      const std::size_t first_influence = key.influences.size();
      double sum = 0;
      for (std::uint32_t i = raw_start[v]; i < raw_start[v + 1]; ++i) {
        auto begin = key.influences.begin() + static_cast<std::ptrdiff_t>(first_influence);
        auto same = std::find_if(begin, key.influences.end(),
                                 [&](const Influence& x) { return x.joint == raw[i].joint; });
        if (same != key.influences.end())
          same->weight += raw[i].weight;
        else
          key.influences.push_back(raw[i]);
        sum += raw[i].weight;
      }
      if (key.influences.size() == first_influence) {
        ++no_weight;
      } else {
        const double error = std::abs(sum - 1.0);
        if (error > weight_sum_tolerance) {
          ++off_sum;
          worst_sum_error = std::max(worst_sum_error, error);
        }
        for (std::size_t i = first_influence; i < key.influences.size(); ++i) {
          key.influences[i].weight = static_cast<float>(key.influences[i].weight / sum);
          joint_has_weight[key.influences[i].joint] = 1;
        }
      }
      key.start.push_back(static_cast<std::uint32_t>(key.influences.size()));
    }
  }
  if (rigid_parts)
    out.warnings.push_back(std::to_string(rigid_parts) +
                           " unskinned meshes under bones bound rigidly to their bone");
  if (off_sum)
    out.warnings.push_back(std::to_string(off_sum) +
                           " vertices have weights that do not sum to 1 (off by up to " +
                           std::to_string(worst_sum_error) + "): renormalised");
  if (negative) out.warnings.push_back(std::to_string(negative) + " negative weights taken as 0");
  if (no_weight)
    out.warnings.push_back(std::to_string(no_weight) + " vertices have no weight in the file");
  std::vector<std::string> unused;
  for (std::size_t j = 0; j < joint_count; ++j)
    if (!joint_has_weight[j]) unused.push_back(out.rig.skeleton[j].id);
  if (!unused.empty())
    out.warnings.push_back(std::to_string(unused.size()) + " of " + std::to_string(joint_count) +
                           " joints carry no weight in the file: " + list_names(unused));
  return out;
}

}  // namespace autorig
