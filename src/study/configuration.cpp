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
  // The discontinuity-mesh hierarchy (DM/RT, DM/BP) joins here when it lands.
  return c.mesh == "quadtree";
}

std::vector<Configuration> availableConfigurations() {
  std::vector<Configuration> out;
  for (const char* name : {"QT/RT", "QT/exact", "QT/BP", "DM/RT", "DM/BP"})
    if (auto c = parseConfiguration(name); c && isAvailable(*c)) out.push_back(*c);
  return out;
}

ConfiguredRun::ConfiguredRun(const Scene& scene, const RayCaster& caster, const Configuration& config,
                             SolverOptions options)
    : m_config(config) {
  PENUMBRA_CHECK(isAvailable(config), "configuration " + config.name() + " is not available in this build");
  // Visibility to the sources
  Timer t;
  if (config.visibility == "exact" || config.visibility == "bp") {
    m_oracle = std::make_unique<ExactVisibility>(scene, caster);
    m_sources = m_oracle.get();
  }
  if (config.visibility == "bp") {
    // t_DM: the complete discontinuity mesh of every receiver with its backprojections.
    m_dm = std::make_unique<DiscontinuityMesh>(scene, *m_oracle);
    m_dmSeconds = t.seconds();
    m_sources = m_dm.get();
  }
  options.sources = m_sources;
  // Hierarchy
  t.reset();
  m_mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, options.minArea));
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
