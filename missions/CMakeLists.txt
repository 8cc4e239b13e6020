# missions: plans and their formats, the sequencer, accuracy metrics (depends on core and config only).
add_subdirectory(plan)
add_subdirectory(sequencer)
add_subdirectory(report)
