// Maya's deformerWeights XML (skinning/maya_weights.h): it parses, it has the documented elements
// and attributes in the documented order, every vertex is in <shape> in the mesh's order, the
// weights read back equal the weights given, joints with no weights still get their <weights>
// element, names are made Maya-legal the documented way, and bad input is refused.
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/error.h"
#include "rigid_test_helpers.h"
#include "skinning/maya_weights.h"
#include "skinning/pipeline.h"
#include "xml_tree.h"

using namespace rigid_test;

namespace {

using xml_test::Element;

autorig::Skeleton chain3() {
  return skeleton({{"root", "", Vec3(0, 0, 0)},
                   {"mid", "root", Vec3(0, 10, 0)},
                   {"tip", "mid", Vec3(0, 20, 0)}});
}

// Five vertices in no particular spatial order, so that "in order" means the mesh's order.
Mesh five_points() {
  Mesh mesh;
  mesh.file = "meshes/five.obj";
  for (const Vec3& p :
       {Vec3(3, 1, -2), Vec3(-1.5, 0.25, 7), Vec3(0, 0, 0), Vec3(10, -4, 0.125), Vec3(-0.5, 9, 2)})
    add_vertex(mesh, p);
  mesh.add_face({0, 1, 2});
  mesh.add_face({2, 3, 4});
  return mesh;
}

// Vertices 0, 2 and 4 rigid on "root", 1 smooth between "root" and "tip", 3 on "tip"; "mid" none.
autorig::Weights mixed_weights() {
  autorig::Weights w;
  w.start = {0, 1, 3, 4, 5, 6};
  w.influences = {{0, 1.0f}, {0, 0.3f}, {2, 0.7f}, {0, 1.0f}, {2, 1.0f}, {0, 1.0f}};
  return w;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  const char* p = text.c_str();
  char* end = nullptr;
  for (double v = std::strtod(p, &end); end != p; v = std::strtod(p, &end)) {
    out.push_back(v);
    p = end;
  }
  EXPECT_EQ(std::string(p).find_first_not_of(' '), std::string::npos) << "junk in '" << text << "'";
  return out;
}

// The weights the file gives: vertex -> (layer -> weight).
std::map<std::size_t, std::map<std::size_t, double>> read_back(const Element& root) {
  std::map<std::size_t, std::map<std::size_t, double>> out;
  for (const Element& e : root.children)
    if (e.name == "weights")
      for (const Element& p : e.children)
        out[std::stoul(p.at("index"))][std::stoul(e.at("layer"))] = std::stod(p.at("value"));
  return out;
}

}  // namespace

