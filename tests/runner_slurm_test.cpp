// The Slurm adapter without a cluster: the sbatch command lines it builds, and what it reads from
// sbatch, squeue and sacct output recorded on Slurm 22.05; the pipeline file's slurm: block.
#include <gtest/gtest.h>

#include <fstream>

#include "cli/runner/executor_slurm_accounting.hpp"
#include "cli/runner/executor_slurm_commands.hpp"
#include "cli/runner/executor_slurm_options.hpp"
#include "testing/temp_dir.hpp"

using texgrid::testing::TempDir;
using namespace texgrid;
using namespace texgrid::pipeline;

TEST(SlurmCommands, SbatchArrayWithDependencyAndResources) {
  SlurmOptions options;
  options.partition = "batch";
  options.time_limit = "30:00";
  options.memory = "4G";
  options.cpus_per_task = 2;
  options.sbatch_args = {"--account=lab"};
  const SlurmJob job{"texgrid-sweep", {0, 1, 2, 5, 7, 8}, {"101", "102"}, "/w/.slurm/sweep/task-%a.log",
                     {"/opt/texgrid/bin/texgrid", "run", "/p/it's.yaml", "--task", "$SLURM_ARRAY_TASK_ID"}};
  const std::vector<std::string> expected = {
      "sbatch", "--parsable", "--job-name=texgrid-sweep", "--output=/w/.slurm/sweep/task-%a.log", "--array=0-2,5,7-8",
      "--dependency=afterok:101:102", "--kill-on-invalid-dep=yes", "--partition=batch", "--time=30:00", "--mem=4G",
      "--cpus-per-task=2", "--account=lab",
      "--wrap=exec '/opt/texgrid/bin/texgrid' 'run' '/p/it'\\''s.yaml' '--task' \"$SLURM_ARRAY_TASK_ID\""};
  EXPECT_EQ(sbatch_command(options, job), expected);
}

TEST(SlurmCommands, SingleJobWithoutDependencyAsksForNothingExtra) {
  const SlurmJob job{"texgrid-build-finish", {}, {}, "/w/finish.log", {"texgrid"}};
  const std::vector<std::string> expected = {"sbatch", "--parsable", "--job-name=texgrid-build-finish",
                                             "--output=/w/finish.log", "--wrap=exec 'texgrid'"};
  EXPECT_EQ(sbatch_command({}, job), expected);
  EXPECT_EQ(array_spec({3}), "3");
  EXPECT_EQ(array_spec({4, 2, 3, 3}), "2-4");
}

TEST(SlurmCommands, SbatchOutputGivesTheJobId) {
  EXPECT_EQ(parse_sbatch_job_id("17\n"), "17");
  EXPECT_EQ(parse_sbatch_job_id("4242;cluster\n"), "4242");
  EXPECT_EQ(parse_sbatch_job_id("sbatch: warning: can't honor --ntasks-per-node set to 1\n31\n"), "31");
  EXPECT_FALSE(parse_sbatch_job_id("sbatch: error: invalid partition specified: gpu\n"
                                   "sbatch: error: Batch job submission failed: Invalid partition name specified\n"));
  EXPECT_FALSE(parse_sbatch_job_id(""));
}

TEST(SlurmAccounting, SacctStatesOfArrayTasksAndSingleJobs) {
  // sacct --noheader --parsable2 --format=JobID,State,ExitCode --jobs=12,13,14 (Slurm 22.05)
  const std::string recorded =
      "12|COMPLETED|0:0\n"
      "12.batch|COMPLETED|0:0\n"
      "13_0|COMPLETED|0:0\n"
      "13_0.batch|COMPLETED|0:0\n"
      "13_1|FAILED|3:0\n"
      "13_1.batch|FAILED|3:0\n"
      "13_2|TIMEOUT|0:0\n"
      "13_2.batch|CANCELLED|0:15\n"
      "13_3|OUT_OF_MEMORY|0:125\n"
      "13_[4-6]|PENDING|0:0\n"
      "14|CANCELLED by 1000|0:0\n";
  const auto states = parse_sacct(recorded);
  ASSERT_EQ(states.size(), 7u);
  EXPECT_EQ(states[0].job_id, "12");
  EXPECT_FALSE(states[0].array_task);
  EXPECT_TRUE(slurm_state_succeeded(states[0].state));
  EXPECT_EQ(states[2].job_id, "13");
  EXPECT_EQ(states[2].array_task, 1u);
  EXPECT_EQ(states[2].state, "FAILED");
  EXPECT_EQ(states[2].exit_code, 3);
  EXPECT_EQ(states[3].state, "TIMEOUT");
  EXPECT_EQ(states[4].state, "OUT_OF_MEMORY");
  EXPECT_EQ(states[4].signal, 125);
  EXPECT_FALSE(states[5].array_task) << "a pending range has no single task";
  EXPECT_EQ(states[5].state, "PENDING");
  EXPECT_EQ(states[6].state, "CANCELLED");
  EXPECT_FALSE(slurm_state_succeeded(states[6].state));
  EXPECT_TRUE(parse_sacct("sacct: error: Slurm accounting storage is disabled\n").empty());
}

TEST(SlurmAccounting, SqueueListsJobsStillQueuedOrRunning) {
  // squeue --me --noheader --array --format=%F|%T
  const std::string recorded = "13|RUNNING\n13|RUNNING\n13|PENDING\n15|PENDING\n";
  EXPECT_EQ(parse_squeue_active(recorded), (std::set<std::string>{"13", "15"}));
  EXPECT_TRUE(parse_squeue_active("").empty());
}

TEST(SlurmOptions, PipelineBlockIsReadAndBadFieldsNameTheLine) {
  const TempDir dir("slurm_options");
  std::ofstream(dir / "p.yaml") << "name: x\nslurm:\n  partition: batch\n  time: \"10:00\"\n  mem: 2G\n"
                                   "  cpus_per_task: 2\n  sbatch_args: [--account=lab]\n";
  auto options = read_slurm_options(dir / "p.yaml");
  ASSERT_TRUE(options.ok()) << options.error().message;
  EXPECT_EQ(options->partition, "batch");
  EXPECT_EQ(options->time_limit, "10:00");
  EXPECT_EQ(options->memory, "2G");
  EXPECT_EQ(options->cpus_per_task, 2);
  EXPECT_EQ(options->sbatch_args, std::vector<std::string>{"--account=lab"});

  std::ofstream(dir / "none.yaml") << "name: x\n";
  ASSERT_TRUE(read_slurm_options(dir / "none.yaml").ok());
  EXPECT_TRUE(read_slurm_options(dir / "none.yaml")->partition.empty());

  std::ofstream(dir / "bad.yaml") << "name: x\nslurm:\n  partition: batch\n  memory: 2G\n";
  auto bad = read_slurm_options(dir / "bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kBadInput);
  EXPECT_NE(bad.error().message.find("line 4"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("memory"), std::string::npos) << bad.error().message;

  std::ofstream(dir / "cpus.yaml") << "name: x\nslurm: {cpus_per_task: many}\n";
  auto cpus = read_slurm_options(dir / "cpus.yaml");
  ASSERT_FALSE(cpus.ok());
  EXPECT_NE(cpus.error().message.find("cpus_per_task"), std::string::npos) << cpus.error().message;
}
