// scans.yaml (design.md): frame, scans (id, file, pose {translation, rotation [qw qx qy qz]}),
// and the optional `registration:` block a registration run adds.
#include "formats/scan_set.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <set>

#include "formats/atomic_file.hpp"
#include "formats/e57.hpp"
#include "formats/yaml_fields.hpp"

namespace texgrid::formats {
namespace fs = std::filesystem;
namespace {

constexpr double kQuaternionTolerance = 1e-3;

/// Shortest text that reads back to the same double (yaml-cpp's own prints 17 digits: 0.10000000000000001).
std::string num(double v) { return fmt::format("{}", v); }

Result<Pose3> read_pose(const YAML::Node& scan, const std::string& where) {
  const YAML::Node pose = scan["pose"];
  if (!pose.IsDefined() || !pose.IsMap())
    return BadInput(fmt::format("{} ({}): missing field 'pose' ({{translation: [x, y, z], rotation: [qw, qx, qy, qz]}})",
                                where, yaml::line_of(scan)));
  double t[3], q[4];
  if (auto st = yaml::read_numbers(pose, "translation", t, where + " pose"); !st) return st.error();
  if (auto st = yaml::read_numbers(pose, "rotation", q, where + " pose"); !st) return st.error();
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  if (std::abs(quat.norm() - 1.0) > kQuaternionTolerance)
    return BadInput(fmt::format("{} ({}): pose rotation [qw, qx, qy, qz] has norm {:.6g}, expected 1 (within {})", where,
                                yaml::line_of(pose["rotation"]), quat.norm(), kQuaternionTolerance));
  Pose3 T = Pose3::Identity();
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return T;
}

/// The E57 pose of scan `index` of `file` (which must be an .e57 file holding it).
Result<Pose3> e57_scan_pose(const fs::path& file, std::size_t index, const std::string& where) {
  std::string ext = file.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".e57") return BadInput(fmt::format("{}: field 'scan' selects a scan of an .e57 file, not of '{}'", where, file.string()));
  auto info = read_e57_info(file);
  if (!info) return info.error();
  if (index >= info->scans.size())
    return BadInput(fmt::format("{}: scan {} does not exist: {} holds {} scans (numbered from 0)", where, index, file.string(),
                                info->scans.size()));
  return info->scans[index].T_file_scan;
}

/// A misspelt field (`pos:`) must not silently make a scan's pose unknown.
Status check_scan_fields(const YAML::Node& node, const std::string& where) {
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (key != "id" && key != "file" && key != "scan" && key != "pose" && key != "sigma_m" && key != "sigma_deg")
      return BadInput(fmt::format("{} ({}): unknown field '{}' (a scan has id, file, scan, pose, sigma_m and sigma_deg)", where,
                                  yaml::line_of(kv.first), key));
  }
  return {};
}

