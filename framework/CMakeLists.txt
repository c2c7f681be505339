# The framework: every module below the strategies (no file here includes strategies/ or app/,
# which tests/check_layers.cmake checks). Sources are listed per module folder so that a new file
# in a module is picked up without touching this list (CONFIGURE_DEPENDS re-globs on build).
set(LIGHTPLAN_MODULES core image shape pattern render objective optimize track animate post export)
set(_sources "")
foreach(_m IN LISTS LIGHTPLAN_MODULES)
  file(GLOB _m_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_m}/*.cpp)
  list(APPEND _sources ${_m_sources})
endforeach()

execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse HEAD
                OUTPUT_VARIABLE LIGHTPLAN_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LIGHTPLAN_GIT_COMMIT)
  set(LIGHTPLAN_GIT_COMMIT "unknown")
endif()
# Whether tracked files differed from the commit when CMake last configured (1), or unknown (-1).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} status --porcelain --untracked-files=no
                OUTPUT_VARIABLE _git_status RESULT_VARIABLE _git_status_rc ERROR_QUIET)
if(NOT _git_status_rc EQUAL 0)
  set(LIGHTPLAN_GIT_DIRTY -1)
elseif(_git_status STREQUAL "")
  set(LIGHTPLAN_GIT_DIRTY 0)
else()
  set(LIGHTPLAN_GIT_DIRTY 1)
endif()
configure_file(core/build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/lightplan/build_info.h @ONLY)

add_library(lightplan_framework STATIC ${_sources})
target_include_directories(lightplan_framework PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(lightplan_framework PUBLIC
  Eigen3::Eigen TBB::tbb OpenImageIO::OpenImageIO TinyGLTF::TinyGLTF assimp::assimp Ceres::ceres
  nlohmann_json::nlohmann_json hdf5::hdf5_cpp hdf5::hdf5 PkgConfig::FFTW3 PkgConfig::FFTW3F Threads::Threads)
