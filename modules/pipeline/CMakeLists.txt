odamot_add_module(pipeline
  PUBLIC_DEPS odamot::common odamot::io odamot::features odamot::flow odamot::detector odamot::proposals
              odamot::tracking odamot::learning)
