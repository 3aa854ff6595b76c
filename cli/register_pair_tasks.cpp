#include "cli/register_pair_tasks.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <charconv>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/progress.hpp"
#include "formats/atomic_file.hpp"
#include "formats/file_digest.hpp"

namespace texgrid::cli {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kGrownFormat = "texgrid registration grown map 1";
constexpr const char* kPairsFormat = "texgrid registration pairs 1";

json pose_json(const formats::Pose3& T) {
  json m = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(T.matrix()(r, c));
  return m;
}

formats::Pose3 pose_of(const json& j) {
  if (!j.is_array() || j.size() != 12) throw std::invalid_argument("a pose is 12 numbers (3 x 4, row by row)");
  formats::Pose3 T = formats::Pose3::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = j.at(static_cast<std::size_t>(4 * r + c)).get<double>();
  return T;
}

json result_json(const pipeline::RegistrationResult& r) {
  json info = json::array();
  for (int i = 0; i < 36; ++i) info.push_back(r.information(i / 6, i % 6));
  return {{"T_target_source", pose_json(r.T_target_source)}, {"converged", r.converged}, {"iterations", r.iterations},
          {"fitness", r.fitness}, {"rmse_m", r.rmse_m}, {"overlap", r.overlap}, {"inliers", r.inliers},
          {"information", info}, {"degenerate_directions", r.degenerate_directions}, {"degenerate", r.degenerate},
          {"smallest_eigenvalue", r.smallest_eigenvalue}, {"eigenvalue_ratio", r.eigenvalue_ratio},
          {"failure", r.failure}};
}

pipeline::RegistrationResult result_of(const json& j) {
  pipeline::RegistrationResult r;
  r.T_target_source = pose_of(j.at("T_target_source"));
  r.converged = j.at("converged").get<bool>();
  r.iterations = j.at("iterations").get<int>();
  r.fitness = j.at("fitness").get<double>();
  r.rmse_m = j.at("rmse_m").get<double>();
  r.overlap = j.at("overlap").get<double>();
  r.inliers = j.at("inliers").get<std::size_t>();
  const json& info = j.at("information");
  if (!info.is_array() || info.size() != 36) throw std::invalid_argument("'information' is 36 numbers (6 x 6)");
  for (int i = 0; i < 36; ++i) r.information(i / 6, i % 6) = info.at(static_cast<std::size_t>(i)).get<double>();
  r.degenerate_directions = j.at("degenerate_directions").get<int>();
  r.degenerate = j.at("degenerate").get<std::string>();
  r.smallest_eigenvalue = j.at("smallest_eigenvalue").get<double>();
  r.eigenvalue_ratio = j.at("eigenvalue_ratio").get<double>();
  r.failure = j.at("failure").get<std::string>();
  return r;
}

json scan_json(const pipeline::ScanOutcome& s) {
  return {{"id", s.id}, {"T_world_scanner", pose_json(s.T_world_scanner)}, {"registered", s.registered},
          {"failure", s.failure}, {"to_map", result_json(s.to_map)}, {"refused", s.refused}};
}

pipeline::ScanOutcome scan_of(const json& j) {
  pipeline::ScanOutcome s;
  s.id = j.at("id").get<std::string>();
  s.T_world_scanner = pose_of(j.at("T_world_scanner"));
  s.registered = j.at("registered").get<bool>();
  s.failure = j.at("failure").get<std::string>();
  s.to_map = result_of(j.at("to_map"));
  s.refused = j.at("refused").get<bool>();
  return s;
}

Status write_json(const std::string& path, const json& j) {
  return formats::write_file_atomic(path, [&](std::ostream& os) -> Status {
    os << j.dump(1) << '\n';
    return {};
  });
}

/// The file parsed and handed to `read`; a syntax error names the byte, a missing or mistyped
/// field the field (and the file).
template <class Fn>
Status read_json(const std::string& path, const char* format, Fn&& read) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return BadInput(fmt::format("{}: cannot open", path));
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    return BadInput(fmt::format("{}: not JSON at byte {}: {}", path, e.byte, e.what()));
  }
  try {
    if (!j.is_object() || j.value("format", "") != format)
      return BadInput(fmt::format("{}: field 'format' is not '{}'", path, format));
    read(j);
  } catch (const std::exception& e) {
    return BadInput(fmt::format("{}: {}", path, e.what()));
  }
  return {};
}

Result<pipeline::GrownRegistration> read_grown(const std::string& path, std::uint64_t& digest) {
  pipeline::GrownRegistration grown;
  auto st = read_json(path, kGrownFormat, [&](const json& j) {
    for (const auto& s : j.at("scans")) grown.report.scans.push_back(scan_of(s));
    grown.report.order = j.at("order").get<std::vector<std::size_t>>();
    grown.pairs = j.at("pairs").get<std::vector<std::pair<std::size_t, std::size_t>>>();
    for (const auto k : grown.report.order)
      if (k >= grown.report.scans.size()) throw std::invalid_argument(fmt::format("field 'order': scan {} of {}", k, grown.report.scans.size()));
    for (const auto& [i, j2] : grown.pairs)
      if (i >= j2 || j2 >= grown.report.scans.size())
        throw std::invalid_argument(fmt::format("field 'pairs': ({}, {}) is not a pair of the {} scans", i, j2, grown.report.scans.size()));
  });
  if (!st) return st.error();
  auto d = formats::fnv1a64_of_file(path);
  if (!d) return d.error();
  digest = *d;
  return grown;
}

