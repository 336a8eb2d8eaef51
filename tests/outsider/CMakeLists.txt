# Test-only: swarm-outsider, the attacker of the adversarial tests
# (outsider_test.py). Built on the wire types, the DDS wrappers and the
# topics' contract, not on the daemon: it is another program on the domain.
# Only its `insider` attack (insider.cc) seals with lib/trust, with a real
# credential used where it may not be.
swarmproof_component(NAME swarm-outsider KIND EXECUTABLE TESTONLY
  SRCS main.cc outsider.cc forger.cc insider.cc
  DEPS dds platform trust sync crypto util
  EXTERNAL CLI11::CLI11 nlohmann_json::nlohmann_json)
