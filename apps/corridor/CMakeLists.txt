add_executable(corridor
  main.cc check_command.cc plan_command.cc bench_command.cc simulate_command.cc
  movingai_command.cc report_text.cc export_command.cc flags.cc
  view_command.cc progress_display.cc replan_command.cc)
target_compile_options(corridor PRIVATE ${CORRIDOR_WARNINGS})
target_link_libraries(corridor PRIVATE corridor::pipeline corridor::io corridor::report corridor::baseline
  corridor::mission corridor::view CLI11::CLI11)
install(TARGETS corridor RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
