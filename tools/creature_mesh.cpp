#include "creature_mesh.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "framework/rig_template.h"

namespace autorig::tools {
namespace {

constexpr double pi = std::numbers::pi;

// Where a piece lies: an origin, the axis it runs along, and two axes across it.
struct Frame {
  Vec3 origin = Vec3::Zero(), along = Vec3::UnitZ(), u = Vec3::UnitX(), v = Vec3::UnitY();

  Vec3 at(double t, double angle, double radius_u, double radius_v) const {
    return origin + t * along + radius_u * std::cos(angle) * u + radius_v * std::sin(angle) * v;
  }
};

// A frame whose `along` is `axis` (unit length); u and v from the world axis least aligned with it.
Frame frame_along(const Vec3& origin, const Vec3& axis) {
  Vec3 reference = Vec3::UnitX();
  if (std::abs(axis.y()) < std::abs(axis.dot(reference))) reference = Vec3::UnitY();
  if (std::abs(axis.z()) < std::abs(axis.dot(reference))) reference = Vec3::UnitZ();
  Frame f;
  f.origin = origin;
  f.along = axis;
  f.u = axis.cross(reference).normalized();
  f.v = axis.cross(f.u).normalized();
  return f;
}

// A fixed-seed generator with the few draws the pieces need, taken straight from the engine's
// standardised output (std::uniform_*_distribution may differ between standard libraries).
class Dice {
 public:
  explicit Dice(std::uint32_t seed) : engine_(seed) {}
  // 0 .. n-1
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(engine_() % n); }
  // [low, high)
  double between(double low, double high) {
    return low + (high - low) * (static_cast<double>(engine_()) / 4294967296.0);
  }
  bool chance(std::uint32_t percent) { return below(100) < percent; }

 private:
  std::mt19937 engine_;
};

// Appends vertices and faces for one piece at a time, recording the piece's true joint.
class PieceWriter {
 public:
  explicit PieceWriter(CreatureMesh& out) : out_(out) {}

  void begin(std::string name, int joint) {
    out_.pieces.push_back({std::move(name), joint, vertex_count(), 0});
    joint_ = joint;
  }
  void end() { out_.pieces.back().vertex_count = vertex_count() - out_.pieces.back().first_vertex; }

  std::uint32_t vertex(const Vec3& p, double s, double t) {
    out_.mesh.positions.push_back(p.cast<float>());
    out_.uv.push_back({static_cast<float>(s), static_cast<float>(t)});
    out_.joint_of_vertex.push_back(joint_);
    return vertex_count() - 1;
  }
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    out_.mesh.add_face({a, b, c, d});
  }
  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    out_.mesh.add_face({a, b, c});
  }

 private:
  std::uint32_t vertex_count() const {
    return static_cast<std::uint32_t>(out_.mesh.positions.size());
  }
  CreatureMesh& out_;
  int joint_ = -1;
};

struct Section {
  int sides = 8;  // around
  int rings = 1;  // segments along
  double radius_u = 1, radius_v = 1;
  double taper = 1;  // the far end's radius relative to the near end's
  double phase = 0;  // rotation of the cross-section
};

// A cap closing one end of a tube: its rim vertices duplicated (a hard edge, as exporters split
// normals there) and fanned to a centre.
void flat_cap(PieceWriter& w, const Frame& f, const Section& s, double t, double scale,
              bool far_end) {
  std::uint32_t centre = w.vertex(f.at(t, 0, 0, 0), 0.5, 0.5);
  std::uint32_t first = 0;
  for (int i = 0; i < s.sides; ++i) {
    double a = s.phase + 2 * pi * i / s.sides;
    std::uint32_t v = w.vertex(f.at(t, a, s.radius_u * scale, s.radius_v * scale),
                               0.5 + 0.5 * std::cos(a), 0.5 + 0.5 * std::sin(a));
    if (i == 0) first = v;
  }
  for (int i = 0; i < s.sides; ++i) {
    std::uint32_t a = first + static_cast<std::uint32_t>(i),
                  b = first + static_cast<std::uint32_t>((i + 1) % s.sides);
    if (far_end)
      w.triangle(centre, a, b);
    else
      w.triangle(centre, b, a);
  }
}

