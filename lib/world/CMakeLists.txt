swarmproof_component(NAME world KIND STATIC
  SRCS world_config.cc world.cc world_snapshot.cc neighbour_grid.cc
  DEPS crypto util
  EXTERNAL Eigen3::Eigen)
