# Registration: synthetic pairs, loops, targets and bad scans; real scans (skip without
# ../shared/data); RGB-D folders, targets.yaml and the `register` / `ingest rgbd` commands.
texgrid_test(register_test register_test.cpp LIBS texgrid::register)
texgrid_test(neighbor_grid_test neighbor_grid_test.cpp LIBS texgrid::register)
texgrid_test(gicp_convergence_test gicp_convergence_test.cpp LIBS texgrid::register)
texgrid_test(register_real_test register_real_test.cpp LIBS texgrid::register texgrid::formats_image)
texgrid_test(register_io_test register_io_test.cpp LIBS texgrid::register texgrid::formats_image opencv_core opencv_imgcodecs)
add_dependencies(register_io_test texgrid)
# The simulated lab (--preset small) with the default settings: accuracy and large initial errors.
texgrid_test(register_lab_test register_lab_test.cpp LIBS texgrid::register texgrid::sim)
# Registration without initial poses: max clique, GNC-TLS, FPFH pairs (synthetic and real).
texgrid_test(register_global_test register_global_test.cpp LIBS texgrid::register)
texgrid_test(register_colour_test register_colour_test.cpp LIBS texgrid::register)
texgrid_test(register_global_real_test register_global_real_test.cpp LIBS texgrid::register texgrid::formats_image)
texgrid_test(register_global_lab_test register_global_lab_test.cpp LIBS texgrid::register texgrid::sim)
# The small real sets (SUN3D, MRPT) from perturbed published poses against Open3D's figures.
texgrid_test(register_real_sets_test register_real_sets_test.cpp LIBS texgrid::register texgrid::formats_image)
# Known poses as weighted priors in the pose graph.
texgrid_test(register_prior_test register_prior_test.cpp LIBS texgrid::register)
# Color agreement of an aligned pair (registration without poses drops look-alike matches).
texgrid_test(color_agreement_test color_agreement_test.cpp LIBS texgrid::register)
# A scans.yaml mixing known poses (priors) and unknown ones; a wrong known pose is flagged.
texgrid_test(register_mixed_priors_test register_mixed_priors_test.cpp LIBS texgrid::register)
# The registration as tasks (--grow, --pairs I/N, --solve) against the one-process register, by
# hand and through `texgrid run` under the local pool and a single-node Slurm.
texgrid_test(register_tasks_test register_tasks_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(register_tasks_test PRIVATE TEXGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(register_tasks_test texgrid)
