# The strategies: one folder each, above the framework; registry.cpp is the one explicit list of
# them. Nothing here includes app/.
file(GLOB_RECURSE _strategy_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lightplan_strategies STATIC ${_strategy_sources})
target_link_libraries(lightplan_strategies PUBLIC lightplan_framework)
