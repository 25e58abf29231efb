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
// - joints that carry no weight in the file: kept in the skeleton (a helper or an end joint is
//   still a joint, and re-skinning never reads the file's weights);
// - a skin without inverseBindMatrices: the spec's default is the identity, which would put every
//   joint at the mesh's origin, yet files that omit them (hand-made, or from exporters that skip
//   them when the rest pose is the bind pose) display correctly only when the joints' world
//   transforms, as the nodes stand, are the bind pose; so that is what is read: each joint's bind
//   matrix is its world transform, and the re-skinned file gets the matching inverseBindMatrices
//   (Document::repaired_ibm), so that every viewer shows the mesh as it is stored.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "framework/error.h"
#include "skinning/big_arrays.h"
#include "skinning/gltf_document.h"
#include "skinning/gltf_io.h"
#include "skinning/skinned_read_detail.h"

namespace autorig {

using gltf_detail::Document;
using gltf_detail::Mat4;
using gltf_detail::pointer;

namespace {

using skinned_read_detail::inverse_or_throw;
using skinned_read_detail::list_names;
using skinned_read_detail::rotation_of;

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

void append_floats(std::vector<float>& out, const Mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out.push_back(static_cast<float>(m(r, c)));
}

}  // namespace

SkinnedFile read_skinned_gltf(const std::string& path) {
  std::unique_ptr<Document> doc_owner = gltf_detail::load_document(path);
  Document& doc = *doc_owner;
  SkinnedFile out;
  const std::size_t node_count = doc.nodes.size();

  if (doc.doc.contains("extensionsRequired") && doc.doc["extensionsRequired"].is_array())
    for (const auto& ext : doc.doc["extensionsRequired"])
      if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" ||
          ext == "KHR_meshopt_compression")
        throw Error(path, "/extensionsRequired",
                    "compressed geometry (" + ext.get<std::string>() +
                        ") is not supported; export without it");

  // The node hierarchy: one parent per node, no cycles.
  std::vector<int> parent_of(node_count, -1);
  for (std::size_t n = 0; n < node_count; ++n)
    for (int child : doc.nodes[n].children) {
      if (parent_of[child] >= 0)
        throw Error(path, pointer("nodes", static_cast<std::size_t>(child)),
                    "the node has two parents");
      parent_of[child] = static_cast<int>(n);
    }
  for (std::size_t n = 0; n < node_count; ++n) {
    std::size_t steps = 0;
    for (int p = parent_of[n]; p >= 0; p = parent_of[p])
      if (++steps > node_count)
        throw Error(path, pointer("nodes", n), "the node hierarchy has a cycle");
  }

  // Skins: their joints and bind matrices (the inverse of the inverse bind matrices).
  const std::size_t skin_count = doc.skins.size();
  if (skin_count == 0) throw Error(path, "", "the file has no skin: nothing to re-skin");
  std::vector<std::vector<Mat4>> bind(skin_count);
  std::vector<std::unordered_map<int, std::size_t>> slot_of_node(
      skin_count);  // node -> its (last) place in the skin
  std::vector<float> matrices;
  std::vector<Mat4> world;  // per node, as the nodes stand; made for the first skin without IBMs
  auto find_world_transforms = [&] {
    if (!world.empty()) return;
    world.assign(node_count, Mat4::Identity());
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
  };
  doc.repaired_ibm.assign(skin_count, {});
  std::vector<std::string> without_ibm;
  for (std::size_t s = 0; s < skin_count; ++s) {
    const gltf_detail::Skin& skin = doc.skins[s];
    const std::string where = pointer("skins", s);
    if (skin.joints.empty()) throw Error(path, where, "the skin has no joints");
    for (std::size_t k = 0; k < skin.joints.size(); ++k) slot_of_node[s][skin.joints[k]] = k;
    bind[s].assign(skin.joints.size(), Mat4::Identity());
    if (skin.inverse_bind_matrices < 0) {
      // The joints' world transforms are the bind pose (see the top of this file).
      find_world_transforms();
      std::vector<float>& ibm = doc.repaired_ibm[s];
      ibm.reserve(16 * skin.joints.size());
      for (std::size_t k = 0; k < skin.joints.size(); ++k) {
        const auto node = static_cast<std::size_t>(skin.joints[k]);
        bind[s][k] = world[node];
        append_floats(
            ibm, inverse_or_throw(world[node], path,
                                  pointer("nodes", node) + " (joint " + std::to_string(k) + " of " +
                                      where + ", which has no inverseBindMatrices)"));
      }
      without_ibm.push_back(skin_label(skin, s));
      continue;
    }
    std::size_t count = gltf_detail::accessor(doc, skin.inverse_bind_matrices).count;
    if (count < skin.joints.size())
      throw Error(path, where + "/inverseBindMatrices",
                  std::to_string(count) + " matrices for " + std::to_string(skin.joints.size()) +
                      " joints");
    matrices.resize(skin.joints.size() * 16);
    gltf_detail::decode_floats(doc, skin.inverse_bind_matrices, 16, matrices.data(), 0,
                               skin.joints.size());
    for (std::size_t k = 0; k < skin.joints.size(); ++k)
      bind[s][k] =
          inverse_or_throw(matrix_from_floats(matrices.data() + 16 * k), path,
                           where + "/inverseBindMatrices (joint " + std::to_string(k) + ")");
  }
  if (!without_ibm.empty())
    out.warnings.push_back(
        std::to_string(without_ibm.size()) + " of " + std::to_string(skin_count) +
        " skins have no inverseBindMatrices (" + list_names(without_ibm, 4) +
        "): the joints' world transforms in the file are taken as the bind pose, not the glTF "
        "default (the identity, every joint at the origin); a re-skinned file gets the matching "
        "inverseBindMatrices");
  auto bind_of = [&](std::size_t s, int n) -> const Mat4& {
    return bind[s][slot_of_node[s].at(n)];
  };

