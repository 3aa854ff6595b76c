#include "cli/runner/pipeline_spec.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <initializer_list>
#include <set>
#include <string_view>

#include "cli/runner/stage_options.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

using spec_detail::field_error;
using spec_detail::get;
using spec_detail::known_fields;

fs::path resolve(const fs::path& file, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : fs::weakly_canonical(file.parent_path() / path);
}

/// Storeys the world file lists; 0 for a one-floor world or a file that cannot be read (the
/// simulate stage reports that).
std::size_t world_storeys(const fs::path& world) {
  try {
    const YAML::Node storeys = YAML::LoadFile(world.string())["storeys"];
    return storeys.IsSequence() ? storeys.size() : 0;
  } catch (const YAML::Exception&) {
    return 0;
  }
}

/// A sensor name as its kind; the error names the file, the field's line and the field.
Result<localize::SensorKind> sensor_kind(const fs::path& file, const YAML::Node& field, const std::string& key,
                                         const std::string& name) {
  if (const auto kind = localize::parse_sensor_kind(name)) return *kind;
  return field_error(file, field, fmt::format("field '{}': unknown sensor '{}' ({})", key, name, localize::sensor_kind_names()));
}

Status read_localize(const fs::path& file, const YAML::Node& list, PipelineSpec& spec) {
  if (!list.IsSequence()) return field_error(file, list, "'localize' must be a list of runs");
  std::set<std::string> names;
  for (const auto& item : list) {
    LocalizeSpec run;
    if (auto st = known_fields(file, item, "localize", localize_run_fields()); !st) return st;
    auto sensor = get<std::string>(file, item, "sensor", localize::sensor_kind_name(run.sensor));
    auto& count = run.config.filter.particles;
    auto particles = get<long long>(file, item, "particles", static_cast<long long>(count.initial_count()));
    auto global = get<bool>(file, item, "global", run.config.global);
    auto seed = get<std::uint64_t>(file, item, "seed", run.seed);
    auto args = get<std::vector<std::string>>(file, item, "args", {});
    for (const Status& st : {sensor.status(), particles.status(), global.status(), seed.status(), args.status()})
      if (!st) return st;
    const YAML::Node sensor_field = item["sensor"] ? YAML::Node(item["sensor"]) : YAML::Node(item);
    const auto kind = sensor_kind(file, sensor_field, "sensor", *sensor);
    if (!kind) return kind.status();
    run.sensor = *kind;
    run.models.kind = *kind;
    run.config.global = *global;
    run.seed = *seed;
    run.args = *args;
    if (*particles < 1) return field_error(file, item, "'particles' must be at least 1");
    // a count at the default stays unset, as `texgrid localize` without --particles (KLD's bounds kept)
    if (static_cast<std::size_t>(*particles) != count.initial_count()) count.initial = static_cast<std::size_t>(*particles);
    if (auto st = read_localize_options(file, item, run.config, run.models); !st) return st;
    const std::string default_name = std::string(localize::sensor_kind_name(run.sensor)) + (run.config.global ? "-global" : "");
    auto name = get<std::string>(file, item, "name", default_name);
    if (!name) return name.status();
    run.name = *name;
    if (!names.insert(run.name).second)
      return field_error(file, item, fmt::format("two localize runs named '{}': give one a 'name'", run.name));
    spec.localize.push_back(std::move(run));
  }
  return {};
}

