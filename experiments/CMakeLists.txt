graspscore_benchmark(bench_analyzer SOURCES bench_analyzer.cc DEPS graspscore::analyzer)
