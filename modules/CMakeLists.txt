# Modules, bottom floor first (docs/architecture.md). A module uses only
# modules on lower floors; modules on one floor are independent.
#   floor 0: common (and the generated lcmtypes), process (POSIX child processes)
add_subdirectory(common)
add_subdirectory(process)
#   floor 1: io, features, flow, transport (the only module that knows LCM)
add_subdirectory(io)
add_subdirectory(features)
add_subdirectory(flow)
add_subdirectory(transport)
#   floor 2: detector, proposals, eval
add_subdirectory(detector)
add_subdirectory(proposals)
add_subdirectory(eval)
#   floor 3: tracking, learning
add_subdirectory(tracking)
add_subdirectory(learning)
#   floor 4: pipeline (the stages of the process graph, shared by the nodes and the runner)
add_subdirectory(pipeline)
