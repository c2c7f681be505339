find_package(benchmark REQUIRED)
# One Google Benchmark program per benchmarks/bench_*.cpp.
# The shared workloads are compiled once, not once per program.
add_library(lightplan_bench_workloads STATIC workloads.cpp)
target_link_libraries(lightplan_bench_workloads PUBLIC lightplan_strategies lightplan_framework)
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_src IN LISTS _bench_sources)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE lightplan_bench_workloads benchmark::benchmark benchmark::benchmark_main)
endforeach()
# W1 as files, for the Python module's benchmark (benchmarks/bench_python.py).
add_executable(lightplan_w1_export w1_export.cpp)
target_link_libraries(lightplan_w1_export PRIVATE lightplan_bench_workloads)
# For callgrind: W1's moves scored a fixed number of times (benchmarks/RESULTS.md, issue 27).
add_executable(lightplan_w1_move_instructions w1_move_instructions.cpp)
target_link_libraries(lightplan_w1_move_instructions PRIVATE lightplan_bench_workloads)
# bench_studio runs the studio itself (app/studio), with the bundled guide.
target_link_libraries(bench_studio PRIVATE lightplan_app)
target_include_directories(bench_studio PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_studio PRIVATE LIGHTPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# bench_shapes loads FBX and OBJ through lightplan-import, found one folder up.
add_dependencies(bench_shapes lightplan_import)
