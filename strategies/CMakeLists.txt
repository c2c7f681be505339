# Each strategy lives in its own folder; registry.cpp is the one explicit list of them.
file(GLOB_RECURSE _strategy_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(_strategy_sources)
  add_library(lightplan_strategies STATIC ${_strategy_sources})
  target_link_libraries(lightplan_strategies PUBLIC lightplan_framework)
else()
  add_library(lightplan_strategies INTERFACE)
  target_link_libraries(lightplan_strategies INTERFACE lightplan_framework)
endif()

# The CLI (in lightplan_framework) makes strategies by name, and strategies build on the
# framework: a cycle between two static libraries, which CMake resolves by repeating them on the
# link line of whatever links either.
if(_strategy_sources)
  target_link_libraries(lightplan_framework PUBLIC lightplan_strategies)
endif()
