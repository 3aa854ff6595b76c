#pragma once
// The list of `texgrid` subcommands: name, one-line description, and which program runs it. The
// front program (`texgrid`) runs the light ones itself and hands the rest to their own executables
// in libexec/texgrid/, so `--help`, `--version` and `info` never load PCL, OpenVDB or Embree.
#include <span>
#include <string_view>

namespace texgrid::cli {

struct CommandInfo {
  std::string_view name;
  std::string_view description;  ///< shown by `texgrid --help` and `texgrid NAME --help`
  bool in_front = false;         ///< runs inside `texgrid` itself; otherwise libexec/texgrid/texgrid-NAME
};

/// Every subcommand, alphabetical (the order `texgrid --help` lists them in).
std::span<const CommandInfo> command_table();

/// The entry for `name`, or nullptr.
const CommandInfo* find_command(std::string_view name);

/// The description of a subcommand in the table (its adder passes it to CLI11).
std::string describe_command(std::string_view name);

}  // namespace texgrid::cli
