odamot_add_module(transport
  PUBLIC_DEPS odamot::common odamot::lcmtypes Threads::Threads)
