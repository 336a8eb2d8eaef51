swarmproof_component(NAME merkle KIND STATIC
  SRCS tree_hasher.cc merkle_tree.cc inclusion_proof.cc consistency_proof.cc
  DEPS crypto util
  EXTERNAL Threads::Threads)
