swarmproof_component(NAME receipt KIND STATIC
  SRCS performance_record.cc receipt.cc record_relay.cc
  DEPS mission trust merkle crypto util
  EXTERNAL nlohmann_json::nlohmann_json)
