# Which label each GoogleTest test carries, for `ctest -L LABEL` (CONTRIBUTING.md, "Tests"):
#   unit    in process, quick: the default for a suite named nowhere below
#   cli     runs the lightplan binary (or ffmpeg, Blender, lightplan-import) as a child process
#   studio  the studio's API and server in process (the browser tests are studio;slow)
#   scale   a size, time or memory bound at full scale (LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS),
#           or a pace in real time that a loaded machine can miss
# A suite that starts the binary (test::run_cli, spawn_cli, run_program) belongs in cli; a new
# scale test goes in by its full name. Each test gets exactly one of these, and a CTest test is a
# whole suite but for the scale tests and LIGHTPLAN_OWN_PROCESS_TESTS (tests/gtest_suites.cmake).
set(LIGHTPLAN_CLI_SUITES
    AnimBlur AnimCli AnimFidelity AssimpIsolate AssimpPaths Cli CliHabits CliRender CliScore Colour ColourCli
    ColourFiles ColourVideo ExportBlender ExportBlenderPoints ExportCli ExportGltf ExportMemory FaultKill
    FaultOutput FoliageExample GlobalHeaps HostileAnimate HostileEscapes HostileFfmpeg HostileJsonCli
    HostileLimits HostileMessages HostileNumbers HostileOutputs HostileRunFile HostileSweep InMotionCli InputFifo
    JsonDocument LayersCli MaskGuide MotionStopRefusals OptimizeCli OptionsCommand PatternIds Replay ReplayLimits RunFileLinks
    RunFileReaders RunFileSchemas RunPattern SignalCleanup SmallMessages StrategyCli Svg Sweep)
set(LIGHTPLAN_STUDIO_FILTER "Studio*")
set(LIGHTPLAN_SCALE_TESTS
    Blur.LargeFrameStaysWithinTolerance
    ExportMemory.TwentyThousandInstancesTimesAThousandFramesStayUnderOneGigabyte
    FaultKill.SigkillAtTwentyMomentsLeavesReadableFilesWithEveryFlushedRow
    FoliageExample.LayeredSceneOptimizesAndAnimatesBothLayers
    HostileAnimate.SigtermDuringTheSetUpOfAHundredThousandInstancesEndsItAtOnce
    HostileFuzzyCMeans.FittingOnASampleCostsAtMostAFewPercent
    HostileFuzzyCMeans.SameSeedSameBitsAtOneAndTwoThreads
    RunFileCap.AtOneHundredThousandIterationsASecondEveryIterationIsRecordedWithinTheCap)
# Tests that read their own process's resident size, so run each in a process of its own, under
# its suite's label (every other test shares its suite's process: tests/gtest_suites.cmake).
set(LIGHTPLAN_OWN_PROCESS_TESTS StudioMemory.ConcurrentUploadsStayWithinTheBudget)

# One CTest test per suite (tests/gtest_suites.cmake says why), labelled as above, each scale
# test alone; listed after every build of the binary, as gtest_discover_tests does.
function(lightplan_discover_labelled_tests target)
  set(_dir "${CMAKE_CURRENT_BINARY_DIR}")
  set(_tests_file "${_dir}/${target}_suites.cmake")
  set(_include_file "${_dir}/${target}_suites_include.cmake")
  list(JOIN LIGHTPLAN_CLI_SUITES "," _cli)
  list(JOIN LIGHTPLAN_SCALE_TESTS "," _scale)
  list(JOIN LIGHTPLAN_OWN_PROCESS_TESTS "," _own)
  string(REPLACE "*" "" _studio "${LIGHTPLAN_STUDIO_FILTER}")
  add_custom_command(
    TARGET ${target} POST_BUILD BYPRODUCTS "${_tests_file}"
    COMMAND "${CMAKE_COMMAND}" "-DTEST_EXECUTABLE=$<TARGET_FILE:${target}>" "-DTEST_WORKING_DIR=${_dir}"
            "-DCTEST_FILE=${_tests_file}" "-DCLI_SUITES=${_cli}" "-DSTUDIO_PREFIX=${_studio}" "-DSCALE_TESTS=${_scale}"
            "-DOWN_TESTS=${_own}"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/gtest_suites.cmake"
    VERBATIM)
  file(WRITE "${_include_file}"
       "if(EXISTS [==[${_tests_file}]==])\n  include([==[${_tests_file}]==])\n"
       "else()\n  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${_include_file}")
endfunction()