Result<ScanEntry> read_scan(const YAML::Node& node, std::size_t index, const ScanSet& set, const std::string& file) {
  std::string where = fmt::format("{}: scans[{}]", file, index);
  if (!node.IsMap()) return BadInput(fmt::format("{} ({}): expected a mapping with id, file, pose", where, yaml::line_of(node)));
  ScanEntry entry;
  if (auto st = yaml::read_field(node, "id", entry.id, where); !st) return st.error();
  if (entry.id.empty()) return BadInput(fmt::format("{} ({}): empty id", where, yaml::line_of(node)));
  where = fmt::format("{}: scan '{}'", file, entry.id);
  if (auto st = check_scan_fields(node, where); !st) return st.error();
  std::string scan_file;
  if (auto st = yaml::read_field(node, "file", scan_file, where); !st) return st.error();
  entry.file = scan_file;
  std::error_code ec;
  if (!fs::is_regular_file(set.resolve(entry), ec))
    return BadInput(fmt::format("{} ({}): scan file '{}' not found (looked for {})", where, yaml::line_of(node["file"]),
                                scan_file, set.resolve(entry).string()));
  if (const YAML::Node n = node["scan"]; n.IsDefined() && !n.IsNull()) {
    long long scan_index = -1;
    if (auto st = yaml::read_field(node, "scan", scan_index, where); !st) return st.error();
    if (scan_index < 0) return BadInput(fmt::format("{} ({}): field 'scan' must be 0 or more", where, yaml::line_of(n)));
    entry.scan = static_cast<std::size_t>(scan_index);
    auto e57 = e57_scan_pose(set.resolve(entry), *entry.scan, where + " (" + yaml::line_of(n) + ")");
    if (!e57) return e57.error();
    entry.T_world_scanner = Eigen::Translation3d(-set.origin) * *e57;
  }
  for (const char* key : {"sigma_m", "sigma_deg"}) {
    if (!node[key].IsDefined() || node[key].IsNull()) continue;
    double sigma = 0.0;
    if (auto st = yaml::read_field(node, key, sigma, where); !st) return st.error();
    if (!(sigma > 0.0)) return BadInput(fmt::format("{} ({}): field '{}' must be above 0", where, yaml::line_of(node[key]), key));
    (std::string_view(key) == "sigma_m" ? entry.sigma_m : entry.sigma_deg) = sigma;
  }
  if (entry.scan && !node["pose"].IsDefined()) return entry;  // the E57 scan's own pose, in the world frame
  if (const YAML::Node p = node["pose"]; !p.IsDefined() || p.IsNull()) {
    entry.T_world_scanner = Pose3::Identity();
    entry.pose_known = false;  // `pose: ~` (or none): to be found by `register`
    return entry;
  }
  auto pose = read_pose(node, where);
  if (!pose) return pose.error();
  entry.T_world_scanner = *pose;
  return entry;
}

Status read_fit(const YAML::Node& node, const std::string& where, double& fitness, double& rmse_m, int& iterations,
                bool& converged) {
  Status st = yaml::read_field(node, "fitness", fitness, where);
  if (st) st = yaml::read_field(node, "rmse_m", rmse_m, where);
  if (st) st = yaml::read_field(node, "iterations", iterations, where);
  if (st) st = yaml::read_field(node, "converged", converged, where);
  return st;
}

