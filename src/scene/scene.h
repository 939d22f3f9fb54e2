#pragma once
/// The scene *description*: polygons with materials, light sources, cameras, exposure and solver
/// defaults. No algorithms live here; later modules build runtime structures from it.
#include <optional>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "geometry/tolerances.h"
#include "geometry/vec3.h"

namespace penumbra {

struct Material {
  std::string name;
  Rgb reflectance;  ///< Kd: diffuse reflectance, each channel in [0, 1)
  Rgb emission;     ///< Ke: emitted radiosity in W/m² (0 for non-emitters)
  /// Receives, reflects (and, if an emitter, emits) on both sides: the loader gives each of its faces a
  /// flipped twin (Polygon::twin). Set by the scene file's `two_sided` (docs/decisions.md).
  bool twoSided = false;
  bool isEmitter() const { return emission.maxComponent() > 0; }
};

/// A planar, convex-or-triangle polygon of the scene. Non-convex input faces are triangulated on load, so
/// every Polygon is convex. Vertices are counter-clockwise seen from the side the normal points to.
struct Polygon {
  std::vector<Vec3> vertices;
  Vec3 normal;           ///< unit normal (Newell)
  double area = 0;       ///< m² (scene units²)
  int material = -1;     ///< index into Scene::materials
  std::string object;    ///< OBJ object/group name ("" if none)
  int sourceLine = 0;    ///< 1-based line of the OBJ `f` statement this polygon came from
  /// The other side of a two-sided surface: the same vertices in reverse order, the opposite normal, the
  /// same material (-1 for one-sided faces). Twins are one surface to the ray caster, which reports the
  /// side facing the ray; to the solver they are two polygons that do not see each other.
  int twin = -1;
};

/// Pinhole camera description. `fovYDeg` is the full vertical field of view in degrees.
struct CameraDesc {
  std::string name = "main";
  Vec3 position;
  Vec3 lookAt;
  Vec3 up{0, 1, 0};
  double fovYDeg = 45;
  int width = 512;
  int height = 512;
};

/// Solver parameters a scene may suggest; unset ones use the solver's documented defaults.
struct SolverDefaults {
  std::optional<double> bfEps;          ///< ε_BF on the power a link carries, B·F·A (W; SolverOptions)
  /// ε_src: links that leave a light source, as a fraction of the emitted power (SolverOptions::srcEps)
  std::optional<double> srcEps;
  std::optional<double> minArea;        ///< minimum element area A_ε (scene units²)
  std::optional<int> rays;              ///< rays per link for ray-cast visibility
  std::optional<int> maxIterations;     ///< refine/solve iterations at most
  std::optional<double> tolerance;      ///< τ: solve until max |ΔB| ≤ τ max (B − E) (SolverOptions)
};

/// One kind of finding or repair of the loader (docs/user-guide.md lists them), counted: the loader
/// reports each kind once, with how often it occurred and where it was first seen.
struct LoadWarning {
  std::string kind;     ///< stable identifier, e.g. "repeated_vertex", "zero_area_face"
  int count = 0;        ///< occurrences (faces, materials, statements: the message says which)
  std::string file;     ///< the file of the first occurrence
  int line = 0;         ///< its 1-based line, 0 if not tied to one
  std::string message;  ///< one line, starting with the count: "3 faces repeat a vertex: ..."
  /// "file:line: warning: message" (no ":line" when line is 0).
  std::string text() const;
};

/// How the loader treats imperfect input. Malformed input (a number that is not one, an index that
/// does not exist, absurd magnitudes) is an error either way.
struct LoadOptions {
  /// true: refuse what the tolerant loader repairs (repeated vertices, zero-area, non-planar or
  /// self-intersecting faces, faces of fewer than 3 or more than 255 vertices, undefined materials, a
  /// missing mtllib, Kd >= 1), each an InputError naming its line.
  bool strict = false;
  /// Coordinate snapping (scene/snap.cpp): along each axis, vertex coordinates closer than snap × the
  /// scene's bounding-box diagonal are made equal, reported as the warning "snapped_coordinates"; 0
  /// turns it off. Independent of `strict`: it repairs no error, it makes near-coincidences exact.
  double snap = tol::kSnap;
};

/// Largest diffuse reflectance channel the tolerant loader keeps: a Kd channel >= 1 (no energy
/// conservation) is clamped to this (a warning says so).
inline constexpr double kMaxReflectance = 0.95;
/// Largest accepted magnitude of a coordinate (scene units) and of an emitted radiosity (W/m²): larger
/// values are errors, since areas, powers and form factors of such scenes leave double range.
inline constexpr double kMaxCoordinate = 1e12;
inline constexpr double kMaxEmission = 1e12;
/// Luminous efficacy (lm/W) the scene file's `flux` is converted with unless it states its own
/// `efficacy`: 179 lm/W, that of equal-energy white light over the visible spectrum (the constant
/// Radiance uses). It is the efficacy of the radiation, not a lamp's electrical efficacy.
inline constexpr double kDefaultLuminousEfficacy = 179;

struct Scene {
  std::string name;              ///< scene name (file stem of the JSON or OBJ)
  std::string path;              ///< the file the user named
  std::vector<Material> materials;
  std::vector<Polygon> polygons;
  std::vector<int> lights;       ///< indices of emitting polygons
  std::vector<CameraDesc> cameras;
  double exposure = 0;           ///< image scale 2^exposure applied to radiance before tone mapping
  SolverDefaults solver;
  std::vector<LoadWarning> warnings;  ///< the loader's findings and repairs, one per kind

  bool isLight(int polygon) const { return materials[polygons[polygon].material].isEmitter(); }
  const Material& materialOf(int polygon) const { return materials[polygons[polygon].material]; }
  Bounds3 bounds() const;
  double totalArea() const;
  /// Number of distinct edges: unordered pairs of vertex positions (vertices welded by exact position).
  int distinctEdgeCount() const;
};

/// Loads a scene from a JSON scene file (.json) or an OBJ/MTL file (.obj). Throws InputError naming the
/// file and line on any bad input (docs/user-guide.md lists the checks); imperfect input is repaired
/// and reported in Scene::warnings unless options.strict. An OBJ without a JSON file gets a default
/// camera framing the scene.
Scene loadScene(const std::string& path, const LoadOptions& options = {});

/// A camera that frames the scene's bounding box from the -z side (looking along +z), 512×512, 45°.
CameraDesc defaultCamera(const Scene& scene);

}  // namespace penumbra
