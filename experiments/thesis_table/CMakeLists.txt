# The thesis-table experiment: cluttered scenes, a planner, pick trials and their report.
target_sources(graspscore_experiments PRIVATE planner.cc scenes.cc trial.cc film.cc report.cc thesis_table.cc)
graspscore_install_headers()
