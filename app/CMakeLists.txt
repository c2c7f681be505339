# The application: the command line (cli/), the jobs it shares with the studio (jobs/) and the
# sweep runner (sweep/), above the strategies,
# which it makes by name. The `lightplan` executable (app/main.cpp) is the only thing above it.
set(_app_sources "")
foreach(_m IN ITEMS cli jobs sweep)
  file(GLOB _m_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_m}/*.cpp)
  list(APPEND _app_sources ${_m_sources})
endforeach()
add_library(lightplan_app STATIC ${_app_sources})
target_link_libraries(lightplan_app PUBLIC lightplan_strategies lightplan_framework)
