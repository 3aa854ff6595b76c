# A building's storeys: the building world, storeys.yaml, per-storey floor maps end to end.
texgrid_test(sim_building_test sim_building_test.cpp LIBS texgrid::sim texgrid::render)
texgrid_test(floor_storeys_test floor_storeys_test.cpp
  LIBS texgrid::floor texgrid::sim texgrid::render texgrid::formats texgrid::formats_image Eigen3::Eigen)
add_dependencies(floor_storeys_test texgrid)