TEST(MayaWeightsXml, HasTheDocumentedStructure) {
  const Mesh mesh = five_points();
  const autorig::Skeleton sk = chain3();
  const std::string text = autorig::maya_weights_xml(mesh, sk, mixed_weights());
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>\n", 0), 0u);
  const Element root = xml_test::parse(text);
  ASSERT_EQ(root.name, "deformerWeight");
  EXPECT_TRUE(root.attributes.empty());
  ASSERT_EQ(root.children.size(), 1u + 1u + 3u);  // headerInfo, shape, one weights per joint

  const Element& header = root.children[0];
  ASSERT_EQ(header.name, "headerInfo");
  EXPECT_EQ(header.attribute_names(), (std::vector<std::string>{"fileName", "worldMatrix"}));
  EXPECT_EQ(header.at("fileName"), "meshes/five.obj");
  EXPECT_EQ(numbers(header.at("worldMatrix")),
            (std::vector<double>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
  EXPECT_TRUE(header.children.empty());

  const Element& shape = root.children[1];
  ASSERT_EQ(shape.name, "shape");
  EXPECT_EQ(shape.attribute_names(),
            (std::vector<std::string>{"name", "group", "stride", "size", "max"}));
  EXPECT_EQ(shape.at("name"), "fiveShape");
  EXPECT_EQ(shape.at("group"), "0");
  EXPECT_EQ(shape.at("stride"), "3");
  EXPECT_EQ(shape.at("size"), "5");
  EXPECT_EQ(shape.at("max"), "5");

  const std::vector<std::string> sources = {"root", "mid", "tip"};
  const std::vector<std::string> sizes = {"4", "0", "2"}, maxes = {"4", "0", "3"};
  for (std::size_t j = 0; j < 3; ++j) {
    const Element& w = root.children[2 + j];
    ASSERT_EQ(w.name, "weights");
    EXPECT_EQ(w.attribute_names(), (std::vector<std::string>{"deformer", "source", "shape", "layer",
                                                             "defaultValue", "size", "max"}));
    EXPECT_EQ(w.at("deformer"), "skinCluster1");
    EXPECT_EQ(w.at("source"), sources[j]);
    EXPECT_EQ(w.at("shape"), "fiveShape");
    EXPECT_EQ(w.at("layer"), std::to_string(j));
    EXPECT_EQ(w.at("defaultValue"), "0.000");
    EXPECT_EQ(w.at("size"), sizes[j]) << sources[j];
    EXPECT_EQ(w.at("max"), maxes[j]) << sources[j];
    EXPECT_EQ(std::to_string(w.children.size()), w.at("size"));
    std::size_t previous = 0;
    for (std::size_t k = 0; k < w.children.size(); ++k) {
      const Element& p = w.children[k];
      EXPECT_EQ(p.name, "point");
      EXPECT_EQ(p.attribute_names(), (std::vector<std::string>{"index", "value"}));
      std::size_t index = std::stoul(p.at("index"));
      if (k > 0) {
        EXPECT_GT(index, previous) << "points in vertex order";
      }
      previous = index;
    }
  }
  // The joint that moves nothing is still an influence, with no points.
  EXPECT_TRUE(root.children[3].children.empty());
}

TEST(MayaWeightsXml, ListsEveryVertexInTheMeshsOrder) {
  const Mesh mesh = five_points();
  const Element root = xml_test::parse(autorig::maya_weights_xml(mesh, chain3(), mixed_weights()));
  const Element& shape = root.children.at(1);
  ASSERT_EQ(shape.children.size(), mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Element& p = shape.children[v];
    EXPECT_EQ(p.name, "point");
    EXPECT_EQ(p.at("index"), std::to_string(v));
    std::vector<double> xyz = numbers(p.at("value"));
    ASSERT_EQ(xyz.size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(xyz[c], mesh.positions[v][c], 1e-6) << "vertex " << v;
  }
}

TEST(MayaWeightsXml, WeightsReadBackAsGiven) {
  const Mesh mesh = five_points();
  const autorig::Weights w = mixed_weights();
  const auto back = read_back(xml_test::parse(autorig::maya_weights_xml(mesh, chain3(), w)));
  ASSERT_EQ(back.size(), mesh.vertex_count()) << "every vertex has a weight";
  for (std::size_t v = 0; v < w.vertex_count(); ++v) {
    const auto& got = back.at(v);
    ASSERT_EQ(got.size(), w.start[v + 1] - w.start[v]) << "vertex " << v;
    double sum = 0;
    for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i) {
      const autorig::Influence& inf = w.influences[i];
      EXPECT_NEAR(got.at(inf.joint), inf.weight, 5e-7) << "vertex " << v;
      sum += got.at(inf.joint);
    }
    EXPECT_NEAR(sum, 1.0, 1e-6);
  }
}

TEST(MayaWeightsXml, WeightPrecisionIsTheDecimalsWritten) {
  autorig::MayaWeightsOptions options;
  options.weight_precision = 3;
  const Element root =
      xml_test::parse(autorig::maya_weights_xml(five_points(), chain3(), mixed_weights(), options));
  EXPECT_EQ(root.children.at(2).children.at(1).at("value"), "0.300");
  EXPECT_EQ(root.children.at(4).children.at(0).at("value"), "0.700");
  options.weight_precision = 0;
  EXPECT_THROW(autorig::maya_weights_xml(five_points(), chain3(), mixed_weights(), options),
               autorig::Error);
}

TEST(MayaWeightsXml, RigidSkinOfAMeshRoundTrips) {
  // The pipeline's own weights on two boxes along the chain: every vertex on exactly one joint.
  Mesh mesh;
  mesh.file = "two_boxes.obj";
  add_split_box(mesh, Vec3(-1, 1, -1), Vec3(1, 8, 1));
  add_split_box(mesh, Vec3(-1, 11, -1), Vec3(1, 18, 1));
  autorig::Rig rig;
  rig.skeleton = chain3();
  rig.chains = hierarchy_chains(rig.skeleton);
  const autorig::RigidSkinResult result = autorig::rigid_skin(mesh, rig, {});
  const Element root =
      xml_test::parse(autorig::maya_weights_xml(mesh, rig.skeleton, result.weights));
  const auto back = read_back(root);
  ASSERT_EQ(back.size(), mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    ASSERT_EQ(back.at(v).size(), 1u);
    const autorig::Influence& inf = result.weights.influences[result.weights.start[v]];
    EXPECT_EQ(back.at(v).begin()->first, static_cast<std::size_t>(inf.joint));
    EXPECT_EQ(back.at(v).begin()->second, 1.0);
  }
}

TEST(MayaWeightsXml, NamesAreConfigurableAndEscaped) {
  autorig::MayaWeightsOptions options;
  options.shape = "rig:bodyShape";
  options.deformer = "rig:skinCluster7";
  options.file_name = "a \"quoted\" <name> & more";
  options.group = 27;
  const Element root =
      xml_test::parse(autorig::maya_weights_xml(five_points(), chain3(), mixed_weights(), options));
  EXPECT_EQ(root.children.at(0).at("fileName"), options.file_name);
  EXPECT_EQ(root.children.at(1).at("name"), "rig:bodyShape");
  EXPECT_EQ(root.children.at(1).at("group"), "27");
  for (std::size_t j = 2; j < root.children.size(); ++j) {
    EXPECT_EQ(root.children[j].at("deformer"), "rig:skinCluster7");
    EXPECT_EQ(root.children[j].at("shape"), "rig:bodyShape");
  }
  for (const char* bad : {"", "2body", "body Shape", "a::b", "body-shape"}) {
    options.deformer = bad;
    EXPECT_THROW(autorig::maya_weights_xml(five_points(), chain3(), mixed_weights(), options),
                 autorig::Error)
        << bad;
  }
}

TEST(MayaWeightsXml, JointNamesBecomeLegalAndUniqueMayaNames) {
  const autorig::Skeleton sk = skeleton({{"arm.L", "", Vec3(0, 0, 0)},
                                         {"arm_L", "arm.L", Vec3(0, 1, 0)},
                                         {"2nd joint", "arm_L", Vec3(0, 2, 0)},
                                         {"arm-L", "2nd joint", Vec3(0, 3, 0)},
                                         {"ok_C_1", "arm-L", Vec3(0, 4, 0)}});
  EXPECT_EQ(autorig::maya_node_names(sk),
            (std::vector<std::string>{"arm_L", "arm_L_1", "_2nd_joint", "arm_L_2", "ok_C_1"}));
  for (const std::string& name : autorig::maya_node_names(sk))
    EXPECT_TRUE(autorig::is_maya_node_name(name));
  EXPECT_EQ(autorig::maya_shape_name("out/brachur mesh.v2.obj"), "brachur_mesh_v2Shape");
  EXPECT_EQ(autorig::maya_shape_name("3d.obj"), "_3dShape");
}

TEST(MayaWeightsXml, RefusesWeightsThatDoNotFitTheMeshOrSkeleton) {
  autorig::Weights short_weights = autorig::Weights::rigid({0, 0, 0});
  EXPECT_THROW(autorig::maya_weights_xml(five_points(), chain3(), short_weights), autorig::Error);
  autorig::Weights bad_joint = autorig::Weights::rigid({0, 0, 5, 0, 0});
  EXPECT_THROW(autorig::maya_weights_xml(five_points(), chain3(), bad_joint), autorig::Error);
}

TEST(XmlTestReader, RejectsWhatIsNotWellFormedOrHoldsText) {
  // The checker the tests above rely on must be able to fail.
  for (const char* bad : {"<a>", "<a></b>", "<a x=\"1\" x=\"2\"/>", "<a x=1/>", "<a/><b/>",
                          "<a>text</a>", "<a x=\"&bogus;\"/>", "<a x=\"<\"/>", "<ax=\"1\"/>"})
    EXPECT_THROW(xml_test::parse(bad), std::runtime_error) << bad;
  EXPECT_EQ(xml_test::parse("<?xml version=\"1.0\"?>\n<a k='v &amp; w'><b/></a>\n").at("k"),
            "v & w");
}