// A smooth tube from t0 to t1 with a UV seam (the first column repeated as the last). With
// `rounded`, each end closes in a dome of a few rings to a pole split per side, as UV spheres are
// exported; otherwise with flat caps.
void smooth_tube(PieceWriter& w, const Frame& f, const Section& s, double t0, double t1,
                 bool rounded) {
  const int columns = s.sides + 1;
  const int dome_rings = rounded ? 3 : 0;
  const double dome = rounded ? std::min({s.radius_u, s.radius_v, 0.3 * (t1 - t0)}) : 0.0;
  const double body0 = t0 + dome, body1 = t1 - dome;
  // Rows: dome rings at the near end, the body, dome rings at the far end.
  struct Row {
    double t, scale, v;
  };
  std::vector<Row> rows;
  for (int k = dome_rings; k >= 1; --k) {
    double a = 0.5 * pi * k / (dome_rings + 1);
    rows.push_back({body0 - dome * std::sin(a), std::cos(a), 0.0});
  }
  for (int k = 0; k <= s.rings; ++k) {
    double x = static_cast<double>(k) / s.rings;
    rows.push_back({body0 + (body1 - body0) * x, 1 + (s.taper - 1) * x, 0.0});
  }
  for (int k = 1; k <= dome_rings; ++k) {
    double a = 0.5 * pi * k / (dome_rings + 1);
    rows.push_back({body1 + dome * std::sin(a), s.taper * std::cos(a), 0.0});
  }
  for (std::size_t r = 0; r < rows.size(); ++r)
    rows[r].v = static_cast<double>(r) / static_cast<double>(rows.size() - 1);

  std::uint32_t first = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (int i = 0; i < columns; ++i) {
      double a = s.phase + 2 * pi * i / s.sides;  // i == sides lands on i == 0: the seam
      std::uint32_t v =
          w.vertex(f.at(rows[r].t, a, s.radius_u * rows[r].scale, s.radius_v * rows[r].scale),
                   static_cast<double>(i) / s.sides, rows[r].v);
      if (r == 0 && i == 0) first = v;
    }
  }
  auto index = [&](std::size_t r, int i) {
    return first + static_cast<std::uint32_t>(r * static_cast<std::size_t>(columns) +
                                              static_cast<std::size_t>(i));
  };
  for (std::size_t r = 0; r + 1 < rows.size(); ++r)
    for (int i = 0; i < s.sides; ++i)
      w.quad(index(r, i), index(r, i + 1), index(r + 1, i + 1), index(r + 1, i));

  if (!rounded) {
    flat_cap(w, f, s, t0, 1, false);
    flat_cap(w, f, s, t1, s.taper, true);
    return;
  }
  // Poles: one vertex per side at each tip (the same position, split by UV).
  const std::size_t last = rows.size() - 1;
  for (int i = 0; i < s.sides; ++i) {
    std::uint32_t p = w.vertex(f.at(t0, 0, 0, 0), (i + 0.5) / s.sides, 0.0);
    w.triangle(p, index(0, i + 1), index(0, i));
  }
  for (int i = 0; i < s.sides; ++i) {
    std::uint32_t p = w.vertex(f.at(t1, 0, 0, 0), (i + 0.5) / s.sides, 1.0);
    w.triangle(p, index(last, i), index(last, i + 1));
  }
}

// A prism with hard edges: every side is its own strip of vertices (split at each edge), plus caps.
void hard_prism(PieceWriter& w, const Frame& f, const Section& s, double t0, double t1) {
  for (int side = 0; side < s.sides; ++side) {
    double a0 = s.phase + 2 * pi * side / s.sides, a1 = s.phase + 2 * pi * (side + 1) / s.sides;
    std::uint32_t first = 0;
    for (int k = 0; k <= s.rings; ++k) {
      double x = static_cast<double>(k) / s.rings, t = t0 + (t1 - t0) * x,
             scale = 1 + (s.taper - 1) * x;
      std::uint32_t v = w.vertex(f.at(t, a0, s.radius_u * scale, s.radius_v * scale), 0, x);
      w.vertex(f.at(t, a1, s.radius_u * scale, s.radius_v * scale), 1, x);
      if (k == 0) first = v;
    }
    for (int k = 0; k < s.rings; ++k) {
      std::uint32_t a = first + static_cast<std::uint32_t>(2 * k);
      w.quad(a, a + 1, a + 3, a + 2);
    }
  }
  flat_cap(w, f, s, t0, 1, false);
  flat_cap(w, f, s, t1, s.taper, true);
}

