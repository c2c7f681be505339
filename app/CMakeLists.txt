# The application: the command line (cli/), the jobs both the command line and the studio run
# (jobs/, also the Python module's), the sweep runner (sweep/) and the studio (studio/: its HTTP server and page), above the
# strategies, which it makes by name. The `lightplan` executable (app/main.cpp) is the only thing
# above it.
set(_app_sources "")
foreach(_m IN ITEMS cli jobs sweep studio)
  file(GLOB _m_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_m}/*.cpp)
  list(APPEND _app_sources ${_m_sources})
endforeach()

# The studio's page (app/studio/web/) is compiled in, so the binary serves it offline.
file(GLOB _web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studio/web/*)
list(SORT _web_files)
set(_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/studio_assets.cpp)
add_custom_command(
  OUTPUT ${_assets_cpp}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${_web_files}" -DOUTPUT=${_assets_cpp} -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${_web_files} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the studio's page"
  VERBATIM)

add_library(lightplan_app STATIC ${_app_sources} ${_assets_cpp})
target_link_libraries(lightplan_app PUBLIC lightplan_strategies lightplan_framework PkgConfig::HTTPLIB)