Result<RegistrationBlock> read_registration(const YAML::Node& node, const std::set<std::string>& ids, const std::string& file) {
  const std::string where = file + ": registration";
  RegistrationBlock block;
  if (!node.IsMap()) return BadInput(fmt::format("{} ({}): expected a mapping", where, yaml::line_of(node)));
  if (auto st = yaml::read_field(node, "method", block.method, where); !st) return st.error();
  auto known = [&](const std::string& id, const std::string& at, const YAML::Node& n) -> Status {
    if (ids.count(id)) return {};
    return BadInput(fmt::format("{} ({}): scan id '{}' is not in scans", at, yaml::line_of(n), id));
  };
  for (std::size_t i = 0; node["scans"] && i < node["scans"].size(); ++i) {
    const YAML::Node n = node["scans"][i];
    ScanRegistration r;
    const std::string at = fmt::format("{}.scans[{}]", where, i);
    if (auto st = yaml::read_field(n, "id", r.id, at); !st) return st.error();
    if (auto st = known(r.id, at, n); !st) return st.error();
    const std::string named = at + " '" + r.id + "'";
    Status st = read_fit(n, named, r.fitness, r.rmse_m, r.iterations, r.converged);
    if (st) st = yaml::read_field(n, "moved_m", r.moved_m, named, true);
    if (st) st = yaml::read_field(n, "moved_deg", r.moved_deg, named, true);
    if (st) st = yaml::read_field(n, "move_sigmas", r.move_sigmas, named, true);
    if (st) st = yaml::read_field(n, "degenerate_directions", r.degenerate_directions, named, true);
    if (st) st = yaml::read_field(n, "degenerate", r.degenerate, named, true);
    if (st) st = yaml::read_field(n, "smallest_eigenvalue", r.smallest_eigenvalue, named, true);
    if (st) st = yaml::read_field(n, "eigenvalue_ratio", r.eigenvalue_ratio, named, true);
    if (st) st = yaml::read_field(n, "suspect", r.suspect, named, true);
    if (st) st = yaml::read_field(n, "suspect_reason", r.suspect_reason, named, true);
    if (!st) return st.error();
    block.scans.push_back(r);
  }
  for (std::size_t i = 0; node["pairs"] && i < node["pairs"].size(); ++i) {
    const YAML::Node n = node["pairs"][i];
    PairRegistration p;
    const std::string at = fmt::format("{}.pairs[{}]", where, i);
    Status st = yaml::read_field(n, "source", p.source, at);
    if (st) st = yaml::read_field(n, "target", p.target, at);
    if (st) st = known(p.source, at, n);
    if (st) st = known(p.target, at, n);
    if (st) st = read_fit(n, at, p.fitness, p.rmse_m, p.iterations, p.converged);
    if (st) st = yaml::read_field(n, "overlap", p.overlap, at, /*optional=*/true);
    if (st) st = yaml::read_field(n, "disagreement_m", p.disagreement_m, at, true);
    if (st) st = yaml::read_field(n, "weight", p.weight, at, true);
    if (st) st = yaml::read_field(n, "degenerate_directions", p.degenerate_directions, at, true);
    if (st) st = yaml::read_field(n, "eigenvalue_ratio", p.eigenvalue_ratio, at, true);
    if (!st) return st.error();
    block.pairs.push_back(p);
  }
  // Candidate pairs may name scans that were left out (listed as "id: why" in left_out).
  for (std::size_t i = 0; node["left_out"] && i < node["left_out"].size(); ++i)
    block.left_out.push_back(node["left_out"][i].Scalar());
  std::set<std::string> tried = ids;
  for (const auto& l : block.left_out) tried.insert(l.substr(0, l.find(": ")));
  const auto tried_scan = [&](const std::string& id, const std::string& at, const YAML::Node& n) -> Status {
    if (tried.count(id)) return {};
    return BadInput(fmt::format("{} ({}): scan id '{}' is neither in scans nor in left_out", at, yaml::line_of(n), id));
  };
  for (std::size_t i = 0; node["candidate_pairs"] && i < node["candidate_pairs"].size(); ++i) {
    const YAML::Node n = node["candidate_pairs"][i];
    CandidatePairRegistration p;
    const std::string at = fmt::format("{}.candidate_pairs[{}]", where, i);
    long long matches = 0, inliers = 0;
    Status st = yaml::read_field(n, "source", p.source, at);
    if (st) st = yaml::read_field(n, "target", p.target, at);
    if (st) st = tried_scan(p.source, at, n);
    if (st) st = tried_scan(p.target, at, n);
    if (st) st = yaml::read_field(n, "matches", matches, at);
    if (st) st = yaml::read_field(n, "inliers", inliers, at);
    if (st) st = yaml::read_field(n, "fitness", p.fitness, at);
    if (st) st = yaml::read_field(n, "overlap", p.overlap, at);
    if (st) st = yaml::read_field(n, "kept", p.kept, at);
    if (st) st = yaml::read_field(n, "why", p.why, at, /*optional=*/true);
    if (!st) return st.error();
    if (matches < 0 || inliers < 0) return BadInput(fmt::format("{} ({}): negative count", at, yaml::line_of(n)));
    p.matches = static_cast<std::size_t>(matches);
    p.inliers = static_cast<std::size_t>(inliers);
    block.candidate_pairs.push_back(p);
  }
  return block;
}

void emit_pose(YAML::Emitter& out, const Pose3& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d t = T.translation();
  out << YAML::Key << "pose" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "translation" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(t.x()) << num(t.y()) << num(t.z()) << YAML::EndSeq;
  out << YAML::Key << "rotation" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(q.w()) << num(q.x()) << num(q.y()) << num(q.z())
      << YAML::EndSeq;
  out << YAML::EndMap;
}

void emit_fit(YAML::Emitter& out, double fitness, double rmse_m, int iterations, bool converged) {
  out << YAML::Key << "fitness" << YAML::Value << num(fitness) << YAML::Key << "rmse_m" << YAML::Value << num(rmse_m);
  out << YAML::Key << "iterations" << YAML::Value << iterations << YAML::Key << "converged" << YAML::Value << converged;
}

