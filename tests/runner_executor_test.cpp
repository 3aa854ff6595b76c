// The executors' scheduling with a fake `texgrid`: which stages and tasks may run at once, a pool
// of N that really overlaps independent work, a failed task that stops only its dependants, and a
// next run that redoes only what failed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

#include "cli/runner/executor_dag.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/stage_folder.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using namespace texgrid;
using namespace texgrid::pipeline;

namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read(const fs::path& p) { return texgrid::testing::slurp(p); }

/// Fake `texgrid`, safe to call from several threads: ["copy", IN, OUT] copies a file after a
/// short sleep, ["fail", OUT] exits 3 (unless the file `heal` exists; then it writes OUT). Records
/// every call and the most calls that were running at once.
struct FakeTexgrid {
  fs::path heal;
  std::mutex mutex;
  std::vector<std::string> calls;  // the OUT argument of each call, in start order
  std::atomic<int> running{0}, most_at_once{0};

  int operator()(const std::vector<std::string>& args, const fs::path&) {
    {
      std::lock_guard lock(mutex);
      calls.push_back(args.back());
    }
    const int now = ++running;
    for (int seen = most_at_once; now > seen && !most_at_once.compare_exchange_weak(seen, now);) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    int code = 0;
    if (args.at(0) == "fail" && !fs::exists(heal)) code = 3;
    else if (args.at(0) == "fail") write(args.back(), "healed");
    else fs::copy_file(args.at(1), args.at(2), fs::copy_options::overwrite_existing);
    --running;
    return code;
  }
  int count(const std::string& out_suffix) {
    std::lock_guard lock(mutex);
    return static_cast<int>(std::count_if(calls.begin(), calls.end(), [&](const std::string& c) { return c.ends_with(out_suffix); }));
  }
};

/// a, b, c read the input; d reads a and c.
std::vector<StagePlan> diamond(const fs::path& input, const fs::path& work) {
  auto copy = [&](const std::string& name, const fs::path& from) {
    return StagePlan{name, "test", {{{"copy", from.string(), "{OUT}/" + name + ".txt"}, ""}}, {from}, {}};
  };
  std::vector<StagePlan> plan = {copy("a", input), copy("b", input), copy("c", input)};
  plan.push_back({"d", "test",
                  {{{"copy", (work / "a" / "a.txt").string(), "{OUT}/d1.txt"}, ""},
                   {{"copy", (work / "c" / "c.txt").string(), "{OUT}/d2.txt"}, ""}},
                  {work / "a", work / "c"}, {}});
  return plan;
}

/// The diamond in WORK whose stage c has a second, independent task that fails until `heal`
/// exists; the input file holds `input`.
struct FailingDiamond {
  FailingDiamond(const std::string& name, const std::string& input) : dir(name), work(dir / "work") {
    write(dir / "in.txt", input);
    plan = diamond(dir / "in.txt", work);
    plan[2].commands.push_back({{"fail", "{OUT}/late.txt"}, ""});
    fake.heal = dir / "heal";
  }
  CommandRunner runner() {
    return [this](const auto& a, const auto& o) { return fake(a, o); };
  }
  TempDir dir;
  fs::path work;
  std::vector<StagePlan> plan;
  FakeTexgrid fake;
};

}  // namespace

TEST(ExecutorDag, StagesWaitOnlyForTheFoldersTheyRead) {
  const TempDir dir("dag_stages");
  const auto plan = diamond(dir / "in.txt", dir / "work");
  const auto deps = stage_dependencies(plan, dir / "work");
  EXPECT_TRUE(deps[0].empty() && deps[1].empty() && deps[2].empty());
  EXPECT_EQ(deps[3], (std::vector<std::size_t>{0, 2}));
  const auto tasks = task_dependencies(plan[3]);
  EXPECT_TRUE(tasks[0].empty() && tasks[1].empty()) << "two copies into different files are independent";
}

