find_package(benchmark REQUIRED)
# One Google Benchmark program per benchmarks/bench_*.cpp.
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_src IN LISTS _bench_sources)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/workloads.cpp)
  target_link_libraries(${_name} PRIVATE lightplan_strategies lightplan_framework benchmark::benchmark benchmark::benchmark_main)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
