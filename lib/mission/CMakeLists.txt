swarmproof_component(NAME mission KIND STATIC
  SRCS operation.cc mission.cc mission_token.cc mission_tree.cc tree_file.cc proof_json.cc announcement.cc mission_update.cc strict_json.cc
  DEPS merkle crypto util
  EXTERNAL nlohmann_json::nlohmann_json)