// An armour plate: a curved slab over the arc [a0, a1] from t0 to t1, between radii r_in and
// r_out. Top and bottom are grids; the rim is four strips of split vertices (hard edges).
void armour_plate(PieceWriter& w, const Frame& f, double a0, double a1, double t0, double t1,
                  double r_in, double r_out, int segments, int rows) {
  auto point = [&](int i, int k, double r) {
    return f.at(t0 + (t1 - t0) * k / rows, a0 + (a1 - a0) * i / segments, r, r);
  };
  auto grid = [&](double r, bool outer) {
    std::uint32_t first = 0;
    for (int k = 0; k <= rows; ++k)
      for (int i = 0; i <= segments; ++i) {
        std::uint32_t v = w.vertex(point(i, k, r), static_cast<double>(i) / segments,
                                   static_cast<double>(k) / rows);
        if (k == 0 && i == 0) first = v;
      }
    auto at = [&](int i, int k) {
      return first + static_cast<std::uint32_t>(k * (segments + 1) + i);
    };
    for (int k = 0; k < rows; ++k)
      for (int i = 0; i < segments; ++i) {
        if (outer)
          w.quad(at(i, k), at(i + 1, k), at(i + 1, k + 1), at(i, k + 1));
        else
          w.quad(at(i, k), at(i, k + 1), at(i + 1, k + 1), at(i + 1, k));
      }
  };
  grid(r_out, true);
  grid(r_in, false);
  // The rim: along each edge of the grid, a strip joining the inner and outer surfaces.
  auto strip = [&](auto edge_point, int count) {
    std::uint32_t first = 0;
    for (int j = 0; j <= count; ++j) {
      std::uint32_t v = w.vertex(edge_point(j, r_in), static_cast<double>(j) / count, 0);
      w.vertex(edge_point(j, r_out), static_cast<double>(j) / count, 1);
      if (j == 0) first = v;
    }
    for (int j = 0; j < count; ++j) {
      std::uint32_t a = first + static_cast<std::uint32_t>(2 * j);
      w.quad(a, a + 2, a + 3, a + 1);
    }
  };
  strip([&](int j, double r) { return point(j, 0, r); }, segments);
  strip([&](int j, double r) { return point(segments - j, rows, r); }, segments);
  strip([&](int k, double r) { return point(0, rows - k, r); }, rows);
  strip([&](int k, double r) { return point(segments, k, r); }, rows);
}

// A hexagonal bolt standing out of a piece's surface at (t, angle), its base sunk into it. `s` and
// `scale` are the piece's section there: the surface is its polygon, not the circle through it.
void bolt(PieceWriter& w, const Frame& piece, const Section& s, double scale, double t,
          double angle, double size) {
  const double sector = 2 * pi / s.sides;
  const double offset =
      std::remainder(angle - s.phase - 0.5 * sector, sector);  // from the face's middle
  const double flat = std::cos(0.5 * sector) / std::cos(offset);
  const Vec3 axis_point = piece.at(t, 0, 0, 0);
  const Vec3 surface = piece.at(t, angle, s.radius_u * scale * flat, s.radius_v * scale * flat);
  const Vec3 out = (surface - axis_point).normalized();
  Frame f = frame_along(surface - 0.35 * size * out, out);
  Section hex;
  hex.sides = 6;
  hex.rings = 1;
  hex.radius_u = hex.radius_v = 0.5 * size;
  hard_prism(w, f, hex, 0, size);
}

// How thick the pieces of a joint are, by the part of the body; a short bone gets thinner ones.
double piece_radius(const std::string& id, double length) {
  struct Part {
    const char* contains;
    double radius;
  };
  static const Part parts[] = {
      {"spine", 9.0},
      {"neck", 4.5},
      {"jaw", 2.5},
      {"eye", 1.0},
      {"head", 7.0},
      {"clavicle", 3.0},
      {"upperarm_twist", 4.0},
      {"forearm_twist", 3.2},
      {"shoulder_", 2.0},
      {"shoulder", 4.5},
      {"elbow", 3.5},
      {"wrist", 2.5},
      {"hand_", 0.7},
      {"hip", 6.5},
      {"knee", 5.0},
      {"ankle", 3.2},
      {"ball", 2.5},
      {"claw", 1.4},
      {"tail", 4.0},
      {"cog", 8.0},
  };
  double radius = 0.2 * length;
  for (const Part& p : parts)
    if (id.find(p.contains) != std::string::npos) {
      radius = p.radius;
      break;
    }
  return std::min(radius, 0.45 * length);
}

