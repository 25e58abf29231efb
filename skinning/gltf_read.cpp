// read_skinned_gltf: the referee's bind_space() (../shared/referee/gltf_read.py), step for step:
// - every node with both "mesh" and "skin", every primitive of mode 4, in node then primitive
//   order; positions as stored, mapped by the skin's to_ref (node transforms of skinned meshes are
//   ignored, as the glTF spec says and the referee does);
// - to_ref: skin 0 is the reference; another skin is aligned through the first of its joints that
//   an already aligned skin shares (skins tried in the order they were aligned), repeated until
//   nothing changes; a skin sharing no joint keeps the identity;
// - joints: the union of the skins' joints by node, in skin order; a joint's bind matrix is the
//   inverse of its inverse bind matrix in the first skin that lists it, mapped by that skin's
//   to_ref;
// - parents: the nearest ancestor node that is a joint; names: the node names ("joint<k>" when
//   there is none, k being the joint's place in that union).
// Our Skeleton needs parents before children, so the joints keep that union order except that a
// joint listed before its parent is moved after it (for most files nothing moves).
//
// Repairs. Real files break the spec in a few ways; each is read, repaired, and reported in
// SkinnedFile::warnings once per kind, with a count and the places (accessor, primitive, skin):
// - weights that do not sum to 1 (the Khronos validator's ACCESSOR_WEIGHTS_NON_NORMALIZED: the
//   positive weights of a vertex summed in float32 in its order, off by more than 2e-7 a weight):
//   the answer key is renormalised; a joint named twice by one vertex has its weights added up;
//   negative weights count as 0, and so does a zero weight naming a joint the skin lacks;
// - weights that are not finite numbers (NaN, infinity): such a vertex has no truth, so it is left
//   out of the answer key whole and recorded (SkinnedFile::not_finite_weights), with no warning
//   here: `skin` replaces those weights anyway and `eval` leaves the vertices out, each saying so;
// - joints that carry no weight in the file: kept in the skeleton (a helper or an end joint is
//   still a joint, and re-skinning never reads the file's weights);
// - a skin without inverseBindMatrices: the spec's default is the identity, which would put every
//   joint at the mesh's origin, yet files that omit them (hand-made, or from exporters that skip
//   them when the rest pose is the bind pose) display correctly only when the joints' world
//   transforms, as the nodes stand, are the bind pose; so that is what is read: each joint's bind
//   matrix is its world transform, and the re-skinned file gets the matching inverseBindMatrices
//   (ReskinState::repaired_ibm, gltf_source.h), so that every viewer shows the mesh as it is
//   stored.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "framework/error.h"
#include "framework/input_limits.h"
#include "skinning/answer_key.h"
#include "skinning/big_arrays.h"
#include "skinning/gltf_document.h"
#include "skinning/gltf_draco.h"
#include "skinning/gltf_io.h"
#include "skinning/gltf_source.h"
#include "skinning/skinned_read_detail.h"
#include "skinning/skinned_skeleton.h"

