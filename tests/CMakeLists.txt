# Integration and end-to-end tests (multi-process, replay, faults) live here;
# unit tests live beside their module.