Status read_sweep(const fs::path& file, const YAML::Node& node, PipelineSpec& spec) {
  if (!node.IsMap()) return field_error(file, node, "'sweep' must be a map (sensors, reference, particles, seeds)");
  if (auto st = known_fields(file, node, "sweep", sweep_fields()); !st) return st;
  SweepSpec sweep;
  std::vector<std::string> default_sensors;
  for (const auto kind : sweep.sensors) default_sensors.emplace_back(localize::sensor_kind_name(kind));
  auto sensors = get<std::vector<std::string>>(file, node, "sensors", default_sensors);
  auto reference = get<std::string>(file, node, "reference", localize::sensor_kind_name(sweep.reference));
  auto particles = get<std::vector<int>>(file, node, "particles", sweep.particles);
  auto seeds = get<int>(file, node, "seeds", sweep.seeds);
  auto args = get<std::vector<std::string>>(file, node, "args", {});
  for (const Status& st : {sensors.status(), reference.status(), particles.status(), seeds.status(), args.status()})
    if (!st) return st;
  const YAML::Node sensors_field = node["sensors"] ? node["sensors"] : node;
  const auto reference_kind = sensor_kind(file, node["reference"] ? node["reference"] : node, "reference", *reference);
  if (!reference_kind) return reference_kind.status();
  sweep.sensors.clear();
  sweep.reference = *reference_kind;
  sweep.particles = *particles;
  sweep.seeds = *seeds;
  sweep.args = *args;
  for (const auto& s : *sensors) {
    const auto kind = sensor_kind(file, sensors_field, "sensors", s);
    if (!kind || *kind == sweep.reference)
      return field_error(file, sensors_field,
                         fmt::format("sweep: bad sensor '{}' ({}; not the reference)", s, localize::sensor_kind_names()));
    sweep.sensors.push_back(*kind);
  }
  if (sweep.sensors.empty()) return field_error(file, node, "sweep: 'sensors' must name at least one sensor");
  if (sweep.particles.empty()) return field_error(file, node, "sweep: 'particles' must list at least one count");
  for (const int n : sweep.particles)
    if (n < 1) return field_error(file, node, "sweep: every particle count must be at least 1");
  if (sweep.seeds < 1) return field_error(file, node, "sweep: 'seeds' must be at least 1");
  if (auto st = read_localize_options(file, node, sweep.config, sweep.models); !st) return st;
  spec.sweep = std::move(sweep);
  return {};
}

Status read_register(const fs::path& file, const YAML::Node& reg, PipelineSpec& spec) {
  if (reg.IsScalar()) {
    bool on = true;
    try {
      on = reg.as<bool>();
    } catch (const YAML::Exception&) {
      return field_error(file, reg, "field 'register' must be true, false or a map");
    }
    spec.register_scans = on;
    return {};
  }
  if (!reg.IsMap()) return field_error(file, reg, "field 'register' must be true, false or a map");
  if (auto st = known_fields(file, reg, "register", register_fields()); !st) return st;
  if (auto st = read_register_options(file, reg, spec.registration); !st) return st;
  auto args = get<std::vector<std::string>>(file, reg, "args", {});
  if (!args) return args.status();
  auto tasks = get<int>(file, reg, "tasks", 0);
  if (!tasks) return tasks.status();
  if (*tasks < 0) return field_error(file, reg["tasks"], "register: 'tasks' must be 0 (one process) or more");
  if (*tasks > 0 && spec.registration.ignore_poses)
    return field_error(file, reg["tasks"], "register: 'tasks' needs the scans' poses (not ignore_poses)");
  spec.register_tasks = *tasks;
  spec.register_args = *args;
  return {};
}

Status read_build(const fs::path& file, const YAML::Node& build, PipelineSpec& spec) {
  if (auto st = known_fields(file, build, "build", {"backends", "resolution", "max_range"}); !st) return st;
  auto backends = get<std::vector<std::string>>(file, build, "backends", spec.backends);
  auto res = get<double>(file, build, "resolution", spec.grid.resolution);
  auto range = get<double>(file, build, "max_range", spec.grid.max_range);
  for (const Status& st : {backends.status(), res.status(), range.status()})
    if (!st) return st;
  spec.backends = *backends;
  spec.grid.resolution = *res;
  spec.grid.max_range = *range;
  for (const auto& b : spec.backends)
    if (b != "openvdb" && b != "octomap") return field_error(file, build, fmt::format("unknown backend '{}'", b));
  if (spec.backends.empty()) return field_error(file, build, "'backends' must name at least one backend");
  if (spec.grid.resolution <= 0.0) return field_error(file, build, "'resolution' must be positive");
  if (spec.grid.max_range < 0.0) return field_error(file, build, "'max_range' must not be negative (0: no limit)");
  return {};
}

