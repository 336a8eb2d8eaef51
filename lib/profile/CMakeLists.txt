swarmproof_component(NAME profile KIND STATIC
  SRCS world_profile.cc
  DEPS robot sync mission world util
  EXTERNAL nlohmann_json::nlohmann_json)
