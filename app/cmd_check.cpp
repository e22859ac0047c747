// camber check MODEL.json: validate a model and describe its structure.
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "app/options.hpp"
#include "engine/io/model_loader.hpp"
#include "engine/multibody/partition.hpp"

namespace camber::app {

namespace {
const char* jointTypeName(JointType t) {
  switch (t) {
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
    case JointType::Cylindrical: return "cylindrical";
    case JointType::Spherical: return "spherical";
    case JointType::Universal: return "universal";
    case JointType::Free: return "free";
    case JointType::Rigid: return "rigid";
  }
  return "?";
}
}  // namespace

void registerCheck(CLI::App& app) {
  auto* cmd = app.add_subcommand("check", "Validate a model file and print its bodies, joints, loops and mobility");
  static std::string file;
  static std::vector<std::string> sets;
  cmd->add_option("model", file, "Model file (JSON)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", sets, "Override a named parameter: NAME=VALUE (SI units)");
  cmd->callback([] {
    const Model m = loadModel(file, parseSets(sets));
    Data<double> d(m);
    const PartitionInfo info = assemble(d);
    std::printf("model %s (%s)\n", m.name.c_str(), file.c_str());
    std::printf("bodies: %zu\n", m.bodies.size());
    for (const Body& b : m.bodies)
      std::printf("  %-24s mass %10.4g kg  com (%.4g, %.4g, %.4g) m\n", b.name.c_str(), b.mass.value,
                  b.com[0].value, b.com[1].value, b.com[2].value);
    std::printf("joints: %zu (%d coordinates)\n", m.joints.size(), m.nq());
    for (const Joint& j : m.joints) {
      std::string coords;
      for (const auto& c : j.coord_names) coords += (coords.empty() ? "" : ", ") + c;
      const std::string parent = j.parent < 0 ? "ground" : m.bodies[static_cast<size_t>(j.parent)].name;
      std::printf("  %-24s %-11s %s -> %s%s%s%s\n", j.name.c_str(), jointTypeName(j.type), parent.c_str(),
                  m.bodies[static_cast<size_t>(j.child)].name.c_str(), j.cut ? "  [cut: closes a loop]" : "",
                  coords.empty() ? "" : "  coordinates: ", coords.c_str());
    }
    std::printf("loops and constraints: %zu (%d equations)\n", m.constraints.size(), m.ncons());
    for (const Constraint& c : m.constraints)
      std::printf("  %-24s %-10s %d equations\n", c.name.c_str(), c.kind.c_str(), c.rows);
    std::printf("driven coordinates: %d\n", info.driven);
    for (const Driver& dr : m.drivers) std::printf("  %s\n", m.coordName(dr.coord).c_str());
    std::printf("force elements: %zu\n", m.forces.size());
    if (!m.points.empty()) {
      std::printf("measuring points: %zu\n", m.points.size());
      for (const MeasuringPoint& p : m.points)
        std::printf("  %-24s on %-16s at (%.4f, %.4f, %.4f) m%s%s\n", p.name.c_str(),
                    m.bodies[static_cast<size_t>(p.body)].name.c_str(), p.position.x(), p.position.y(), p.position.z(),
                    p.at_cg ? "  (the model's centre of mass at reference)" : "", p.accelerometer ? "  accelerometer" : "");
    }
    std::printf("parameters: %zu\n", m.parameters.size());
    for (const Parameter& p : m.parameters)
      std::printf("  %-24s %12.6g %-8s %s\n", p.name.c_str(), p.value, p.unit.c_str(), p.description.c_str());
    std::printf("constraint rank %d of %d equations: %d redundant\n", info.rank, info.constraint_rows, info.redundant());
    std::printf("degrees of freedom: %d\n", info.dof());
    std::string indep;
    for (int k : d.part.indep) indep += (indep.empty() ? "" : ", ") + m.coordName(k);
    std::printf("independent coordinates (the partition after assembly, chosen to keep the file's initial rates): %s\n",
                indep.empty() ? "none" : indep.c_str());
    for (const std::string& n : info.notes) std::fprintf(stderr, "camber: note: %s\n", n.c_str());
  });
}

}  // namespace camber::app