Status read_stages(const fs::path& file, const YAML::Node& root, PipelineSpec& spec) {
  if (const auto reg = root["register"])
    if (auto st = read_register(file, reg, spec); !st) return st;
  if (const auto build = root["build"])
    if (auto st = read_build(file, build, spec); !st) return st;
  if (const auto floor = root["floor"]) {
    if (auto st = known_fields(file, floor, "floor", floor_fields()); !st) return st;
    if (auto st = read_floor_options(file, floor, spec.floor); !st) return st;
    auto args = get<std::vector<std::string>>(file, floor, "args", {});
    if (!args) return args.status();
    spec.floor_args = *args;
  }
  if (const auto mesh = root["mesh"]) {
    if (auto st = known_fields(file, mesh, "mesh", {"styles", "format"}); !st) return st;
    auto styles = get<std::vector<std::string>>(file, mesh, "styles", spec.mesh_styles);
    auto format = get<std::string>(file, mesh, "format", spec.mesh_format);
    if (!styles) return styles.status();
    if (!format) return format.status();
    spec.mesh_styles = *styles;
    spec.mesh_format = *format;
  }
  if (const auto loc = root["localize"]) {
    if (auto st = read_localize(file, loc, spec); !st) return st;
  }
  if (const auto sweep = root["sweep"]) {
    if (auto st = read_sweep(file, sweep, spec); !st) return st;
  }
  auto eval = get<bool>(file, root, "eval", spec.eval);
  if (!eval) return eval.status();
  spec.eval = *eval;
  return {};
}

}  // namespace

Result<PipelineSpec> read_pipeline_spec(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return BadInput(fmt::format("{}: no such pipeline file", path.string()));
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    return BadInput(fmt::format("{}: line {}: {}", path.string(), e.mark.line + 1, e.msg));
  }
  if (!root.IsMap()) return BadInput(fmt::format("{}: a pipeline file must be a YAML map", path.string()));
  if (auto st = known_fields(path, root, "the pipeline file",
                             {"name", "simulate", "inputs", "register", "build", "floor", "mesh", "localize", "sweep", "eval"});
      !st)
    return st.error();
  PipelineSpec spec;
  spec.source = fs::absolute(path);
  auto name = get<std::string>(path, root, "name", path.stem().string());
  if (!name) return name.error();
  spec.name = *name;
  if (const auto sim = root["simulate"]) {
    if (auto st = known_fields(path, sim, "simulate", {"world", "preset", "seed"}); !st) return st.error();
    auto world = get<std::string>(path, sim, "world", "");
    auto preset = get<std::string>(path, sim, "preset", "small");
    auto seed = get<std::uint64_t>(path, sim, "seed", 1);
    for (const Status& st : {world.status(), preset.status(), seed.status()})
      if (!st) return st.error();
    if (world->empty()) return field_error(path, sim, "'simulate' needs a 'world' file");
    const fs::path world_file = resolve(path, *world);
    spec.simulate = SimulateSpec{world_file, *preset, *seed, world_storeys(world_file)};
  } else {
    const auto inputs = root["inputs"];
    if (!inputs) return BadInput(fmt::format("{}: needs a 'simulate' or an 'inputs' block", path.string()));
    if (auto st = known_fields(path, inputs, "inputs", {"scans", "robot", "rgbd"}); !st) return st.error();
    auto scans = get<std::string>(path, inputs, "scans", "");
    auto robot = get<std::string>(path, inputs, "robot", "");
    auto rgbd = get<std::string>(path, inputs, "rgbd", "");
    for (const Status& st : {scans.status(), robot.status(), rgbd.status()})
      if (!st) return st.error();
    if (scans->empty() && rgbd->empty())
      return field_error(path, inputs, "'inputs' needs 'scans' (a scans.yaml) or 'rgbd' (a frame folder)");
    if (!scans->empty()) spec.scans = resolve(path, *scans);
    if (!robot->empty()) spec.robot = resolve(path, *robot);
    if (!rgbd->empty()) spec.rgbd = resolve(path, *rgbd);
  }
  if (auto st = read_stages(path, root, spec); !st) return st.error();
  return spec;
}

}  // namespace texgrid::pipeline
