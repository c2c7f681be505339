# Compile-time switches for whole-tree builds from nothing (CI, scripts/test.sh). Both are off by
# default: a developer's tree lives on ccache (base_dir=/work), and a unity batch (which names
# each source by its absolute path) or a precompiled header would cost those cache hits, while a
# one-line change would recompile a whole batch. Neither changes a compiler flag or the code that
# is generated from a source, so the release tree's results stay bit-identical.
# benchmarks/RESULTS.md ("CI time") has the measurements behind the defaults in scripts/build.sh.
option(LIGHTPLAN_UNITY_BUILD "Compile the libraries as unity batches (CMAKE_UNITY_BUILD)" OFF)
set(LIGHTPLAN_UNITY_BATCH_SIZE 8 CACHE STRING "Sources per unity batch")
option(LIGHTPLAN_PCH "Precompile the heavy third-party headers (target_precompile_headers)" OFF)
# The libraries' precompiled header: what most of their sources include, directly or through a
# framework header. A header few sources use costs more to load in every other source than it
# saves in those few.
set(LIGHTPLAN_PCH_HEADERS "<nlohmann/json.hpp>;<Eigen/Core>;<Eigen/Geometry>"
    CACHE STRING "Headers precompiled for the libraries (with LIGHTPLAN_PCH)")
set(LIGHTPLAN_TEST_PCH_HEADERS "<gtest/gtest.h>;<gmock/gmock.h>;<nlohmann/json.hpp>;<Eigen/Core>"
    CACHE STRING "Headers precompiled for the test binary (with LIGHTPLAN_PCH)")

# A unity batch puts several sources of one library into one translation unit, so two helpers in
# anonymous namespaces of the same name and signature collide: rename one (see blur_kernel.cpp's
# wxh_text). The code compiles with and without these switches; CI builds with them.
function(lightplan_speed_up_library target)
  if(LIGHTPLAN_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${LIGHTPLAN_UNITY_BATCH_SIZE})
  endif()
  if(LIGHTPLAN_PCH)
    # One precompiled header for every library: they are compiled with the same flags.
    get_property(_owner GLOBAL PROPERTY LIGHTPLAN_PCH_OWNER)
    if(_owner)
      target_precompile_headers(${target} REUSE_FROM ${_owner})
    else()
      target_precompile_headers(${target} PRIVATE ${LIGHTPLAN_PCH_HEADERS})
      set_property(GLOBAL PROPERTY LIGHTPLAN_PCH_OWNER ${target})
    endif()
  endif()
endfunction()

function(lightplan_speed_up_tests target)
  if(LIGHTPLAN_PCH)
    target_precompile_headers(${target} PRIVATE ${LIGHTPLAN_TEST_PCH_HEADERS})
  endif()
endfunction()
