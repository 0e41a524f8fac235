# The calibration experiment: the one-object pipeline on many objects.
graspscore_library(experiments
  SOURCES calibration_experiment.cc
  DEPS graspscore::pipeline)
