swarmproof_component(NAME merkle KIND STATIC
  SRCS tree_hasher.cc merkle_tree.cc inclusion_proof.cc consistency_proof.cc chunk_proof.cc tree_assembler.cc
  DEPS crypto util
  EXTERNAL Threads::Threads)
