# texgrid::render: the Embree ray caster.
texgrid_test(render_test render_test.cpp LIBS texgrid::render)