void emit_registration(YAML::Emitter& out, const RegistrationBlock& block) {
  out << YAML::Key << "registration" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "method" << YAML::Value << block.method;
  out << YAML::Key << "scans" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : block.scans) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << s.id;
    emit_fit(out, s.fitness, s.rmse_m, s.iterations, s.converged);
    out << YAML::Key << "moved_m" << YAML::Value << num(s.moved_m) << YAML::Key << "moved_deg" << YAML::Value
        << num(s.moved_deg) << YAML::Key << "move_sigmas" << YAML::Value << num(s.move_sigmas);
    out << YAML::Key << "degenerate_directions" << YAML::Value << s.degenerate_directions;
    if (!s.degenerate.empty()) out << YAML::Key << "degenerate" << YAML::Value << s.degenerate;
    out << YAML::Key << "smallest_eigenvalue" << YAML::Value << num(s.smallest_eigenvalue) << YAML::Key
        << "eigenvalue_ratio" << YAML::Value << num(s.eigenvalue_ratio);
    out << YAML::Key << "suspect" << YAML::Value << s.suspect;
    if (s.suspect) out << YAML::Key << "suspect_reason" << YAML::Value << s.suspect_reason;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::Key << "pairs" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : block.pairs) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "source" << YAML::Value << p.source;
    out << YAML::Key << "target" << YAML::Value << p.target;
    emit_fit(out, p.fitness, p.rmse_m, p.iterations, p.converged);
    out << YAML::Key << "overlap" << YAML::Value << num(p.overlap);
    out << YAML::Key << "disagreement_m" << YAML::Value << num(p.disagreement_m) << YAML::Key << "weight" << YAML::Value
        << num(p.weight) << YAML::Key << "degenerate_directions" << YAML::Value << p.degenerate_directions << YAML::Key
        << "eigenvalue_ratio" << YAML::Value << num(p.eigenvalue_ratio) << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!block.candidate_pairs.empty()) {
    out << YAML::Key << "candidate_pairs" << YAML::Value << YAML::BeginSeq;
    for (const auto& p : block.candidate_pairs) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "source" << YAML::Value << p.source;
      out << YAML::Key << "target" << YAML::Value << p.target << YAML::Key << "matches" << YAML::Value << p.matches;
      out << YAML::Key << "inliers" << YAML::Value << p.inliers << YAML::Key << "fitness" << YAML::Value << num(p.fitness);
      out << YAML::Key << "overlap" << YAML::Value << num(p.overlap) << YAML::Key << "kept" << YAML::Value << p.kept;
      if (!p.why.empty()) out << YAML::Key << "why" << YAML::Value << p.why;
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  if (!block.left_out.empty()) {
    out << YAML::Key << "left_out" << YAML::Value << YAML::BeginSeq;
    for (const auto& s : block.left_out) out << s;
    out << YAML::EndSeq;
  }
  out << YAML::EndMap;
}

}  // namespace

Result<ScanSet> read_scan_set(const fs::path& path) {
  auto root = yaml::load_file(path);
  if (!root) return root.error();
  const std::string file = path.string();
  if (!root->IsMap()) return BadInput(fmt::format("{}: expected a mapping with 'frame' and 'scans'", file));
  ScanSet set;
  set.base_dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (auto st = yaml::read_field(*root, "frame", set.frame, file, /*optional=*/true); !st) return st.error();
  if (const YAML::Node o = (*root)["origin"]; o.IsDefined() && !o.IsNull()) {
    double xyz[3];
    if (auto st = yaml::read_numbers(*root, "origin", xyz, file); !st) return st.error();
    set.origin = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  }
  const YAML::Node scans = (*root)["scans"];
  if (!scans.IsDefined() || !scans.IsSequence())
    return BadInput(fmt::format("{}: missing field 'scans' (a list of {{id, file, pose}})", file));
  if (scans.size() == 0) return BadInput(fmt::format("{}: 'scans' is empty", file));
  std::set<std::string> ids;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    auto entry = read_scan(scans[i], i, set, file);
    if (!entry) return entry.error();
    if (!ids.insert(entry->id).second)
      return BadInput(fmt::format("{}: scans[{}] ({}): duplicate scan id '{}'", file, i, yaml::line_of(scans[i]), entry->id));
    set.scans.push_back(std::move(entry).value());
  }
  if (const YAML::Node level = (*root)["level"]; level.IsDefined() && !level.IsNull()) {
    const std::string where = file + ": level";
    LevelRecord record;
    auto pose = read_pose(level, where);
    if (!pose) return pose.error();
    record.T_levelled_original = *pose;
    if (auto st = yaml::read_field(level, "source", record.source, where, true); !st) return st.error();
    if (auto st = yaml::read_field(level, "tilt_deg", record.tilt_deg, where, true); !st) return st.error();
    set.level = record;
  }
  if (const YAML::Node reg = (*root)["registration"]; reg.IsDefined() && !reg.IsNull()) {
    auto block = read_registration(reg, ids, file);
    if (!block) return block.error();
    set.registration = std::move(block).value();
  }
  return set;
}

