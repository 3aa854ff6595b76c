// The staged runner with a fake command runner: skip when unchanged, re-run on change, --force,
// --from, failed stages leave nothing behind; content hashes, stage summaries, the stage kinds
// (pipeline_spec_test: the pipeline file and its plans).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "cli/runner/content_hash.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/stage_kind.hpp"
#include "cli/runner/stage_plan.hpp"
#include "cli/runner/stage_summary.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using namespace texgrid;
using namespace texgrid::pipeline;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Fake `texgrid`: ["copy", IN, OUT] copies a file, ["fail"] exits 3. Counts calls.
struct FakeTexgrid {
  int calls = 0;
  int operator()(const std::vector<std::string>& args, const fs::path&) {
    ++calls;
    if (args.at(0) == "fail") return 3;
    fs::copy_file(args.at(1), args.at(2), fs::copy_options::overwrite_existing);
    return 0;
  }
};

std::vector<StagePlan> two_stages(const fs::path& input, const fs::path& work) {
  return {{"first", "test", {{{"copy", input.string(), "{OUT}/a.txt"}, ""}}, {input}, {}},
          {"second", "test", {{{"copy", (work / "first" / "a.txt").string(), "{OUT}/b.txt"}, ""}}, {work / "first"}, {}}};
}

}  // namespace

TEST(Runner, RunsThenSkipsUnchangedStages) {
  const TempDir dir("runner_skip");
  write(dir / "in.txt", "hello");
  FakeTexgrid fake;
  auto runner = [&](const auto& a, const auto& o) { return fake(a, o); };
  const auto plan = two_stages(dir / "in.txt", dir / "work");
  auto first = run_stages(plan, dir / "work", {}, runner);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_EQ(fake.calls, 2);
  EXPECT_EQ(read(dir / "work" / "second" / "b.txt"), "hello");
  EXPECT_TRUE(fs::exists(dir / "work" / "first" / kStageRecord));

  auto again = run_stages(plan, dir / "work", {}, runner);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(fake.calls, 2) << "unchanged stages must be skipped";
  EXPECT_TRUE((*again)[0].skipped && (*again)[1].skipped);
}

TEST(Runner, ChangedInputReRunsDownstream) {
  const TempDir dir("runner_change");
  write(dir / "in.txt", "v1");
  FakeTexgrid fake;
  auto runner = [&](const auto& a, const auto& o) { return fake(a, o); };
  const auto plan = two_stages(dir / "in.txt", dir / "work");
  ASSERT_TRUE(run_stages(plan, dir / "work", {}, runner).ok());
  write(dir / "in.txt", "v2");
  auto again = run_stages(plan, dir / "work", {}, runner);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(fake.calls, 4);
  EXPECT_EQ(read(dir / "work" / "second" / "b.txt"), "v2");
}

TEST(Runner, ForceAndFromReRunOnPurpose) {
  const TempDir dir("runner_force");
  write(dir / "in.txt", "x");
  FakeTexgrid fake;
  auto runner = [&](const auto& a, const auto& o) { return fake(a, o); };
  const auto plan = two_stages(dir / "in.txt", dir / "work");
  ASSERT_TRUE(run_stages(plan, dir / "work", {}, runner).ok());
  ASSERT_TRUE(run_stages(plan, dir / "work", {false, "second", ""}, runner).ok());
  EXPECT_EQ(fake.calls, 3);
  ASSERT_TRUE(run_stages(plan, dir / "work", {true, "", ""}, runner).ok());
  EXPECT_EQ(fake.calls, 5);
  auto bad = run_stages(plan, dir / "work", {false, "nope", ""}, runner);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kUsage);
  EXPECT_EQ(fake.calls, 5) << "an unknown --from stage must be refused before anything runs";
}

TEST(Runner, FailedStageLeavesOldResultAndNoPartial) {
  const TempDir dir("runner_fail");
  write(dir / "in.txt", "ok");
  FakeTexgrid fake;
  auto runner = [&](const auto& a, const auto& o) { return fake(a, o); };
  auto plan = two_stages(dir / "in.txt", dir / "work");
  ASSERT_TRUE(run_stages(plan, dir / "work", {}, runner).ok());
  plan[1].commands.push_back({{"fail"}, ""});
  auto failed = run_stages(plan, dir / "work", {}, runner);
  ASSERT_FALSE(failed.ok());
  EXPECT_EQ(failed.error().code, ErrorCode::kStageFailed);
  EXPECT_NE(failed.error().message.find("second"), std::string::npos) << failed.error().message;
  EXPECT_FALSE(fs::exists(dir / "work" / ".second.partial"));
  EXPECT_EQ(read(dir / "work" / "second" / "b.txt"), "ok") << "the previous result must survive";
}

