// The README's commands, checked by running them: the walk-through block runs verbatim on the
// example site, and every option on a `texgrid ...` line of any code block is one that
// subcommand's --help lists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "testing/data_paths.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace {

using texgrid::testing::slurp;

const std::filesystem::path kSource = (texgrid::testing::sample_data() / "..").lexically_normal();

/// A fenced code block: its info string ("bash", "" ...), the heading above it, its lines.
struct CodeBlock {
  std::string info;
  std::string heading;
  std::vector<std::string> lines;
};

std::vector<CodeBlock> code_blocks(const std::string& markdown) {
  std::vector<CodeBlock> blocks;
  std::istringstream in(markdown);
  std::string line, heading;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      if (!inside) blocks.push_back({line.substr(3), heading, {}});
      inside = !inside;
    } else if (inside) {
      blocks.back().lines.push_back(line);
    } else if (line.rfind("#", 0) == 0) {
      heading = line;
    }
  }
  return blocks;
}

/// Each `texgrid` command of a block with its continuation lines (backslash-continued, or indented
/// lines under it), comments removed.
std::vector<std::string> texgrid_commands(const CodeBlock& block) {
  std::vector<std::string> commands;
  bool continued = false;
  for (const std::string& raw : block.lines) {
    std::string line = raw.substr(0, raw.find('#'));
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) {
      continued = false;
      continue;
    }
    const bool starts = line.compare(first, 8, "texgrid ") == 0;
    if (starts) {
      commands.push_back(line.substr(first));
    } else if (!commands.empty() && (continued || first > 0)) {
      commands.back() += " " + line.substr(first);
    }
    const auto last = line.find_last_not_of(' ');
    continued = line[last] == '\\';
  }
  return commands;
}

TEST(Readme, EveryOptionOfEveryTexgridLineIsOneItsSubcommandTakes) {
  const auto blocks = code_blocks(slurp(kSource / "README.md"));
  const texgrid::testing::TempDir dir("readme_help");
  std::map<std::string, std::string> help;  // subcommand -> its --help text
  std::size_t checked = 0;
  const std::regex option("--[a-z][a-z0-9-]*");
  for (const CodeBlock& block : blocks) {
    for (const std::string& command : texgrid_commands(block)) {
      std::istringstream words(command.substr(8));
      std::string sub, second;
      words >> sub >> second;
      std::vector<std::string> subcommands;
      if (sub == "ingest") {  // `ingest e57|ptx FILE`: each alternative
        std::istringstream alternatives(second);
        for (std::string a; std::getline(alternatives, a, '|');) subcommands.push_back("ingest " + a);
      } else if (sub.rfind("-", 0) != 0) {
        subcommands.push_back(sub);
      }
      for (const std::string& s : subcommands) {
        if (!help.count(s)) {
          const int code = texgrid::testing::run_texgrid(s + " --help", dir / "help.txt", dir / "help.txt");
          const std::string text = slurp(dir / "help.txt");
          ASSERT_EQ(code, 0) << "README names `texgrid " << s << "`, which --help does not know:\n" << text;
          help[s] = text;
        }
        for (std::sregex_iterator it(command.begin(), command.end(), option), end; it != end; ++it) {
          const std::regex listed("(^|[ ,])" + it->str() + "($|[ =\\[,\n])");
          EXPECT_TRUE(std::regex_search(help[s], listed))
              << "README (under \"" << block.heading << "\"): `texgrid " << s << "` has no option " << it->str()
              << "\n  in: " << command;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(help.size(), 15u) << "the command reference should name every subcommand";
  EXPECT_GT(checked, 100u);
}

TEST(Readme, TheWalkThroughRunsAsWritten) {
  const auto blocks = code_blocks(slurp(kSource / "README.md"));
  const CodeBlock* walk = nullptr;
  for (const CodeBlock& block : blocks) {
    if (block.info == "bash" && block.heading.rfind("## Walk-through", 0) == 0) walk = &block;
  }
  ASSERT_NE(walk, nullptr) << "README has no ```bash block under a \"## Walk-through\" heading";
  const texgrid::testing::TempDir dir("readme_walk_through");
  std::filesystem::create_directory_symlink(kSource / "sample_data", dir / "sample_data");
  std::ofstream script(dir / "walk_through.sh");
  script << "set -euo pipefail\n";
  for (const std::string& line : walk->lines) script << line << "\n";
  script.close();
  const auto bin = std::filesystem::path(texgrid::testing::texgrid_binary()).parent_path();
  const int code = texgrid::testing::run_shell("cd '" + dir.string() + "' && PATH='" + bin.string() +
                                               "':\"$PATH\" bash walk_through.sh > walk_through.log 2>&1");
  ASSERT_EQ(code, 0) << slurp(dir / "walk_through.log");
  // What the text after the block says the walk-through leaves behind.
  for (const char* file : {"work/site/registered.yaml", "work/site/map/map.yaml", "work/site/map/floor.yaml",
                           "work/site/map/floor.pgm", "work/site/map.glb", "work/site/laser/summary.json",
                           "work/site/camera/trajectory_best.tum", "work/site/floorline/summary.json",
                           "work/site/paths.png", "work/site/errors.png"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / file)) << file;
  }
  const std::string summary = slurp(dir / "work/site/laser/summary.json");
  EXPECT_NE(summary.find("\"dead_reckoning\""), std::string::npos) << "errors against ground truth and dead reckoning";
}

}  // namespace
