# The live view's decisions (swarmctl view): the state folded from what an
# observer can open, the compact record for replay and its playback clock,
# the projector's homography, the origin rule and the per-client queue bound.
swarmproof_component(NAME view KIND STATIC
  SRCS arena.cc view_model.cc view_record.cc replay_clock.cc homography.cc origin.cc client_queue.cc
  DEPS mission metrics util
  EXTERNAL Eigen3::Eigen nlohmann_json::nlohmann_json)