namespace autorig {

using gltf_detail::Document;
using gltf_detail::GltfSource;
using gltf_detail::Mat4;
using gltf_detail::pointer;
using gltf_detail::ReskinState;

namespace {

using skinned_read_detail::inverse_or_throw;
using skinned_read_detail::list_names;
using skinned_read_detail::SkinBinds;
using skinned_read_detail::UnitedJoints;

static_assert(sizeof(Vec3f) == 3 * sizeof(float),
              "positions are decoded straight into Mesh::positions");

// The Khronos validator's tolerance for a vertex's weights summing to 1: this much a positive
// weight (its float32 sum, taken in the order it reads them). Further off is reported; every
// vertex's weights are renormalised in the answer key anyway.
constexpr double weight_sum_tolerance_per_weight = 2e-7;

Mat4 matrix_from_floats(const float* m) {
  Mat4 out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      out(r, c) = static_cast<double>(m[c * 4 + r]);  // glTF is column-major
  return out;
}

void append_floats(std::vector<float>& out, const Mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out.push_back(static_cast<float>(m(r, c)));
}

struct TrianglePrimitive {
  int node, mesh, primitive, skin;
  int positions, indices;
  std::size_t vertices, corners;
  std::size_t sets;  // JOINTS_k / WEIGHTS_k pairs
};

// One kind of repaired problem: how many times, and the distinct places, in the order found.
struct Repairs {
  std::size_t count = 0;
  std::vector<std::string> places;
  void add(std::size_t n, const std::string& place) {
    if (n == 0) return;
    count += n;
    if (std::find(places.begin(), places.end(), place) == places.end()) places.push_back(place);
  }
  std::string where() const { return " in " + list_names(places, 4); }
};

// The answer key's repairs by kind, with their places.
struct WeightRepairs {
  Repairs off_sum, negative, repeated, zero_on_missing, without_weights, no_weight, not_finite;
};

// "/meshes/2/primitives/0"
std::string primitive_place(int mesh, int primitive) {
  return pointer("meshes", mesh) + "/primitives/" + std::to_string(primitive);
}

// "accessor 7 (WEIGHTS_0 of /meshes/0/primitives/0)", and for several sets
// "accessors 7, 9 (WEIGHTS_0..1 of ...)".
std::string attribute_place(const gltf_detail::Primitive& prim, const char* name, std::size_t sets,
                            const std::string& primitive) {
  std::string accessors;
  for (std::size_t k = 0; k < sets; ++k)
    accessors += (k ? ", " : "") + std::to_string(prim.attribute(name + std::to_string(k)));
  return (sets > 1 ? "accessors " : "accessor ") + accessors + " (" + name +
         (sets > 1 ? "0.." + std::to_string(sets - 1) : "0") + " of " + primitive + ")";
}

std::string skin_label(const gltf_detail::Skin& skin, std::size_t s) {
  return "skin " + std::to_string(s) + (skin.name.empty() ? "" : " '" + skin.name + "'");
}

void refuse_compressed_geometry(const Document& doc, const std::string& path) {
  if (doc.doc.contains("extensionsRequired") && doc.doc["extensionsRequired"].is_array())
    for (const auto& ext : doc.doc["extensionsRequired"])
      if (ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
        throw Error(path, "/extensionsRequired",
                    "compressed geometry (" + ext.get<std::string>() +
                        ") is not supported; export without it");
}

// The node hierarchy: one parent per node (-1 for a root), no cycles.
std::vector<int> node_parents(const Document& doc, const std::string& path) {
  const std::size_t node_count = doc.nodes.size();
  std::vector<int> parent_of(node_count, -1);
  for (std::size_t n = 0; n < node_count; ++n)
    for (int child : doc.nodes[n].children) {
      if (parent_of[child] >= 0)
        throw Error(path, pointer("nodes", child), "the node has two parents");
      parent_of[child] = static_cast<int>(n);
    }
  for (std::size_t n = 0; n < node_count; ++n) {
    std::size_t steps = 0;
    for (int p = parent_of[n]; p >= 0; p = parent_of[p])
      if (++steps > node_count)
        throw Error(path, pointer("nodes", n), "the node hierarchy has a cycle");
  }
  return parent_of;
}

// Every node's world transform, as the nodes stand.
std::vector<Mat4> world_transforms(const Document& doc, const std::vector<int>& parent_of) {
  const std::size_t node_count = doc.nodes.size();
  std::vector<Mat4> world(node_count, Mat4::Identity());
  std::vector<char> done(node_count, 0);
  std::vector<std::size_t> up;
  for (std::size_t n = 0; n < node_count; ++n) {
    up.clear();
    for (int k = static_cast<int>(n); k >= 0 && !done[k]; k = parent_of[k])
      up.push_back(static_cast<std::size_t>(k));
    for (auto it = up.rbegin(); it != up.rend(); ++it) {
      const int p = parent_of[*it];
      world[*it] = p >= 0 ? Mat4(world[p] * doc.nodes[*it].local) : doc.nodes[*it].local;
      done[*it] = 1;
    }
  }
  return world;
}

// A skin's bind matrices: the inverses of its inverse bind matrices (a node listed twice keeps
// its last).
void binds_from_inverse_bind_matrices(const Document& doc, std::size_t s, SkinBinds& binds,
                                      const std::string& path) {
  const gltf_detail::Skin& skin = doc.skins[s];
  const std::string where = pointer("skins", s);
  std::size_t count = gltf_detail::accessor(doc, skin.inverse_bind_matrices).count;
  if (count < skin.joints.size())
    throw Error(
        path, where + "/inverseBindMatrices",
        std::to_string(count) + " matrices for " + std::to_string(skin.joints.size()) + " joints");
  std::vector<float> matrices(skin.joints.size() * 16);
  gltf_detail::decode_floats(doc, skin.inverse_bind_matrices, 16, matrices.data(), 0,
                             skin.joints.size());
  for (std::size_t k = 0; k < skin.joints.size(); ++k)
    binds.bind[skin.joints[k]] =
        inverse_or_throw(matrix_from_floats(matrices.data() + 16 * k), path,
                         where + "/inverseBindMatrices (joint " + std::to_string(k) + ")");
}

// A skin without inverse bind matrices: the joints' world transforms are the bind pose (see the
// top of this file); their inverses are what the re-skinned file gets.
void binds_from_world_transforms(const Document& doc, std::size_t s, const std::vector<Mat4>& world,
                                 SkinBinds& binds, std::vector<float>& repaired_ibm,
                                 const std::string& path) {
  const gltf_detail::Skin& skin = doc.skins[s];
  repaired_ibm.reserve(16 * skin.joints.size());
  for (std::size_t k = 0; k < skin.joints.size(); ++k) {
    const auto node = static_cast<std::size_t>(skin.joints[k]);
    binds.bind[skin.joints[k]] = world[node];
    append_floats(
        repaired_ibm,
        inverse_or_throw(world[node], path,
                         pointer("nodes", node) + " (joint " + std::to_string(k) + " of " +
                             pointer("skins", s) + ", which has no inverseBindMatrices)"));
  }
}

// Every skin's joints and bind matrices, in its own mesh space; the inverse bind matrices taken
// for skins without them go to `state`, and a warning says so.
std::vector<SkinBinds> read_skin_binds(const Document& doc, const std::vector<int>& parent_of,
                                       ReskinState& state, SkinnedFile& out,
                                       const std::string& path) {
  const std::size_t skin_count = doc.skins.size();
  if (skin_count == 0) throw Error(path, "", "the file has no skin: nothing to re-skin");
  std::vector<SkinBinds> skins(skin_count);
  std::vector<Mat4> world;  // made for the first skin without inverse bind matrices
  std::vector<std::string> without_ibm;
  state.repaired_ibm.assign(skin_count, {});
  for (std::size_t s = 0; s < skin_count; ++s) {
    const gltf_detail::Skin& skin = doc.skins[s];
    skins[s].where = pointer("skins", s);
    if (skin.joints.empty()) throw Error(path, skins[s].where, "the skin has no joints");
    skins[s].joint_nodes = skin.joints;
    if (skin.inverse_bind_matrices >= 0) {
      binds_from_inverse_bind_matrices(doc, s, skins[s], path);
      continue;
    }
    if (world.empty()) world = world_transforms(doc, parent_of);
    binds_from_world_transforms(doc, s, world, skins[s], state.repaired_ibm[s], path);
    without_ibm.push_back(skin_label(skin, s));
  }
  if (!without_ibm.empty())
    out.warnings.push_back(
        std::to_string(without_ibm.size()) + " of " + std::to_string(skin_count) +
        " skins have no inverseBindMatrices (" + list_names(without_ibm, 4) +
        "): the joints' world transforms in the file are taken as the bind pose, not the glTF "
        "default (the identity, every joint at the origin); a re-skinned file gets the matching "
        "inverseBindMatrices");
  return skins;
}

// The skins aligned into the first one's space (state.to_ref), a warning for each that shares no
// joint with it.
void align_skins(const std::vector<SkinBinds>& skins, ReskinState& state, SkinnedFile& out,
                 const std::string& path) {
  const skinned_read_detail::SkinAlignment alignment =
      skinned_read_detail::align_skins(skins, path);
  state.to_ref = alignment.to_ref;
  for (std::size_t s = 0; s < skins.size(); ++s)
    if (!alignment.aligned[s])
      out.warnings.push_back(
          "skin " + std::to_string(s) +
          " shares no joint with the first skin: its meshes are taken as stored");
}

// The skeleton: the union of the skins' joints by node, in skin order (the referee's numbering),
// parents first; where each node went and each joint's bind matrix go to `state`.
void read_skeleton(const Document& doc, const std::vector<SkinBinds>& skins,
                   const std::vector<int>& parent_of, ReskinState& state, SkinnedFile& out,
                   const std::string& path) {
  const UnitedJoints joints = skinned_read_detail::unite_joints(skins, state.to_ref, parent_of);
  std::vector<std::string> node_names;
  for (const gltf_detail::Node& node : doc.nodes) node_names.push_back(node.name);
  for (const int node : joints.nodes)
    if (node_names[node].size() > max_name_bytes)
      throw Error(path, pointer("nodes", node) + "/name",
                  "the joint's name is " + std::to_string(node_names[node].size()) +
                      " bytes long; a name is at most " + std::to_string(max_name_bytes));
  JointsAsRig built = skinned_read_detail::rig_of_joints(
      joints, node_names, std::filesystem::path(path).stem().string(), path);
  out.rig = std::move(built.rig);
  const std::size_t joint_count = joints.nodes.size();
  state.skeleton_of_node.assign(doc.nodes.size(), -1);
  state.joint_bind.resize(joint_count);
  out.joint_node.resize(joint_count);
  for (std::size_t index = 0; index < joint_count; ++index) {
    const int u = built.input_of[index];
    out.joint_node[index] = joints.nodes[u];
    state.skeleton_of_node[joints.nodes[u]] = static_cast<int>(index);
    state.joint_bind[index] = joints.bind[u];
  }
  std::vector<std::string> renamed;
  for (const RenamedJoint& r : built.renamed)
    renamed.push_back("'" + r.name + "' (node " + std::to_string(joints.nodes[r.input]) + ") as '" +
                      r.unique + "'");
  if (!renamed.empty()) out.warnings.push_back("joint names made unique: " + list_names(renamed));
}

// JOINTS_k / WEIGHTS_k pairs of a primitive: how many, each with one element per vertex.
std::size_t weight_sets(const Document& doc, const gltf_detail::Primitive& prim,
                        std::size_t vertices, const std::string& where, const std::string& path) {
  std::size_t sets = 0;
  while (prim.attribute("JOINTS_" + std::to_string(sets)) >= 0 &&
         prim.attribute("WEIGHTS_" + std::to_string(sets)) >= 0)
    ++sets;
  if (prim.attribute("JOINTS_" + std::to_string(sets)) >= 0 ||
      prim.attribute("WEIGHTS_" + std::to_string(sets)) >= 0)
    throw Error(path, where + "/attributes",
                "JOINTS_" + std::to_string(sets) + " and WEIGHTS_" + std::to_string(sets) +
                    " must come together");
  for (std::size_t k = 0; k < sets; ++k)
    for (const char* name : {"JOINTS_", "WEIGHTS_"}) {
      int a = prim.attribute(name + std::to_string(k));
      if (gltf_detail::accessor(doc, a).count != vertices)
        throw Error(path, pointer("accessors", a),
                    std::string(name) + std::to_string(k) + " must have one element per vertex (" +
                        std::to_string(vertices) + ")");
    }
  return sets;
}

// A skinned triangle primitive of node n, checked.
TrianglePrimitive triangle_primitive(const Document& doc, std::size_t n, std::size_t p,
                                     const std::string& path) {
  const gltf_detail::Node& node = doc.nodes[n];
  const gltf_detail::Primitive& prim = doc.meshes[node.mesh][p];
  const std::string where = primitive_place(node.mesh, static_cast<int>(p));
  int position = prim.attribute("POSITION");
  if (position < 0) throw Error(path, where, "a triangle primitive without POSITION");
  TrianglePrimitive part{static_cast<int>(n),
                         node.mesh,
                         static_cast<int>(p),
                         node.skin,
                         position,
                         prim.indices,
                         gltf_detail::accessor(doc, position).count,
                         0,
                         0};
  part.corners = prim.indices >= 0 ? gltf_detail::accessor(doc, prim.indices).count : part.vertices;
  if (part.corners % 3 != 0)
    throw Error(path, where,
                std::to_string(part.corners) + " indices is not a whole number of triangles");
  part.sets = weight_sets(doc, prim, part.vertices, where, path);
  return part;
}

// Every primitive of a node that gltf_detail::skinned_triangles reads (of mode 4, the node with
// both "mesh" and "skin"), in node then primitive order.
std::vector<TrianglePrimitive> skinned_triangle_primitives(const Document& doc,
                                                           const std::string& path) {
  std::vector<TrianglePrimitive> parts;
  for (std::size_t n = 0; n < doc.nodes.size(); ++n) {
    const gltf_detail::Node& node = doc.nodes[n];
    for (std::size_t p = 0; node.mesh >= 0 && p < doc.meshes[node.mesh].size(); ++p)
      if (gltf_detail::skinned_triangles(node, doc.meshes[node.mesh][p]))
        parts.push_back(triangle_primitive(doc, n, p, path));
  }
  if (parts.empty()) throw Error(path, "", "the file has no skinned triangle mesh");
  return parts;
}

// The mesh's and the answer key's arrays, each allocated once for every primitive.
void allocate(const std::vector<TrianglePrimitive>& parts, SkinnedFile& out,
              const std::string& path) {
  std::size_t total_vertices = 0, total_corners = 0, most_sets = 0;
  for (const TrianglePrimitive& part : parts) {
    total_vertices += part.vertices;
    total_corners += part.corners;
    most_sets = std::max(most_sets, part.sets);
  }
  if (total_vertices > max_mesh_vertices || total_corners / 3 > max_mesh_triangles)
    throw Error(path, "",
                "the skinned meshes have " + std::to_string(total_vertices) + " vertices and " +
                    std::to_string(total_corners / 3) + " triangles; the most autorig reads is " +
                    std::to_string(max_mesh_vertices) + " and " +
                    std::to_string(max_mesh_triangles));
  Mesh& mesh = out.mesh;
  mesh.file = path;
  reserve_big(mesh.positions, total_vertices);
  mesh.positions.resize(total_vertices);
  reserve_big(mesh.object, total_vertices);
  reserve_big(mesh.face_vertices, total_corners);
  mesh.face_vertices.resize(total_corners);
  reserve_big(mesh.face_start, total_corners / 3 + 1);
  for (std::size_t f = 0; f <= total_corners / 3; ++f)
    mesh.face_start.push_back(static_cast<std::uint32_t>(3 * f));
  reserve_big(out.answer_key.start, total_vertices + 1);
  reserve_big(out.answer_key.influences,
              total_vertices * std::min<std::size_t>(4 * std::max<std::size_t>(most_sets, 1), 8));
}

// A primitive's positions, mapped by its skin's to_ref into the reference space.
void read_positions(const Document& doc, const TrianglePrimitive& part, const Mat4& to_ref,
                    std::size_t vertex_base, Mesh& mesh, const std::string& path) {
  const std::size_t n = part.vertices;
  if (n > 0)
    gltf_detail::decode_floats(doc, part.positions, 3, mesh.positions[vertex_base].data(), 0, n);
  const bool identity = to_ref == Mat4::Identity();
  for (std::size_t v = vertex_base; v < vertex_base + n; ++v) {
    Vec3f& p = mesh.positions[v];
    if (!p.allFinite())
      throw Error(
          path, pointer("accessors", part.positions),
          "vertex " + std::to_string(v - vertex_base) + " has a position that is not finite");
    if (!identity)
      p = (to_ref.topLeftCorner<3, 3>() * p.cast<double>() + to_ref.block<3, 1>(0, 3))
              .cast<float>();
  }
  mesh.object.insert(mesh.object.end(), n, static_cast<std::uint32_t>(part.node));
}

// A primitive's triangles, as mesh vertex indices.
void read_triangles(const Document& doc, const TrianglePrimitive& part, std::size_t vertex_base,
                    std::size_t corner_base, Mesh& mesh, const std::string& path) {
  std::uint32_t* corners = mesh.face_vertices.data() + corner_base;
  if (part.indices < 0) {
    for (std::size_t c = 0; c < part.corners; ++c)
      corners[c] = static_cast<std::uint32_t>(vertex_base + c);
    return;
  }
  if (part.corners > 0) gltf_detail::decode_uints(doc, part.indices, 1, corners, 0, part.corners);
  for (std::size_t c = 0; c < part.corners; ++c) {
    if (corners[c] >= part.vertices)
      throw Error(path, pointer("accessors", part.indices),
                  "index " + std::to_string(corners[c]) + " is out of range (the primitive has " +
                      std::to_string(part.vertices) + " vertices)");
    corners[c] += static_cast<std::uint32_t>(vertex_base);
  }
}

// A slice of a primitive's JOINTS_k / WEIGHTS_k, decoded into buffers that stay in cache and laid
// out per vertex: set 0's four lanes, then set 1's ...
struct WeightSlice {
  static constexpr std::size_t vertices = 16384;
  std::size_t lanes = 0;
  std::vector<std::uint32_t> joints, joints_k;
  std::vector<float> weights, weights_k;

  void load(const Document& doc, const gltf_detail::Primitive& prim, std::size_t sets,
            std::size_t first, std::size_t count) {
    lanes = 4 * sets;
    joints.resize(vertices * lanes);
    weights.resize(vertices * lanes);
    joints_k.resize(vertices * 4);
    weights_k.resize(vertices * 4);
    for (std::size_t k = 0; k < sets; ++k) {
      gltf_detail::decode_uints(doc, prim.attribute("JOINTS_" + std::to_string(k)), 4,
                                joints_k.data(), first, count);
      gltf_detail::decode_floats(doc, prim.attribute("WEIGHTS_" + std::to_string(k)), 4,
                                 weights_k.data(), first, count);
      for (std::size_t v = 0; v < count; ++v)
        for (std::size_t c = 0; c < 4; ++c) {
          joints[v * lanes + k * 4 + c] = joints_k[v * 4 + c];
          weights[v * lanes + k * 4 + c] = weights_k[v * 4 + c];
        }
    }
  }
};

// The validator's sum of a vertex's weights (float32, lane 0 of every set, then lane 1 ...), and
// how many were positive.
std::pair<float, std::size_t> validator_sum(const float* weights, std::size_t sets) {
  float sum = 0;
  std::size_t positive = 0;
  for (std::size_t c = 0; c < 4; ++c)
    for (std::size_t k = 0; k < sets; ++k) {
      const float w = weights[k * 4 + c];
      if (w > 0) {
        sum += w;
        ++positive;
      }
    }
  return {sum, positive};
}

// One vertex of the answer key from its lanes; returns how many zero weights name a joint the
// skin lacks.
std::size_t read_vertex_weights(const WeightSlice& slice, std::size_t v, std::size_t sets,
                                const gltf_detail::Skin& skin, const ReskinState& state,
                                AnswerKey& key, std::size_t vertex, const std::string& where,
                                const std::string& path) {
  std::size_t missing = 0;
  const float* weights = slice.weights.data() + v * slice.lanes;
  const std::uint32_t* joints = slice.joints.data() + v * slice.lanes;
  for (std::size_t lane = 0; lane < slice.lanes; ++lane) {
    const float w = weights[lane];
    const std::uint32_t local = joints[lane];
    if (!std::isfinite(w)) {  // the vertex has no truth; its joint does not matter
      key.add(-1, w);
      continue;
    }
    const bool in_skin = local < skin.joints.size();
    if (w > 0 && !in_skin)
      throw Error(path, where,
                  "vertex " + std::to_string(vertex) + " uses joint " + std::to_string(local) +
                      " of a skin with " + std::to_string(skin.joints.size()) + " joints");
    if (!(w > 0) && !in_skin) ++missing;
    key.add(w > 0 ? state.skeleton_of_node[skin.joints[local]] : -1, w);
  }
  if (key.end_vertex() > 0) {
    const auto [sum, positive] = validator_sum(weights, sets);
    key.check_sum(std::abs(static_cast<double>(sum) - 1.0),
                  weight_sum_tolerance_per_weight * static_cast<double>(positive));
  }
  return missing;
}

// The answer key of a primitive: every JOINTS_k / WEIGHTS_k pair, merged by joint, renormalised;
// what was repaired goes to `repairs` with its place.
void read_primitive_weights(const Document& doc, const TrianglePrimitive& part,
                            const ReskinState& state, AnswerKey& key, WeightSlice& slice,
                            WeightRepairs& repairs, const std::string& path) {
  const gltf_detail::Primitive& prim = doc.meshes[part.mesh][part.primitive];
  const std::string where = primitive_place(part.mesh, part.primitive);
  const std::size_t n = part.vertices, sets = part.sets;
  if (sets == 0) {
    repairs.without_weights.add(1, where);
    repairs.no_weight.add(n, where);
    for (std::size_t v = 0; v < n; ++v) key.end_vertex();
    return;
  }
  const AnswerKeyRepairs before = key.repairs();
  std::size_t missing = 0;
  for (std::size_t first = 0; first < n; first += WeightSlice::vertices) {
    const std::size_t count = std::min(WeightSlice::vertices, n - first);
    slice.load(doc, prim, sets, first, count);
    for (std::size_t v = 0; v < count; ++v)
      missing += read_vertex_weights(slice, v, sets, doc.skins[part.skin], state, key, first + v,
                                     where, path);
  }
  const AnswerKeyRepairs& after = key.repairs();
  const std::string weights_at = attribute_place(prim, "WEIGHTS_", sets, where);
  const std::string joints_at = attribute_place(prim, "JOINTS_", sets, where);
  repairs.off_sum.add(after.off_sum - before.off_sum, weights_at);
  repairs.negative.add(after.negative - before.negative, weights_at);
  repairs.repeated.add(after.repeated - before.repeated, joints_at);
  repairs.zero_on_missing.add(missing, joints_at);
  repairs.no_weight.add(after.unweighted - before.unweighted, weights_at);
  repairs.not_finite.add(after.not_finite - before.not_finite, weights_at);
}

// One warning per kind of weight repaired, with its count and places.
void warn_weight_repairs(const WeightRepairs& r, double worst_sum_error, SkinnedFile& out) {
  char worst[32];
  std::snprintf(worst, sizeof worst, "%.3g", worst_sum_error);
  std::vector<std::string>& w = out.warnings;
  if (r.off_sum.count)
    w.push_back(std::to_string(r.off_sum.count) +
                " vertices have weights that do not sum to 1 (off by up to " + worst + ")" +
                r.off_sum.where() + ": renormalised");
  if (r.repeated.count)
    w.push_back(std::to_string(r.repeated.count) + " vertices name one joint twice" +
                r.repeated.where() + ": its weights added up");
  if (r.negative.count)
    w.push_back(std::to_string(r.negative.count) + " negative weights" + r.negative.where() +
                ": taken as 0");
  if (r.zero_on_missing.count)
    w.push_back(std::to_string(r.zero_on_missing.count) +
                " zero weights name a joint their skin lacks" + r.zero_on_missing.where() +
                ": ignored");
  if (r.without_weights.count)
    w.push_back(std::to_string(r.without_weights.count) +
                " skinned primitives have no JOINTS_0/WEIGHTS_0" + r.without_weights.where());
  if (r.no_weight.count)
    w.push_back(std::to_string(r.no_weight.count) + " vertices have no weight in the file" +
                r.no_weight.where());
}

// The joints no vertex of the file weights, per skin and by name: kept in the skeleton.
void warn_unused_joints(const Document& doc, const ReskinState& state,
                        const std::vector<char>& joint_has_weight, SkinnedFile& out) {
  std::vector<std::string> unused, unused_skins;
  for (std::size_t s = 0; s < doc.skins.size(); ++s) {
    std::size_t in_skin = 0;
    for (int node : doc.skins[s].joints)
      in_skin += joint_has_weight[state.skeleton_of_node[node]] ? 0 : 1;
    if (in_skin)
      unused_skins.push_back(skin_label(doc.skins[s], s) + ": " + std::to_string(in_skin) + " of " +
                             std::to_string(doc.skins[s].joints.size()));
  }
  const std::size_t joint_count = joint_has_weight.size();
  for (std::size_t j = 0; j < joint_count; ++j)
    if (!joint_has_weight[j]) unused.push_back(out.rig.skeleton[j].id);
  if (!unused.empty())
    out.warnings.push_back(std::to_string(unused.size()) + " of " + std::to_string(joint_count) +
                           " joints carry no weight in the file (" + list_names(unused_skins, 4) +
                           "): " + list_names(unused) +
                           "; kept in the skeleton, where re-skinning may give them shells");
}

// The mesh (positions in the reference space, triangles) and the answer key, primitive by
// primitive, and the warnings about the file's weights.
void read_primitives(const Document& doc, const ReskinState& state, SkinnedFile& out,
                     const std::string& path) {
  const std::vector<TrianglePrimitive> parts = skinned_triangle_primitives(doc, path);
  allocate(parts, out, path);
  AnswerKey key(out.answer_key, out.rig.skeleton.size());
  WeightSlice slice;
  WeightRepairs repairs;
  std::size_t vertex_base = 0, corner_base = 0;
  for (const TrianglePrimitive& part : parts) {
    out.primitives.push_back({part.node, part.mesh, part.primitive, part.skin,
                              static_cast<std::uint32_t>(vertex_base),
                              static_cast<std::uint32_t>(part.vertices)});
    read_positions(doc, part, state.to_ref[part.skin], vertex_base, out.mesh, path);
    read_triangles(doc, part, vertex_base, corner_base, out.mesh, path);
    read_primitive_weights(doc, part, state, key, slice, repairs, path);
    vertex_base += part.vertices;
    corner_base += part.corners;
  }
  out.answer_key_sums = key.off_sums();
  out.not_finite_weights = {key.not_finite_vertices(), list_names(repairs.not_finite.places, 4)};
  out.negative_weights = {key.negative_vertices(), list_names(repairs.negative.places, 4)};
  warn_weight_repairs(repairs, key.repairs().worst_sum_error, out);
  warn_unused_joints(doc, state, key.joint_has_weight(), out);
}

}  // namespace

SkinnedFile read_skinned_gltf(const std::string& path) {
  auto source = std::make_shared<GltfSource>();
  source->document = gltf_detail::load_document(path);
  refuse_compressed_geometry(*source->document, path);      // meshopt, before any decoding
  gltf_detail::decode_draco_primitives(*source->document);  // KHR_draco_mesh_compression
  const Document& doc = *source->document;
  ReskinState& state = source->state;
  SkinnedFile out;
  const std::vector<int> parent_of = node_parents(doc, path);
  const std::vector<SkinBinds> skins = read_skin_binds(doc, parent_of, state, out, path);
  align_skins(skins, state, out, path);
  read_skeleton(doc, skins, parent_of, state, out, path);
  read_primitives(doc, state, out, path);
  out.document = std::move(source);
  return out;
}

}  // namespace autorig
