add_library(maglev_core STATIC src/rng.cpp src/digest.cpp src/step_engine.cpp src/run_metrics.cpp
  src/transient_analyzer.cpp src/quantile_histogram.cpp
  src/running_deviation.cpp src/waveform.cpp
  src/disturbance_schedule.cpp src/percentile.cpp src/fault.cpp src/fault_layer.cpp src/least_squares.cpp)
target_include_directories(maglev_core PUBLIC include)
target_link_libraries(maglev_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
maglev_warnings(maglev_core)