struct Bone {
  int joint;
  Vec3 start, end;
  double length;
};

std::vector<Bone> bones_of(const Rig& rig) {
  std::vector<Bone> out;
  for (int j : bone_joints(rig)) {
    const Vec3& a = rig.skeleton[j].position;
    const Vec3& b = rig.skeleton[rig.chains.next(j)].position;
    out.push_back({j, a, b, (b - a).norm()});
  }
  return out;
}

}  // namespace

std::vector<int> bone_joints(const Rig& rig) {
  std::vector<int> out;
  for (std::size_t i = 0; i < rig.skeleton.size(); ++i) {
    int j = static_cast<int>(i);
    if (rig.skeleton[i].parent < 0) continue;
    int next = rig.chains.next(j);
    if (next == j) continue;
    if ((rig.skeleton[next].position - rig.skeleton[i].position).norm() < 1e-6) continue;
    out.push_back(j);
  }
  return out;
}

CreatureMesh make_example_creature(const Rig& rig) {
  static const int smooth_sides[] = {6, 8, 10, 12, 16, 20, 24, 32, 48, 64};
  CreatureMesh out;
  out.mesh.file = "brachur_mesh";
  PieceWriter w(out);
  Dice dice(20260613u);
  for (const Bone& bone : bones_of(rig)) {
    const std::string& id = rig.skeleton[bone.joint].id;
    Frame f = frame_along(bone.start, (bone.end - bone.start) / bone.length);
    const double radius = piece_radius(id, bone.length);
    // The piece starts just past its joint and stops short of the next one.
    const double t0 = bone.length * dice.between(0.02, 0.06),
                 t1 = bone.length * dice.between(0.86, 0.93);

    Section s;
    s.rings = 1 + static_cast<int>(dice.below(20));
    s.radius_u = radius * dice.between(0.85, 1.15);
    s.radius_v = radius * dice.between(0.7, 1.1);
    s.taper = dice.between(0.65, 1.0);
    s.phase = dice.between(0, 2 * pi);
    const std::uint32_t kind = dice.below(3);
    w.begin(id + "_main", bone.joint);
    if (kind == 0) {
      s.sides = smooth_sides[dice.below(10)];
      smooth_tube(w, f, s, t0, t1, false);
    } else if (kind == 1) {
      s.sides = 4 + static_cast<int>(dice.below(5));  // boxes to octagonal prisms
      hard_prism(w, f, s, t0, t1);
    } else {
      s.sides = smooth_sides[dice.below(10)];
      smooth_tube(w, f, s, t0, t1, true);
    }
    w.end();

    // Armour plates over the longer bones, standing off the main piece.
    if (bone.length >= 6 && dice.chance(70)) {
      const int plates = 1 + static_cast<int>(dice.below(2));
      for (int p = 0; p < plates; ++p) {
        double centre = s.phase + pi * p + dice.between(-0.4, 0.4), half = dice.between(0.4, 1.1);
        double r_in = std::max(s.radius_u, s.radius_v) * dice.between(1.08, 1.25);
        double thickness = std::max(0.15, 0.12 * radius);
        w.begin(fmt::format("{}_plate_{}", id, p + 1), bone.joint);
        armour_plate(w, f, centre - half, centre + half, bone.length * dice.between(0.15, 0.3),
                     bone.length * dice.between(0.6, 0.8), r_in, r_in + thickness,
                     2 + static_cast<int>(dice.below(10)), 1 + static_cast<int>(dice.below(6)));
        w.end();
      }
    }

    // Bolts near either end of the main piece: the far ones sit closer to the next joint than to
    // their own, but belong to the piece they hold.
    if (bone.length >= 3) {
      const int bolts = static_cast<int>(dice.below(4));
      for (int b = 0; b < bolts; ++b) {
        double x = (b % 2 == 0) ? dice.between(0.06, 0.14) : dice.between(0.82, 0.88);
        double angle = dice.between(0, 2 * pi);
        double scale = 1 + (s.taper - 1) * std::clamp((bone.length * x - t0) / (t1 - t0), 0.0, 1.0);
        w.begin(fmt::format("{}_bolt_{}", id, b + 1), bone.joint);
        bolt(w, f, s, scale, bone.length * x, angle, std::clamp(0.18 * radius, 0.25, 1.6));
        w.end();
      }
    }
  }
  return out;
}

