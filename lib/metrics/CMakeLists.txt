swarmproof_component(NAME metrics KIND INTERFACE)
