# texgrid::sensors: the sensor-model factory (SensorKind + configuration -> SensorModel). It sits
# above the three model libraries it chooses among, so the filter needs none of them.
add_library(texgrid_sensors sensor_factory.cpp)
add_library(texgrid::sensors ALIAS texgrid_sensors)
target_include_directories(texgrid_sensors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_sensors
  PUBLIC texgrid::localize texgrid::laser_model texgrid::camera_model texgrid::floorline
  PRIVATE fmt::fmt)
texgrid_warnings(texgrid_sensors)
