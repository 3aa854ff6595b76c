# Registration on real rooms without sliding (real 7-Scenes frames; skips without ../shared/data).
texgrid_test(register_slide_test register_slide_test.cpp LIBS texgrid::register texgrid::formats_image)
# Degenerate directions, the robust pose graph, the trust region and `register --strict` (synthetic).
texgrid_test(register_checks_test register_checks_test.cpp LIBS texgrid::register)
add_dependencies(register_checks_test texgrid)
# A level map frame: the floor found and rotated to z = 0 (real 7-Scenes frames and a tilted room).
texgrid_test(register_level_test register_level_test.cpp LIBS texgrid::register texgrid::formats_image)
# The pipeline key register.level: auto.
texgrid_test(register_level_spec_test register_level_spec_test.cpp LIBS texgrid::runner)
