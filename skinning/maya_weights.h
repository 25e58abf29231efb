// Maya's deformerWeights XML, so that autorig's weights load into a skinCluster with
//   deformerWeights -import -method "index" -deformer "skinCluster1" -path DIR "FILE.xml"
// (or Edit Deformers > Import Deformer Weights).
//
// What Maya itself writes with `deformerWeights -export` for a skinCluster, and what this follows:
//
//   <?xml version="1.0"?>
//   <deformerWeight>
//     <headerInfo fileName="..." worldMatrix="1.000000 0.000000 ... 1.000000 "/>
//     <shape name="bodyShape" group="0" stride="3" size="N" max="N">
//       <point index="0" value="x y z"/>                  one per vertex, 0 .. N-1, in order
//     </shape>
//     <weights deformer="skinCluster1" source="JOINT" shape="bodyShape" layer="L"
//              defaultValue="0.000" size="K" max="M">
//       <point index="v" value="w"/>                      the joint's non-zero weights only
//     </weights>
//     ... one <weights> per influence
//   </deformerWeight>
//
// - headerInfo: Maya puts the scene's file name and the shape's world matrix (16 numbers, row by
//   row, each followed by a space). autorig has no scene: fileName is the mesh the weights were
//   made from, and the matrix is the identity, because the points are written where autorig read
//   them (the world space the joints were placed in).
// - shape: the point cloud of the deformer's input geometry (for a skinCluster, the bind pose),
//   used by the "nearest" and "barycentric" import methods; "index" (the one to use here, since
//   the mesh is the same) maps by vertex number. stride is 3 (x y z); size and max are both the
//   vertex count, as Maya writes them. `group` is the index of the groupId node that ties the shape
//   to the deformer in Maya's scene; autorig has no scene and writes `group` from the options (0
//   by default). Every vertex is written, in the mesh's own order.
// - weights: one element per influence, `layer` being the influence's index in the skinCluster.
//   Only values other than defaultValue are written (Maya's rule: the skinCluster default is 0, so
//   vertices a joint does not move are left out). size is the number of <point> children, max the
//   highest vertex index among them (0 when there is none). Maya writes defaultValue as "0.000".
// - Numbers: Maya writes weights with -weightPrecision decimals (3 by default, which would round a
//   smooth weight of 0.3333 to 0.333); this writes `weight_precision` decimals (6 by default, the
//   precision of a float weight) and point coordinates with 6 decimals.
//
// Influences with no weights: Maya's import only writes weights to influences the skinCluster
// already has, matched by the `source` name, and the skinCluster must be created with its
// influences before the import. So every joint of the skeleton gets a <weights> element, the ones
// that move no vertex too (size="0", no <point>), in skeleton order with layer = skeleton index:
// the file lists the complete influence set a skinCluster needs, in the order the Maya bridge
// (bridges/maya) creates it, and a script reading it can create the skinCluster from it alone.
//
// Names: Maya node names allow only letters, digits and '_', and must not start with a digit;
// maya_node_names() turns each joint ID into such a name (other characters become '_', a leading
// digit gets a '_' in front, and a name already taken gets _1, _2 ... appended) and the XML uses
// those, so `source` equals the joint name the Maya bridge creates (it applies the same rule).
#pragma once

#include <string>
#include <vector>

#include "framework/skeleton.h"
#include "skinning/mesh.h"
#include "skinning/weights.h"

namespace autorig {

struct MayaWeightsOptions {
  std::string shape;  // <shape name>, <weights shape>; empty: maya_shape_name(mesh.file)
  std::string deformer = "skinCluster1";
  std::string file_name;     // <headerInfo fileName>; empty: mesh.file
  int group = 0;             // <shape group>
  int weight_precision = 6;  // decimals of a weight
};

// A Maya-legal name for every joint, in skeleton order, unique (see above).
std::vector<std::string> maya_node_names(const Skeleton& skeleton);
// The same for joint IDs given in order (the Python module's, for the Maya bridge).
std::vector<std::string> maya_node_names(const std::vector<std::string>& ids);

// The Maya-legal shape name for a mesh file: "out/brachur_mesh.obj" -> "brachur_meshShape".
std::string maya_shape_name(const std::string& mesh_file);

// The whole XML file. `weights` must have one entry list per mesh vertex; throws Error when it does
// not, when a name option is not a Maya-legal name, or when weight_precision is outside 1..9.
std::string maya_weights_xml(const Mesh& mesh, const Skeleton& skeleton, const Weights& weights,
                             const MayaWeightsOptions& options = {});

// True for a Maya-legal node name: [A-Za-z_][A-Za-z0-9_]*, or several such names joined by ':'
// (a namespace, "rig:skinCluster1"), as the shape and deformer options may be.
bool is_maya_node_name(const std::string& name);

}  // namespace autorig