TEST(Runner, StalePartialFromKilledRunIsCleared) {
  const TempDir dir("runner_stale");
  write(dir / "in.txt", "ok");
  fs::create_directories(dir / "work" / ".first.partial");
  write(dir / "work" / ".first.partial" / "junk", "half-written");
  FakeTexgrid fake;
  auto runner = [&](const auto& a, const auto& o) { return fake(a, o); };
  ASSERT_TRUE(run_stages(two_stages(dir / "in.txt", dir / "work"), dir / "work", {}, runner).ok());
  EXPECT_FALSE(fs::exists(dir / "work" / ".first.partial"));
  EXPECT_FALSE(fs::exists(dir / "work" / "first" / "junk"));
}

TEST(ContentHash, FolderHashIgnoresRecordAndHiddenFiles) {
  const TempDir dir("runner_hash");
  write(dir / "a", "1");
  const auto h1 = hash_path(dir, {kStageRecord});
  write(dir / kStageRecord, "{\"t\": 1}");
  write(dir / ".tmp", "x");
  ASSERT_TRUE(h1.ok());
  EXPECT_EQ(*h1, *hash_path(dir, {kStageRecord}));
  write(dir / "a", "2");
  EXPECT_NE(*h1, *hash_path(dir, {kStageRecord}));
  EXPECT_FALSE(hash_path(dir / "missing").ok());
}

TEST(StageSummary, UpdateTimesBelowAMillisecondKeepTheirDigits) {
  const auto line = [](double ms) {
    return summary_line("localize", {{"sensor", "laser"}, {"updates", 40}, {"mean_update_ms", ms}});
  };
  EXPECT_EQ(line(0.0423), "laser 40 updates, 42.3 µs per update");
  EXPECT_EQ(line(35.27), "laser 40 updates, 35.3 ms per update");
}

TEST(StageSummary, LocalizeLineShowsConvergenceAndScanFit) {
  // summarize_stage flattens summary.json: "quality.x" are the reference-free measures.
  nlohmann::json s = {{"sensor", "laser"}, {"updates", 40}, {"mean_update_ms", 0.8}, {"converged_update", 3},
                      {"quality.converged_weight", 0.95}, {"quality.mean_scan_fit", 0.914},
                      {"quality.mean_scan_fit_converged", 0.962}};
  EXPECT_EQ(summary_line("localize", s),
            "laser 40 updates, 800.0 µs per update, converged at update 3, scan fit 91% (96% from the converged update)");
  s.erase("converged_update");
  s.erase("quality.mean_scan_fit_converged");
  EXPECT_EQ(summary_line("localize", s), "laser 40 updates, 800.0 µs per update, not converged, scan fit 91%");
  // An older summary.json without the quality block: the line as before.
  EXPECT_EQ(summary_line("localize", {{"sensor", "laser"}, {"updates", 40}, {"mean_update_ms", 0.8}}),
            "laser 40 updates, 800.0 µs per update");
}

TEST(StageKinds, EveryPlannedStageHasAnEntryAndTheDesignDocNamesIt) {
  auto lab = read_pipeline_spec(fs::path(TEXGRID_SAMPLE_DATA) / "pipelines" / "lab.yaml");
  ASSERT_TRUE(lab.ok()) << lab.error().message;
  for (const auto& stage : plan_pipeline(*lab, "/tmp/w")) {
    const StageKind& kind = stage_kind(stage.kind);
    EXPECT_EQ(kind.name, stage.kind) << stage.name << ": no entry in the stage table";
  }
  const std::string design = read(fs::path(TEXGRID_SAMPLE_DATA).parent_path() / "docs" / "design.md");
  for (const StageKind& kind : stage_kinds()) {
    EXPECT_FALSE(kind.inputs.empty()) << kind.name;
    EXPECT_FALSE(kind.outputs.empty()) << kind.name;
    EXPECT_NE(design.find("| `" + std::string(kind.name) + "` |"), std::string::npos)
        << "docs/design.md's stage table lacks " << kind.name;
  }
  // a kind this version does not know (an older stage.json) still gets a line, never a crash
  EXPECT_EQ(summary_line("retired", {{"a", 1}}), "a=1");
}
