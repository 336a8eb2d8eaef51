swarmproof_component(NAME util KIND STATIC SRCS page_allocator.cc)
