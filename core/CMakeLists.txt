# core: pure computation. No I/O, no threads, no clocks, no driver or system headers.
add_library(mwd_core STATIC
  calibration.cpp
  survey.cpp
  trig_polynomial.cpp
  sweep_collector.cpp
  reference_azimuth.cpp
  compensator.cpp
  config_problem.cpp
  correction_rule.cpp
  fit_status.cpp
  sweep_fit.cpp
  frame_processor.cpp
  sensor_model.cpp
  vector_model.cpp
  geomagnetic_model.cpp
  station_survey.cpp
  station_detector.cpp
  sweep_frames.cpp
  vector_tracker.cpp
  survey_qc.cpp
  tool_calibration.cpp
  stand_fit.cpp
  tumble_fit.cpp
  normal_gravity.cpp
  crc32.cpp
  crc16.cpp
  minimum_curvature.cpp
)
add_library(mwd::core ALIAS mwd_core)
mwd_export_headers(mwd_core HEADERS angles.hpp calibration_qc.hpp field_overrides.hpp frame.hpp)
target_link_libraries(mwd_core PUBLIC Eigen3::Eigen)
# The fit and survey are the hot paths; -O3 measurably helps Eigen's QR here.
target_compile_options(mwd_core PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
