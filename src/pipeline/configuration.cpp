#include "pipeline/configuration.h"

#include <algorithm>
#include <atomic>
#include <cctype>

#include "core/error.h"
#include "core/timer.h"
#include "dm/discontinuity_mesh.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"
#include "geometry/vec2.h"
#include "visibility/exact_visibility.h"
#include "visibility/ray_visibility.h"

namespace penumbra {

namespace {

// The names of the choices, in enum order: the one table the command line, the study's table names and
// stats.json read them from.
constexpr const char* kMeshNames[] = {"quadtree", "dm"};
constexpr const char* kVisibilityNames[] = {"rays", "exact", "bp"};
constexpr const char* kMeshTable[] = {"QT", "DM"};
constexpr const char* kVisibilityTable[] = {"RT", "exact", "BP"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// The index of `name` among `names` (case-insensitive), or -1.
template <size_t N>
int indexOf(const char* const (&names)[N], const std::string& name) {
  for (size_t i = 0; i < N; ++i)
    if (lower(names[i]) == lower(name)) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::string meshName(MeshChoice m) { return kMeshNames[static_cast<int>(m)]; }
std::string visibilityName(VisibilityChoice v) { return kVisibilityNames[static_cast<int>(v)]; }

std::optional<MeshChoice> parseMeshChoice(const std::string& name) {
  const int i = indexOf(kMeshNames, name);
  if (i < 0) return std::nullopt;
  return static_cast<MeshChoice>(i);
}

std::optional<VisibilityChoice> parseVisibilityChoice(const std::string& name) {
  const int i = indexOf(kVisibilityNames, name);
  if (i < 0) return std::nullopt;
  return static_cast<VisibilityChoice>(i);
}

std::vector<std::string> meshNames() { return {std::begin(kMeshNames), std::end(kMeshNames)}; }
std::vector<std::string> visibilityNames() { return {std::begin(kVisibilityNames), std::end(kVisibilityNames)}; }

std::string Configuration::name() const {
  return std::string(kMeshTable[static_cast<int>(mesh)]) + "/" + kVisibilityTable[static_cast<int>(visibility)];
}

std::optional<Configuration> parseConfiguration(const std::string& name) {
  const size_t slash = name.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const int m = indexOf(kMeshTable, name.substr(0, slash)), v = indexOf(kVisibilityTable, name.substr(slash + 1));
  if (m < 0 || v < 0) return std::nullopt;
  return Configuration{static_cast<MeshChoice>(m), static_cast<VisibilityChoice>(v)};
}

std::vector<Configuration> tableConfigurations() {
  return {{MeshChoice::kQuadtree, VisibilityChoice::kRays},
          {MeshChoice::kQuadtree, VisibilityChoice::kExact},
          {MeshChoice::kQuadtree, VisibilityChoice::kBp},
          {MeshChoice::kDm, VisibilityChoice::kRays},
          {MeshChoice::kDm, VisibilityChoice::kBp}};
}

/// The backprojections of the scene before the contact split, answering for the split scene
/// (VisibilityCache's second constructor): a receiver piece becomes the input polygon it is part of, but
/// near a split piece's boundary the split scene's oracle answers, as the split scene's own DM would send
/// it there (DiscontinuityMesh::evaluate, its receivers' boundaries).
class SplitSceneBackprojections final : public SourceVisibility {
 public:
  SplitSceneBackprojections(const Scene& split, const std::vector<int>& inputPolygon, const DiscontinuityMesh& dm,
                            const ExactVisibility& splitOracle)
      : m_inputPolygon(inputPolygon), m_dm(dm), m_oracle(splitOracle) {
    // The polygons whose input polygon was split: their boundaries are not the input's
    std::vector<int> pieces(dm.scene().polygons.size(), 0);
    for (int q : inputPolygon) ++pieces[q];
    m_tolerance = tol::kWeld * length(split.bounds().diagonal());  // the DM's receivers' boundary tolerance
    m_pieces.resize(split.polygons.size());
    for (size_t p = 0; p < split.polygons.size(); ++p) {
      if (pieces[inputPolygon[p]] < 2) continue;
      Piece& piece = m_pieces[p];
      piece.split = true;
      piece.frame = AxisFrame::unoriented(split.polygons[p].normal);
      for (const Vec3& v : split.polygons[p].vertices) piece.boundary.push_back(piece.frame(v));
    }
  }

  SourceSample evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const override {
    if (receiver < 0) return m_dm.evaluate(x, n, -1, light, seed);
    const Piece& piece = m_pieces[receiver];
    if (piece.split && nearLoopBoundary(piece.boundary, piece.frame(x), m_tolerance)) {
      m_boundaryQueries.fetch_add(1, std::memory_order_relaxed);
      return m_oracle.evaluate(x, n, receiver, light, seed);
    }
    return m_dm.evaluate(x, n, m_inputPolygon[receiver], light, seed);
  }
  bool exact() const override { return true; }
  uint64_t boundaryQueries() const { return m_boundaryQueries.load(std::memory_order_relaxed); }

 private:
  struct Piece {
    bool split = false;
    AxisFrame frame;
    std::vector<Vec2> boundary;
  };


  const std::vector<int>& m_inputPolygon;
  const DiscontinuityMesh& m_dm;
  const ExactVisibility& m_oracle;
  std::vector<Piece> m_pieces;
  double m_tolerance = 0;
  mutable std::atomic<uint64_t> m_boundaryQueries{0};
};

namespace {

/// `inputPolygon` maps every polygon of `split` into `input`, and the lights are the input's, each
/// polygon of its own (a split light would be another light to the input's DM).
bool mapFits(const Scene& split, const Scene& input, const std::vector<int>& inputPolygon) {
  if (inputPolygon.size() != split.polygons.size()) return false;
  std::vector<int> pieces(input.polygons.size(), 0);
  for (int q : inputPolygon) {
    if (q < 0 || q >= static_cast<int>(input.polygons.size())) return false;
    ++pieces[q];
  }
  std::vector<int> a = split.lights, b = input.lights;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  if (a != b) return false;
  for (int l : a)
    if (inputPolygon[l] != l || pieces[l] != 1) return false;
  return true;
}

}  // namespace

VisibilityCache::VisibilityCache(const Scene& scene, const RayCaster& caster) : m_scene(scene), m_caster(caster) {}

VisibilityCache::VisibilityCache(const Scene& scene, const RayCaster& caster, VisibilityCache& input,
                                 std::vector<int> inputPolygon)
    : m_scene(scene), m_caster(caster) {
  if (mapFits(scene, input.m_scene, inputPolygon)) {
    m_input = &input;
    m_inputPolygon = std::move(inputPolygon);
  }
}

VisibilityCache::~VisibilityCache() = default;

double VisibilityCache::dmSeconds() const { return m_input ? m_input->dmSeconds() : m_dmSeconds; }

uint64_t VisibilityCache::splitBoundaryQueries() const { return m_mapped ? m_mapped->boundaryQueries() : 0; }

const ExactVisibility& VisibilityCache::oracle() {
  if (!m_oracle) m_oracle = std::make_unique<ExactVisibility>(m_scene, m_caster);
  return *m_oracle;
}

const DiscontinuityMesh& VisibilityCache::discontinuityMesh() {
  if (m_input) return m_input->discontinuityMesh();
  if (!m_dm) {
    const ExactVisibility& o = oracle();
    Timer t;
    m_dm = std::make_unique<DiscontinuityMesh>(m_scene, o);
    m_dmSeconds = t.seconds();
  }
  return *m_dm;
}

const SourceVisibility* VisibilityCache::exactSources(VisibilityChoice v) {
  switch (v) {
    case VisibilityChoice::kRays: return nullptr;
    case VisibilityChoice::kExact: return &oracle();
    case VisibilityChoice::kBp:
      if (!m_input) return &discontinuityMesh();
      if (!m_mapped)
        m_mapped = std::make_unique<SplitSceneBackprojections>(m_scene, m_inputPolygon, discontinuityMesh(), oracle());
      return m_mapped.get();
  }
  return nullptr;
}

const SourceVisibility& VisibilityCache::pointSources(VisibilityChoice v, int raysPerAxis) {
  if (const SourceVisibility* exact = exactSources(v)) return *exact;
  if (!m_rays || m_raysPerAxis != raysPerAxis) {
    m_rays = std::make_unique<RayVisibility>(m_scene, m_caster, RayVisibilityOptions{raysPerAxis});
    m_raysPerAxis = raysPerAxis;
  }
  return *m_rays;
}

ConfiguredRun::ConfiguredRun(const Scene& scene, const RayCaster& caster, const Configuration& config,
                             SolverOptions options, VisibilityCache* shared, const DmHierarchyOptions& hierarchy)
    : m_config(config) {
  const bool dmMesh = config.mesh == MeshChoice::kDm;
  if (!shared && (config.visibility != VisibilityChoice::kRays || dmMesh)) {
    m_ownCache = std::make_unique<VisibilityCache>(scene, caster);
    shared = m_ownCache.get();
  }
  // Visibility to the sources: the oracle, or the backprojections of the discontinuity mesh (t_DM).
  if (shared) m_sources = shared->exactSources(config.visibility);
  // The discontinuity mesh: for the backprojections, and for the mixed hierarchy (t_DM either way).
  if (config.visibility == VisibilityChoice::kBp || dmMesh) {
    PENUMBRA_CHECK(!dmMesh || !shared->mapped(), "the mixed hierarchy meshes its own scene's discontinuity mesh");
    m_dm = &shared->discontinuityMesh();
    m_dmSeconds = shared->dmSeconds();
  }
  Timer t;
  // Hierarchy
  if (dmMesh) {
    m_mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, options.minArea, false));
    m_hierarchyStats = buildDmHierarchy(*m_mesh, *m_dm, hierarchy);
  } else {
    m_mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, options.minArea));
  }
  m_hierarchySeconds = t.seconds();
  m_initialLeaves = m_mesh->leafCount();
  // The vertices that always get the exact direct irradiance (DirectVertices::kMarkedAndLinked): those of
  // the initial discontinuity-mesh triangles
  if (options.directVertices == SolverOptions::DirectVertices::kMarkedAndLinked) {
    options.markedVertices.assign(m_mesh->vertexCount(), 0);
    for (int v = 0; v < m_mesh->vertexCount(); ++v) options.markedVertices[v] = m_mesh->isDmVertex(v) ? 1 : 0;
  }
  // Links: exact point visibility of the sources where the configuration has it, rays otherwise
  if (m_sources) m_links = std::make_unique<SourceVisibilityLinks>(*m_mesh, caster, *m_sources, options);
  else m_links = std::make_unique<RayLinks>(*m_mesh, caster, options);
  m_solver = std::make_unique<Solver>(*m_mesh, *m_links, options);
}

ConfiguredRun::~ConfiguredRun() = default;

void ConfiguredRun::run(const std::function<void(const IterationRecord&)>& onIteration) { m_solver->run(onIteration); }

double ConfiguredRun::totalSeconds() const {
  return m_dmSeconds + m_hierarchySeconds + m_solver->stats().totalSeconds;
}

}  // namespace penumbra