  // to_ref, exactly as the referee finds it.
  doc.to_ref.assign(skin_count, Mat4::Identity());
  std::vector<std::size_t> aligned{0};
  std::vector<bool> is_aligned(skin_count, false);
  is_aligned[0] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < skin_count; ++s) {
      if (is_aligned[s]) continue;
      for (std::size_t r : std::vector<std::size_t>(aligned)) {
        const auto& joints = doc.skins[s].joints;
        auto shared = std::find_if(joints.begin(), joints.end(),
                                   [&](int n) { return slot_of_node[r].count(n) > 0; });
        if (shared == joints.end()) continue;
        doc.to_ref[s] = doc.to_ref[r] * bind_of(r, *shared) *
                        inverse_or_throw(bind_of(s, *shared), path, pointer("skins", s));
        aligned.push_back(s);
        is_aligned[s] = true;
        changed = true;
        break;
      }
    }
  }
  for (std::size_t s = 0; s < skin_count; ++s)
    if (!is_aligned[s])
      out.warnings.push_back(
          "skin " + std::to_string(s) +
          " shares no joint with the first skin: its meshes are taken as stored");

  // The joints: the union by node, in skin order (the referee's numbering).
  std::vector<int> union_nodes;
  std::vector<int> union_of_node(node_count, -1);
  std::vector<Mat4> union_bind;
  for (std::size_t s = 0; s < skin_count; ++s)
    for (int n : doc.skins[s].joints)
      if (union_of_node[n] < 0) {
        union_of_node[n] = static_cast<int>(union_nodes.size());
        union_nodes.push_back(n);
        union_bind.push_back(doc.to_ref[s] * bind_of(s, n));
      }
  const std::size_t joint_count = union_nodes.size();
  std::vector<int> union_parent(joint_count, -1);
  for (std::size_t j = 0; j < joint_count; ++j) {
    int p = parent_of[union_nodes[j]];
    while (p >= 0 && union_of_node[p] < 0) p = parent_of[p];
    union_parent[j] = p >= 0 ? union_of_node[p] : -1;
  }

  // Parents first: the union order, a joint listed before its parent moved after it (a node
  // tree has no cycle).
  const ParentsFirst sorted = parents_first(union_parent);
  const std::vector<int>& order = sorted.order;
  const std::vector<int>& skeleton_of_union = sorted.place;

  std::unordered_set<std::string> taken;
  for (int n : union_nodes) taken.insert(doc.nodes[n].name);
  std::unordered_set<std::string> used_ids;
  std::vector<std::string> renamed;
  doc.skeleton_of_node.assign(node_count, -1);
  doc.joint_bind.resize(joint_count);
  out.joint_node.resize(joint_count);
  for (int u : order) {
    const int n = union_nodes[u];
    const std::string& node_name = doc.nodes[n].name;
    std::string id = node_name.empty() ? "joint" + std::to_string(u) : node_name;
    if (used_ids.count(id)) {
      const std::string base = id;
      int k = 2;
      do id = base + "_" + std::to_string(k++);
      while (used_ids.count(id) || taken.count(id));
      renamed.push_back("'" + base + "' (node " + std::to_string(n) + ") as '" + id + "'");
    }
    used_ids.insert(id);
    Joint joint;
    joint.id = id;
    int up = union_parent[u];
    joint.parent = up >= 0 ? skeleton_of_union[up] : -1;
    const Mat4& m = union_bind[u];
    joint.position = m.block<3, 1>(0, 3);
    joint.orientation = rotation_of(m);
    int index = out.rig.skeleton.add(std::move(joint));
    out.joint_node[index] = n;
    doc.skeleton_of_node[n] = index;
    doc.joint_bind[index] = m;
  }
  if (!renamed.empty()) out.warnings.push_back("joint names made unique: " + list_names(renamed));
  out.rig.name = std::filesystem::path(path).stem().string();
  out.rig.chains = ChainSet(out.rig.skeleton, chains_from_hierarchy(out.rig.skeleton));

  // The skinned triangle primitives: count first, so every array is allocated once.
  std::vector<TrianglePrimitive> parts;
  std::size_t total_vertices = 0, total_corners = 0, most_sets = 0;
  for (std::size_t n = 0; n < node_count; ++n) {
    const gltf_detail::Node& node = doc.nodes[n];
    if (node.mesh < 0 || node.skin < 0) continue;
    const auto& primitives = doc.meshes[node.mesh];
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const gltf_detail::Primitive& prim = primitives[p];
      if (prim.mode != gltf_detail::kTriangles) continue;
      const std::string where = pointer("meshes", static_cast<std::size_t>(node.mesh)) +
                                "/primitives/" + std::to_string(p);
      if (prim.compressed)
        throw Error(path, where,
                    "Draco-compressed geometry is not supported; export without compression");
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
      part.corners =
          prim.indices >= 0 ? gltf_detail::accessor(doc, prim.indices).count : part.vertices;
      if (part.corners % 3 != 0)
        throw Error(path, where,
                    std::to_string(part.corners) + " indices is not a whole number of triangles");
      while (prim.attribute("JOINTS_" + std::to_string(part.sets)) >= 0 &&
             prim.attribute("WEIGHTS_" + std::to_string(part.sets)) >= 0)
        ++part.sets;
      if (prim.attribute("JOINTS_" + std::to_string(part.sets)) >= 0 ||
          prim.attribute("WEIGHTS_" + std::to_string(part.sets)) >= 0)
        throw Error(path, where + "/attributes",
                    "JOINTS_" + std::to_string(part.sets) + " and WEIGHTS_" +
                        std::to_string(part.sets) + " must come together");
      for (std::size_t k = 0; k < part.sets; ++k)
        for (const char* name : {"JOINTS_", "WEIGHTS_"}) {
          int a = prim.attribute(name + std::to_string(k));
          if (gltf_detail::accessor(doc, a).count != part.vertices)
            throw Error(path, pointer("accessors", static_cast<std::size_t>(a)),
                        std::string(name) + std::to_string(k) +
                            " must have one element per vertex (" + std::to_string(part.vertices) +
                            ")");
        }
      total_vertices += part.vertices;
      total_corners += part.corners;
      most_sets = std::max(most_sets, part.sets);
      parts.push_back(part);
    }
  }
  if (parts.empty()) throw Error(path, "", "the file has no skinned triangle mesh");
  if (total_vertices >= 0xFFFFFFFFull || total_corners >= 0xFFFFFFFFull)
    throw Error(path, "", "the skinned meshes have more than 4 billion vertices or indices");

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
  Weights& key = out.answer_key;
  reserve_big(key.start, total_vertices + 1);
  key.start.push_back(0);
  reserve_big(key.influences,
              total_vertices * std::min<std::size_t>(4 * std::max<std::size_t>(most_sets, 1), 8));

  // Attributes are decoded a slice of vertices at a time, into small buffers that stay in cache.
  constexpr std::size_t slice = 16384;
  std::vector<std::uint32_t> joint_slice(slice * 4 * most_sets), joints_k(slice * 4);
  std::vector<float> weight_slice(slice * 4 * most_sets), weights_k(slice * 4);
  std::vector<Influence> merged;
  std::vector<char> joint_has_weight(joint_count, 0);
  Repairs off_sum, negative, repeated, zero_on_missing, without_weights, no_weight;
  double worst_sum_error = 0;
  std::size_t vertex_base = 0, corner_base = 0;
  for (const TrianglePrimitive& part : parts) {
    const gltf_detail::Primitive& prim = doc.meshes[part.mesh][part.primitive];
    const std::string where = pointer("meshes", static_cast<std::size_t>(part.mesh)) +
                              "/primitives/" + std::to_string(part.primitive);
    const std::size_t n = part.vertices;
    out.primitives.push_back({part.node, part.mesh, part.primitive, part.skin,
                              static_cast<std::uint32_t>(vertex_base),
                              static_cast<std::uint32_t>(n)});

    // Positions, into the reference space.
    if (n > 0)
      gltf_detail::decode_floats(doc, part.positions, 3, mesh.positions[vertex_base].data(), 0, n);
    const Mat4& to_ref = doc.to_ref[part.skin];
    const bool identity = to_ref == Mat4::Identity();
    for (std::size_t v = vertex_base; v < vertex_base + n; ++v) {
      Vec3f& p = mesh.positions[v];
      if (!p.allFinite())
        throw Error(
            path, pointer("accessors", static_cast<std::size_t>(part.positions)),
            "vertex " + std::to_string(v - vertex_base) + " has a position that is not finite");
      if (!identity)
        p = (to_ref.topLeftCorner<3, 3>() * p.cast<double>() + to_ref.block<3, 1>(0, 3))
                .cast<float>();
    }
    mesh.object.insert(mesh.object.end(), n, static_cast<std::uint32_t>(part.node));

    // Triangles.
    std::uint32_t* corners = mesh.face_vertices.data() + corner_base;
    if (part.indices >= 0) {
      if (part.corners > 0)
        gltf_detail::decode_uints(doc, part.indices, 1, corners, 0, part.corners);
      for (std::size_t c = 0; c < part.corners; ++c) {
        if (corners[c] >= n)
          throw Error(path, pointer("accessors", static_cast<std::size_t>(part.indices)),
                      "index " + std::to_string(corners[c]) +
                          " is out of range (the primitive has " + std::to_string(n) +
                          " vertices)");
        corners[c] += static_cast<std::uint32_t>(vertex_base);
      }
    } else {
      for (std::size_t c = 0; c < part.corners; ++c)
        corners[c] = static_cast<std::uint32_t>(vertex_base + c);
    }

    // The answer key: every JOINTS_k / WEIGHTS_k pair, merged by joint, renormalised.
    const gltf_detail::Skin& skin = doc.skins[part.skin];
    const std::size_t sets = part.sets, lanes = 4 * sets;
    if (sets == 0) {
      without_weights.add(1, where);
      no_weight.add(n, where);
      key.start.insert(key.start.end(), n, static_cast<std::uint32_t>(key.influences.size()));
    }
    std::size_t off_here = 0, negative_here = 0, repeated_here = 0, missing_here = 0,
                unweighted_here = 0;
    for (std::size_t first = 0; sets > 0 && first < n; first += slice) {
      const std::size_t count = std::min(slice, n - first);
      for (std::size_t k = 0; k < sets; ++k) {
        // Laid out per vertex: set 0's four lanes, then set 1's ...
        gltf_detail::decode_uints(doc, prim.attribute("JOINTS_" + std::to_string(k)), 4,
                                  joints_k.data(), first, count);
        gltf_detail::decode_floats(doc, prim.attribute("WEIGHTS_" + std::to_string(k)), 4,
                                   weights_k.data(), first, count);
        for (std::size_t v = 0; v < count; ++v)
          for (std::size_t c = 0; c < 4; ++c) {
            joint_slice[v * lanes + k * 4 + c] = joints_k[v * 4 + c];
            weight_slice[v * lanes + k * 4 + c] = weights_k[v * 4 + c];
          }
      }
      for (std::size_t v = 0; v < count; ++v) {
        merged.clear();
        double sum = 0;
        bool repeats = false;
        for (std::size_t lane = 0; lane < lanes; ++lane) {
          const float w = weight_slice[v * lanes + lane];
          const std::uint32_t local = joint_slice[v * lanes + lane];
          if (!std::isfinite(w))
            throw Error(path, where,
                        "vertex " + std::to_string(first + v) + " has a weight that is not finite");
          if (w < 0) ++negative_here;
          if (!(w > 0)) {
            if (local >= skin.joints.size()) ++missing_here;
            continue;
          }
          if (local >= skin.joints.size())
            throw Error(path, where,
                        "vertex " + std::to_string(first + v) + " uses joint " +
                            std::to_string(local) + " of a skin with " +
                            std::to_string(skin.joints.size()) + " joints");
          const int joint = doc.skeleton_of_node[skin.joints[local]];
          auto same = std::find_if(merged.begin(), merged.end(),
                                   [&](const Influence& i) { return i.joint == joint; });
          if (same != merged.end()) {
            same->weight += w;
            repeats = true;
          } else {
            merged.push_back({joint, w});
          }
          sum += w;
        }
        if (repeats) ++repeated_here;
        if (merged.empty()) {
          ++unweighted_here;
        } else {
          // The validator's sum: float32, lane 0 of every set, then lane 1 ...
          float validator_sum = 0;
          std::size_t positive = 0;
          for (std::size_t c = 0; c < 4; ++c)
            for (std::size_t k = 0; k < sets; ++k) {
              const float w = weight_slice[v * lanes + k * 4 + c];
              if (w > 0) {
                validator_sum += w;
                ++positive;
              }
            }
          const double error = std::abs(static_cast<double>(validator_sum) - 1.0);
          if (error > weight_sum_tolerance_per_weight * static_cast<double>(positive)) {
            ++off_here;
            worst_sum_error = std::max(worst_sum_error, error);
          }
          for (Influence& i : merged) {
            i.weight = static_cast<float>(i.weight / sum);
            joint_has_weight[i.joint] = 1;
            key.influences.push_back(i);
          }
        }
        key.start.push_back(static_cast<std::uint32_t>(key.influences.size()));
      }
    }
    if (sets > 0) {
      const std::string weights_at = attribute_place(prim, "WEIGHTS_", sets, where);
      const std::string joints_at = attribute_place(prim, "JOINTS_", sets, where);
      off_sum.add(off_here, weights_at);
      negative.add(negative_here, weights_at);
      repeated.add(repeated_here, joints_at);
      zero_on_missing.add(missing_here, joints_at);
      no_weight.add(unweighted_here, weights_at);
    }
    vertex_base += n;
    corner_base += part.corners;
  }
  char worst[32];
  std::snprintf(worst, sizeof worst, "%.3g", worst_sum_error);
  if (off_sum.count)
    out.warnings.push_back(std::to_string(off_sum.count) +
                           " vertices have weights that do not sum to 1 (off by up to " + worst +
                           ")" + off_sum.where() + ": renormalised");
  if (repeated.count)
    out.warnings.push_back(std::to_string(repeated.count) + " vertices name one joint twice" +
                           repeated.where() + ": its weights added up");
  if (negative.count)
    out.warnings.push_back(std::to_string(negative.count) + " negative weights" + negative.where() +
                           ": taken as 0");
  if (zero_on_missing.count)
    out.warnings.push_back(std::to_string(zero_on_missing.count) +
                           " zero weights name a joint their skin lacks" + zero_on_missing.where() +
                           ": ignored");
  if (without_weights.count)
    out.warnings.push_back(std::to_string(without_weights.count) +
                           " skinned primitives have no JOINTS_0/WEIGHTS_0" +
                           without_weights.where());
  if (no_weight.count)
    out.warnings.push_back(std::to_string(no_weight.count) +
                           " vertices have no weight in the file" + no_weight.where());
  std::vector<std::string> unused;
  std::vector<std::string> unused_skins;
  for (std::size_t s = 0; s < skin_count; ++s) {
    std::size_t in_skin = 0;
    for (int node : doc.skins[s].joints)
      in_skin += joint_has_weight[doc.skeleton_of_node[static_cast<std::size_t>(node)]] ? 0 : 1;
    if (in_skin)
      unused_skins.push_back(skin_label(doc.skins[s], s) + ": " + std::to_string(in_skin) + " of " +
                             std::to_string(doc.skins[s].joints.size()));
  }
  for (std::size_t j = 0; j < joint_count; ++j)
    if (!joint_has_weight[j]) unused.push_back(out.rig.skeleton[j].id);
  if (!unused.empty())
    out.warnings.push_back(std::to_string(unused.size()) + " of " + std::to_string(joint_count) +
                           " joints carry no weight in the file (" + list_names(unused_skins, 4) +
                           "): " + list_names(unused) +
                           "; kept in the skeleton, where re-skinning may give them shells");

  out.document = std::shared_ptr<Document>(std::move(doc_owner));
  return out;
}

}  // namespace autorig
