add_subdirectory(plan)
add_subdirectory(sequencer)
add_subdirectory(report)
