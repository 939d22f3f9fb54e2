#include "pipeline/configuration.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "core/timer.h"
#include "dm/discontinuity_mesh.h"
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

VisibilityCache::VisibilityCache(const Scene& scene, const RayCaster& caster) : m_scene(scene), m_caster(caster) {}
VisibilityCache::~VisibilityCache() = default;

const ExactVisibility& VisibilityCache::oracle() {
  if (!m_oracle) m_oracle = std::make_unique<ExactVisibility>(m_scene, m_caster);
  return *m_oracle;
}

const DiscontinuityMesh& VisibilityCache::discontinuityMesh() {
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
    case VisibilityChoice::kBp: return &discontinuityMesh();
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
