# Mesh styles and floor maps on a large map: `mesh_bench [MAPDIR]`.
texgrid_bench(mesh_bench mesh_bench.cpp
  LIBS texgrid::mesh texgrid::floor texgrid::grid texgrid::formats fmt::fmt)
