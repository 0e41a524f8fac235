# The calibration experiment needs the simulator (validator and mjcf).
if(TARGET graspscore_validator)
  graspscore_library(experiments
    SOURCES calibration_experiment.cc
    DEPS graspscore::validator)
endif()