/// "I/N" with 1 <= I <= N: the share's 0-based index and the number of shares.
Result<std::pair<std::size_t, std::size_t>> parse_share(const std::string& text) {
  const auto slash = text.find('/');
  std::size_t i = 0, n = 0;
  const auto whole = [](std::string_view s, std::size_t& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc{} && end == s.data() + s.size() && !s.empty();
  };
  if (slash == std::string::npos || !whole(std::string_view(text).substr(0, slash), i) ||
      !whole(std::string_view(text).substr(slash + 1), n) || i < 1 || i > n)
    return Error{ErrorCode::kUsage, fmt::format("--pairs: '{}' is not I/N with 1 <= I <= N", text)};
  return std::pair{i - 1, n};
}

}  // namespace

Result<bool> register_task_mode(const RegisterOptions& o) {
  const int modes = int(o.grow) + int(!o.pairs.empty()) + int(!o.solve.empty());
  if (modes == 0) return o.grown.empty() ? Result<bool>(false)
                                         : Error{ErrorCode::kUsage, "--grown: only with --pairs or --solve"};
  if (modes > 1) return Error{ErrorCode::kUsage, "--grow, --pairs and --solve: one task at a time"};
  if (o.grow != o.grown.empty()) return Error{ErrorCode::kUsage, o.grow ? "--grow writes -o; it takes no --grown"
                                                                        : "--pairs and --solve need --grown GROWN.json"};
  if (o.ignore_poses || o.targets_only)
    return Error{ErrorCode::kUsage, "--grow, --pairs, --solve: registration from the scans' poses (not --ignore-poses or --targets-only)"};
  if ((o.grow || !o.pairs.empty()) && (o.level || o.strict))
    return Error{ErrorCode::kUsage, "--level and --strict belong to --solve, which writes the scans"};
  return true;
}

int run_register_task(const RegisterOptions& o, const std::vector<pipeline::ScanInput>& inputs,
                      const pipeline::RegistrationConfig& config, bool quiet) {
  if (o.grow) {
    ProgressBar bar(fmt::format("growing the map of {} scans", inputs.size()), quiet);
    auto grown = pipeline::grow_registration(inputs, config, [&](double f) { bar.update(f); });
    bar.finish();
    if (!grown) return report(grown.error());
    json scans = json::array();
    for (const auto& s : grown->report.scans) scans.push_back(scan_json(s));
    const json j = {{"format", kGrownFormat}, {"scans", scans}, {"order", grown->report.order}, {"pairs", grown->pairs}};
    if (auto st = write_json(o.out, j); !st) return report(st);
    spdlog::info("wrote {}: {} scans on the map, {} pairs for the pose graph", o.out, grown->report.order.size(),
                 grown->pairs.size());
    return 0;
  }
  const auto share = parse_share(o.pairs);
  if (!share) return report(share.error());
  std::uint64_t digest = 0;
  const auto grown = read_grown(o.grown, digest);
  if (!grown) return report(grown.error());
  const auto [first, last] = pipeline::pair_share(grown->pairs.size(), share->first, share->second);
  ProgressBar bar(fmt::format("aligning pairs {}..{} of {}", first, last, grown->pairs.size()), quiet);
  const auto pairs = pipeline::align_pairs(inputs, config, *grown, first, last);
  bar.finish();
  if (!pairs) return report(pairs.error());
  json list = json::array();
  for (std::size_t p = 0; p < pairs->size(); ++p)
    list.push_back({{"index", first + p}, {"target", (*pairs)[p].target}, {"source", (*pairs)[p].source},
                    {"result", result_json((*pairs)[p].result)}});
  const json j = {{"format", kPairsFormat}, {"grown_fnv1a64", fmt::format("{:016x}", digest)}, {"pairs", list}};
  if (auto st = write_json(o.out, j); !st) return report(st);
  spdlog::info("wrote {}: pairs {}..{} of {}", o.out, first, last, grown->pairs.size());
  return 0;
}

Result<pipeline::RegistrationReport> solve_from_pair_files(const RegisterOptions& o,
                                                           const std::vector<pipeline::ScanInput>& inputs,
                                                           const pipeline::RegistrationConfig& config) {
  std::uint64_t digest = 0;
  auto grown = read_grown(o.grown, digest);
  if (!grown) return grown.error();
  std::vector<std::optional<pipeline::PairOutcome>> pairs(grown->pairs.size());
  for (const auto& file : o.solve) {
    auto st = read_json(file, kPairsFormat, [&](const json& j) {
      if (j.at("grown_fnv1a64").get<std::string>() != fmt::format("{:016x}", digest))
        throw std::invalid_argument(fmt::format("field 'grown_fnv1a64': measured from another grown map than {}", o.grown));
      for (const auto& p : j.at("pairs")) {
        const auto index = p.at("index").get<std::size_t>();
        if (index >= pairs.size()) throw std::invalid_argument(fmt::format("pair {} of {}", index, pairs.size()));
        if (pairs[index]) throw std::invalid_argument(fmt::format("pair {} is also in another pair file", index));
        pairs[index] = pipeline::PairOutcome{p.at("source").get<std::size_t>(), p.at("target").get<std::size_t>(),
                                             result_of(p.at("result")), false};
      }
    });
    if (!st) return st.error();
  }
  std::vector<pipeline::PairOutcome> all;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    if (!pairs[p]) return BadInput(fmt::format("--solve: no pair file holds pair {} of {} (every share of --pairs I/N?)", p, pairs.size()));
    all.push_back(std::move(*pairs[p]));
  }
  return pipeline::solve_registration(inputs, config, *grown, std::move(all));
}

}  // namespace texgrid::cli