Status write_scan_set(const fs::path& path, const ScanSet& scans) {
  std::set<std::string> ids;
  for (const auto& s : scans.scans) {
    if (s.id.empty()) return BadInput(fmt::format("{}: cannot write a scan with an empty id", path.string()));
    if (!ids.insert(s.id).second) return BadInput(fmt::format("{}: cannot write duplicate scan id '{}'", path.string(), s.id));
  }
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "frame" << YAML::Value << scans.frame;
  if (!scans.origin.isZero())
    out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(scans.origin.x()) << num(scans.origin.y())
        << num(scans.origin.z()) << YAML::EndSeq;
  out << YAML::Key << "scans" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : scans.scans) {
    out << YAML::BeginMap << YAML::Key << "id" << YAML::Value << s.id;
    out << YAML::Key << "file" << YAML::Value << s.file.generic_string();
    if (s.scan) out << YAML::Key << "scan" << YAML::Value << *s.scan;
    if (s.pose_known) emit_pose(out, s.T_world_scanner);
    else if (s.scan) out << YAML::Key << "pose" << YAML::Value << YAML::Null;  // not the E57 scan's pose
    if (s.sigma_m) out << YAML::Key << "sigma_m" << YAML::Value << num(*s.sigma_m);
    if (s.sigma_deg) out << YAML::Key << "sigma_deg" << YAML::Value << num(*s.sigma_deg);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (scans.level) {
    out << YAML::Key << "level" << YAML::Value << YAML::BeginMap << YAML::Key << "source" << YAML::Value
        << scans.level->source << YAML::Key << "tilt_deg" << YAML::Value << num(scans.level->tilt_deg);
    emit_pose(out, scans.level->T_levelled_original);
    out << YAML::EndMap;
  }
  if (scans.registration) emit_registration(out, *scans.registration);
  out << YAML::EndMap;
  if (!out.good()) return BadInput(fmt::format("{}: YAML emitter error: {}", path.string(), out.GetLastError()));
  return write_file_atomic(path, [&](std::ostream& os) {
    os << out.c_str() << "\n";
    return Status{};
  });
}

Status require_known_poses(const ScanSet& set, const fs::path& path) {
  for (const auto& s : set.scans)
    if (!s.pose_known)
      return BadInput(fmt::format("{}: scan '{}' has no pose (register the scans first: texgrid register {} -o registered.yaml)",
                                  path.string(), s.id, path.string()));
  return {};
}

Result<ScanCloud> read_scan_cloud(const ScanSet& set, const ScanEntry& entry, const ProgressFn& progress) {
  ScanCloud out;
  if (entry.scan) {
    auto read = read_e57_scan(set.resolve(entry), *entry.scan, progress);
    if (!read) return read.error();
    out.cloud = std::move(read->read.cloud);
    out.info = std::move(read->read.info);
  } else {
    auto read = read_cloud(set.resolve(entry), progress);
    if (!read) return read.error();
    out.cloud = std::move(read->cloud);
    out.info = std::move(read->info);
  }
  out.folded_origin = out.cloud.origin;
  out.T_world_cloud = entry.T_world_scanner * Eigen::Translation3d(out.cloud.origin);
  out.cloud.origin.setZero();
  return out;
}

}  // namespace texgrid::formats