TEST(ExecutorDag, PlannedPipelineRunsBackendsRunsAndSweepSideBySide) {
  const TempDir dir("dag_plan");
  write(dir / "p.yaml",
        "name: x\ninputs: {scans: s.yaml, robot: robot}\nregister: false\nbuild: {backends: [openvdb, octomap]}\n"
        "localize:\n  - {sensor: laser}\n  - {sensor: camera}\n"
        "sweep: {sensors: [camera], reference: laser, particles: [12, 50], seeds: 2}\n");
  auto spec = read_pipeline_spec(dir / "p.yaml");
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  const auto stages = plan_pipeline(*spec, dir / "w");
  const auto deps = stage_dependencies(stages, dir / "w");
  auto index = [&](const std::string& name) {
    const auto it = std::find_if(stages.begin(), stages.end(), [&](const StagePlan& s) { return s.name == name; });
    EXPECT_NE(it, stages.end()) << name;
    return static_cast<std::size_t>(it - stages.begin());
  };
  auto needs = [&](const std::string& a, const std::string& b) {
    const auto& d = deps[index(a)];
    return std::find(d.begin(), d.end(), index(b)) != d.end();
  };
  EXPECT_TRUE(deps[index("build-openvdb")].empty());
  EXPECT_TRUE(deps[index("build-octomap")].empty()) << "the backends' builds are independent";
  EXPECT_TRUE(needs("floor-openvdb", "build-openvdb"));
  EXPECT_FALSE(needs("floor-openvdb", "build-octomap"));
  EXPECT_TRUE(needs("mesh-octomap", "build-octomap"));
  EXPECT_FALSE(needs("mesh-octomap", "floor-octomap")) << "floor and mesh of one map are independent";
  EXPECT_TRUE(needs("localize-laser", "floor-openvdb"));
  EXPECT_TRUE(needs("localize-camera", "localize-laser")) << "the camera reads the motion calibrated from the laser run";
  EXPECT_FALSE(needs("localize-laser", "localize-camera"));
  EXPECT_TRUE(needs("eval", "localize-laser") && needs("eval", "localize-camera"));

  const auto& sweep = stages[index("sweep")];
  const auto task_deps = task_dependencies(sweep);
  const auto levels = task_levels(task_deps);
  for (std::size_t t = 0; t + 1 < sweep.commands.size(); ++t) EXPECT_TRUE(task_deps[t].empty()) << "sweep run " << t;
  EXPECT_EQ(task_deps.back().size(), sweep.commands.size() - 1) << "the disagreement waits for every run";
  EXPECT_EQ(levels.back(), 1u);
  EXPECT_EQ(levels.front(), 0u);
}

TEST(LocalExecutor, PoolRunsIndependentStagesAtOnceAndKeepsTheirOrder) {
  const TempDir dir("local_pool");
  write(dir / "in.txt", "x");
  const auto plan = diamond(dir / "in.txt", dir / "seq");
  FakeTexgrid one, pool;
  auto run_one = [&](const auto& a, const auto& o) { return one(a, o); };
  auto run_pool = [&](const auto& a, const auto& o) { return pool(a, o); };
  auto sequential = run_stages(plan, dir / "seq", {}, run_one, {}, 1);
  ASSERT_TRUE(sequential.ok()) << sequential.error().message;
  EXPECT_EQ(one.most_at_once, 1) << "-j 1 runs one task at a time";
  EXPECT_EQ(one.calls.size(), 5u);
  for (std::size_t i = 0; i < one.calls.size(); ++i)
    EXPECT_TRUE(one.calls[i].ends_with(std::vector<std::string>{"a.txt", "b.txt", "c.txt", "d1.txt", "d2.txt"}[i]))
        << "-j 1 keeps the plan's order: " << one.calls[i];

  const auto plan_pool = diamond(dir / "in.txt", dir / "pool");
  ASSERT_TRUE(run_stages(plan_pool, dir / "pool", {}, run_pool, {}, 3).ok());
  EXPECT_EQ(pool.most_at_once, 3) << "a, b and c are independent";
  EXPECT_EQ(read(dir / "pool" / "d" / "d2.txt"), "x");
  EXPECT_TRUE(fs::exists(dir / "pool" / "d" / kStageRecord));
  // d starts only once a and c are in place
  const auto d_first = std::find_if(pool.calls.begin(), pool.calls.end(), [](const std::string& c) { return c.find("d") != std::string::npos && c.ends_with("1.txt"); });
  EXPECT_GE(d_first - pool.calls.begin(), 3);
}