CreatureMesh make_benchmark_creature(const Rig& rig, std::size_t target_vertices) {
  CreatureMesh out;
  out.mesh.file = "bench_creature";
  PieceWriter w(out);
  Dice dice(7u);
  std::vector<Bone> bones = bones_of(rig);
  // One segment (16-sided tube, 4 rings, flat caps: 119 vertices) and its bolt (38 vertices).
  constexpr std::size_t per_segment = 157;
  const std::size_t segments =
      std::max<std::size_t>(1, (target_vertices + per_segment / 2) / per_segment);
  out.mesh.positions.reserve(segments * per_segment);
  out.uv.reserve(segments * per_segment);
  out.joint_of_vertex.reserve(segments * per_segment);
  for (std::size_t b = 0; b < bones.size(); ++b) {
    const std::size_t count = segments / bones.size() + (b < segments % bones.size() ? 1 : 0);
    if (count == 0) continue;
    const Bone& bone = bones[b];
    const std::string& id = rig.skeleton[bone.joint].id;
    Frame f = frame_along(bone.start, (bone.end - bone.start) / bone.length);
    const double radius = piece_radius(id, bone.length);
    const double step = 0.85 * bone.length / static_cast<double>(count);
    for (std::size_t i = 0; i < count; ++i) {
      const double t0 = 0.05 * bone.length + step * static_cast<double>(i), t1 = t0 + 0.8 * step;
      Section s;
      s.sides = 16;
      s.rings = 4;
      s.radius_u = s.radius_v = radius * dice.between(0.9, 1.1);
      s.phase = dice.between(0, 2 * pi);
      w.begin(fmt::format("{}_segment_{}", id, i + 1), bone.joint);
      smooth_tube(w, f, s, t0, t1, false);
      w.end();
      w.begin(fmt::format("{}_bolt_{}", id, i + 1), bone.joint);
      bolt(w, f, s, 1.0, 0.5 * (t0 + t1), dice.between(0, 2 * pi),
           std::clamp(0.4 * step, 0.02, 1.2));
      w.end();
    }
  }
  return out;
}

std::string creature_obj_text(const CreatureMesh& creature, const std::string& title) {
  const Mesh& mesh = creature.mesh;
  std::string out;
  out.reserve(mesh.vertex_count() * 64);
  out += "# " + title + "\n";
  out += fmt::format(
      "# {} vertices, {} faces, {} rigid pieces; seams are split as exporters split them\n",
      mesh.vertex_count(), mesh.face_count(), creature.pieces.size());
  out += "o " + (mesh.file.empty() ? std::string("creature") : mesh.file) + "\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3f& p = mesh.positions[v];
    fmt::format_to(std::back_inserter(out), "v {} {} {}\nvt {} {}\n", p.x(), p.y(), p.z(),
                   creature.uv[v][0], creature.uv[v][1]);
  }
  std::size_t face = 0;
  for (const CreaturePiece& piece : creature.pieces) {
    out += "g " + piece.name + "\n";
    const std::uint32_t end = piece.first_vertex + piece.vertex_count;
    for (; face < mesh.face_count() && mesh.face_vertices[mesh.face_start[face]] < end; ++face) {
      out += "f";
      for (std::uint32_t k = mesh.face_start[face]; k < mesh.face_start[face + 1]; ++k)
        fmt::format_to(std::back_inserter(out), " {0}/{0}", mesh.face_vertices[k] + 1);
      out += "\n";
    }
  }
  return out;
}

Rig build_brachur_rig(const std::string& configs_dir) {
  namespace fs = std::filesystem;
  RigTemplate rig_template = load_template((fs::path(configs_dir) / "brachur.json").string());
  GuideFile guides = load_guides((fs::path(configs_dir) / "brachur.guides.json").string());
  return build_rig(rig_template, &guides);
}

}  // namespace autorig::tools
