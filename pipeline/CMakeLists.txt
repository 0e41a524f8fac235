# The one-object pipeline behind `graspscore run` and the experiments.
graspscore_library(pipeline
  SOURCES pipeline.cc
  DEPS graspscore::renders graspscore::validator graspscore::mjcf graspscore::analyzer)