TEST(LocalExecutor, FailedTaskStopsItsDependantsOnlyAndTheNextRunRedoesOnlyIt) {
  FailingDiamond failing("local_fail", "x");
  const fs::path& work = failing.work;
  const auto& plan = failing.plan;
  auto& fake = failing.fake;
  const auto runner = failing.runner();
  for (const int jobs : {1, 3}) {
    SCOPED_TRACE(jobs);
    fs::remove_all(work);
    auto failed = run_stages(plan, work, {}, runner, {}, jobs);
    ASSERT_FALSE(failed.ok());
    EXPECT_EQ(failed.error().code, ErrorCode::kStageFailed);
    EXPECT_NE(failed.error().message.find("stage c failed"), std::string::npos) << failed.error().message;
    EXPECT_NE(failed.error().message.find("not run (they need a failed stage): d"), std::string::npos) << failed.error().message;
    EXPECT_TRUE(fs::exists(work / "a" / kStageRecord) && fs::exists(work / "b" / kStageRecord))
        << "independent stages finish";
    EXPECT_FALSE(fs::exists(work / "c")) << "a failed stage is not put in place";
    EXPECT_FALSE(fs::exists(work / "d")) << "its dependant never starts";
    EXPECT_FALSE(fs::exists(work / ".c.partial"));
    EXPECT_EQ(read(work / ".c.resume" / "c.txt"), "x") << "the stage's finished task is kept for the next run";
  }
  write(fake.heal, "");
  const int copies_of_c = fake.count("c.txt"), copies_of_a = fake.count("a.txt");
  auto again = run_stages(plan, work, {}, runner, {}, 2);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(fake.count("a.txt"), copies_of_a) << "finished stages are skipped";
  EXPECT_EQ(fake.count("c.txt"), copies_of_c) << "the failed stage's finished task is not redone";
  EXPECT_EQ(fake.count("late.txt"), 3) << "only the failed task is redone";
  EXPECT_TRUE((*again)[0].skipped && (*again)[1].skipped && !(*again)[2].skipped && !(*again)[3].skipped);
  EXPECT_EQ(read(work / "c" / "c.txt"), "x");
  EXPECT_EQ(read(work / "c" / "late.txt"), "healed");
  EXPECT_FALSE(fs::exists(work / ".c.resume"));
  EXPECT_FALSE(fs::exists(work / "c" / ".tasks")) << "task markers do not end up in the stage folder";
}

TEST(LocalExecutor, ResumeIsDroppedWhenTheStageChanged) {
  FailingDiamond failing("local_resume_changed", "v1");
  const fs::path& work = failing.work;
  const auto& plan = failing.plan;
  const auto runner = failing.runner();
  ASSERT_FALSE(run_stages(plan, work, {}, runner, {}, 2).ok());
  ASSERT_TRUE(fs::exists(work / ".c.resume"));
  write(failing.dir / "in.txt", "v2");
  write(failing.fake.heal, "");
  ASSERT_TRUE(run_stages(plan, work, {}, runner, {}, 2).ok());
  EXPECT_EQ(read(work / "c" / "c.txt"), "v2") << "a resume folder of other inputs must not be reused";
}

// What each task's process used goes into its stage's record, and comes back from the record when
// the stage is skipped; a runner that measures nothing leaves the tasks without usage.
TEST(LocalExecutor, StageRecordKeepsEveryTasksCpuAndPeakMemory) {
  const TempDir dir("local_usage");
  write(dir / "in.txt", "x");
  const fs::path work = dir / "work";
  const auto plan = diamond(dir / "in.txt", work);
  FakeTexgrid fake;
  auto measured = [&](const std::vector<std::string>& a, const fs::path& o) {
    const int code = fake(a, o);
    const double mib = a.back().ends_with("d2.txt") ? 64.0 : 8.0;
    return CommandResult(code, TaskUsage{0.25, mib});
  };
  auto first = run_stages(plan, work, {}, measured, {}, 2);
  ASSERT_TRUE(first.ok()) << first.error().message;
  const auto& d = (*first)[3];
  ASSERT_EQ(d.tasks.size(), 2u);
  ASSERT_TRUE(d.tasks[1].usage.has_value());
  EXPECT_DOUBLE_EQ(d.tasks[1].usage->max_rss_mib, 64.0);
  EXPECT_DOUBLE_EQ(d.tasks[0].usage->cpu_seconds, 0.25);
  EXPECT_GT(d.tasks[0].seconds, 0.05) << "each task's wall time (the fake sleeps 60 ms)";
  const auto record = nlohmann::json::parse(read(work / "d" / kStageRecord));
  ASSERT_EQ(record.at("tasks").size(), 2u);
  EXPECT_DOUBLE_EQ(record["tasks"][1].at("max_rss_mib").get<double>(), 64.0);

  auto again = run_stages(plan, work, {}, measured, {}, 2);
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE((*again)[3].skipped);
  ASSERT_EQ((*again)[3].tasks.size(), 2u);
  ASSERT_TRUE((*again)[3].tasks[1].usage.has_value()) << "a skipped stage reports the usage of the run that made it";
  EXPECT_DOUBLE_EQ((*again)[3].tasks[1].usage->max_rss_mib, 64.0);

  auto unmeasured = [&](const auto& a, const auto& o) { return fake(a, o); };
  auto forced = run_stages(plan, work, {true, "", ""}, unmeasured, {}, 1);
  ASSERT_TRUE(forced.ok());
  EXPECT_FALSE((*forced)[0].tasks.at(0).usage.has_value());
}
