#include "study/configuration.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "core/timer.h"
#include "dm/discontinuity_mesh.h"
#include "visibility/exact_visibility.h"

namespace penumbra {

std::string Configuration::name() const {
  const std::string m = mesh == "dm" ? "DM" : "QT";
  const std::string v = visibility == "rays" ? "RT" : (visibility == "bp" ? "BP" : "exact");
  return m + "/" + v;
}

std::optional<Configuration> parseConfiguration(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const size_t slash = n.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const std::string m = n.substr(0, slash), v = n.substr(slash + 1);
  Configuration c;
  if (m == "qt") c.mesh = "quadtree";
  else if (m == "dm") c.mesh = "dm";
  else return std::nullopt;
  if (v == "rt") c.visibility = "rays";
  else if (v == "exact") c.visibility = "exact";
  else if (v == "bp") c.visibility = "bp";
  else return std::nullopt;
  return c;
}

bool isAvailable(const Configuration& c) {
  return (c.mesh == "quadtree" || c.mesh == "dm") && (c.visibility == "rays" || c.visibility == "exact" || c.visibility == "bp");
}

std::vector<Configuration> availableConfigurations() {
  std::vector<Configuration> out;
  for (const char* name : {"QT/RT", "QT/exact", "QT/BP", "DM/RT", "DM/BP"})
    if (auto c = parseConfiguration(name); c && isAvailable(*c)) out.push_back(*c);
  return out;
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

ConfiguredRun::ConfiguredRun(const Scene& scene, const RayCaster& caster, const Configuration& config,
                             SolverOptions options, VisibilityCache* shared, const DmHierarchyOptions& hierarchy)
    : m_config(config) {
  PENUMBRA_CHECK(isAvailable(config), "configuration " + config.name() + " is not available in this build");
  if (!shared && (config.visibility != "rays" || config.mesh == "dm")) {
    m_ownCache = std::make_unique<VisibilityCache>(scene, caster);
    shared = m_ownCache.get();
  }
  // Visibility to the sources: the oracle, or the backprojections of the discontinuity mesh (t_DM).
  if (config.visibility == "exact") m_sources = &shared->oracle();
  // The discontinuity mesh: for the backprojections, and for the mixed hierarchy (t_DM either way).
  if (config.visibility == "bp" || config.mesh == "dm") {
    m_dm = &shared->discontinuityMesh();
    m_dmSeconds = shared->dmSeconds();
  }
  if (config.visibility == "bp") m_sources = m_dm;
  options.sources = m_sources;
  Timer t;
  // Hierarchy
  if (config.mesh == "dm") {
    m_mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, options.minArea, false));
    m_hierarchyStats = buildDmHierarchy(*m_mesh, *m_dm, hierarchy);
  } else {
    m_mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, options.minArea));
  }
  m_hierarchySeconds = t.seconds();
  m_initialLeaves = m_mesh->leafCount();
  m_solver = std::make_unique<Solver>(*m_mesh, caster, options);
}

ConfiguredRun::~ConfiguredRun() = default;

void ConfiguredRun::run(const std::function<void(const IterationRecord&)>& onIteration) { m_solver->run(onIteration); }

double ConfiguredRun::totalSeconds() const {
  return m_dmSeconds + m_hierarchySeconds + m_solver->stats().totalSeconds;
}

}  // namespace penumbra
