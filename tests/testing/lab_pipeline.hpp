#pragma once
// The smallest whole pipeline file the runner tests drive: the simulated lab's small preset,
// no registration, one 10 cm OpenVDB map, a floor map and a PLY block mesh, no evaluation.
#include <filesystem>
#include <fstream>
#include <string>

#include "testing/data_paths.hpp"

namespace texgrid::testing {

inline std::filesystem::path write_lab_pipeline(const std::filesystem::path& dir, const std::string& name) {
  const std::filesystem::path p = dir / "pipeline.yaml";
  std::ofstream(p) << "name: " << name << "\n"
                   << "simulate: {world: " << sample_data("worlds/lab.yaml").string() << ", preset: small, seed: 3}\n"
                   << "register: false\n"
                   << "build: {backends: [openvdb], resolution: 0.1}\n"
                   << "floor: {}\n"
                   << "mesh: {styles: [blocks], format: ply}\n"
                   << "eval: false\n";
  return p;
}

}  // namespace texgrid::testing
