# Modules, bottom floor first (docs/architecture.md): a module may use only
# modules listed above it.
add_subdirectory(common)
