# Localization: models, particle filter on synthetic data, real CARMEN buildings, the CLI.
texgrid_test(localize_models_test localize_models_test.cpp LIBS texgrid::localize)
texgrid_test(localize_filter_test localize_filter_test.cpp LIBS texgrid::localize)
texgrid_test(localize_quality_test localize_quality_test.cpp LIBS texgrid::localize)
texgrid_test(localize_motion_noise_test localize_motion_noise_test.cpp LIBS texgrid::localize)
texgrid_test(localize_carmen_test localize_carmen_test.cpp LIBS texgrid::localize)
texgrid_test(localize_cli_test localize_cli_test.cpp LIBS texgrid::localize nlohmann_json::nlohmann_json)
add_dependencies(localize_cli_test texgrid)
texgrid_test(localize_sim_test localize_sim_test.cpp LIBS texgrid::localize texgrid::sim)
