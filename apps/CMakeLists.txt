add_executable(tdoa_cli
  tdoa/main.cc
  tdoa/command_check.cc
  tdoa/command_convert.cc
  tdoa/command_simulate.cc
  tdoa/command_verify.cc
  tdoa/command_compare.cc
  tdoa/command_solve.cc
  tdoa/command_farfield.cc
  tdoa/command_minimal.cc
  tdoa/report.cc
)
set_target_properties(tdoa_cli PROPERTIES OUTPUT_NAME tdoa)
target_link_libraries(tdoa_cli PRIVATE tdoa::tdoa CLI11::CLI11 tdoa_warnings)

# Benchmarks (docs/bench/): reaches into the search's internals for the band-test kernel.
add_executable(tdoa_bench bench/bench.cc bench/far_field_bench.cc bench/minimal_bench.cc bench/sides_bench.cc)
set_target_properties(tdoa_bench PROPERTIES OUTPUT_NAME tdoa-bench)
target_include_directories(tdoa_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tdoa_bench PRIVATE tdoa::tdoa CLI11::CLI11 tdoa_warnings)
