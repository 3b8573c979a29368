add_executable(tdoa_cli
  tdoa/main.cc
  tdoa/command_check.cc
  tdoa/command_convert.cc
  tdoa/command_simulate.cc
  tdoa/command_verify.cc
  tdoa/command_compare.cc
  tdoa/command_solve.cc
  tdoa/report.cc
)
set_target_properties(tdoa_cli PROPERTIES OUTPUT_NAME tdoa)
target_link_libraries(tdoa_cli PRIVATE tdoa::tdoa CLI11::CLI11 tdoa_warnings)
