# Which label each GoogleTest test carries, for `ctest -L LABEL` (CONTRIBUTING.md, "Tests"):
#   unit    in process, quick: the default for a suite named nowhere below
#   cli     runs the lightplan binary (or ffmpeg, Blender, lightplan-import) as a child process
#   studio  the studio's API and server in process (the browser tests are studio;slow)
#   scale   a size, time or memory bound at full scale (LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS),
#           or a pace in real time that a loaded machine can miss
# A suite that starts the binary (test::run_cli, spawn_cli, run_program) belongs in cli; a new
# scale test goes in by its full name. Each test gets exactly one of these: the unit filter is
# what the others leave.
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

# One discovery per label over the one binary, each with its gtest filter.
function(lightplan_discover_labelled_tests target)
  list(TRANSFORM LIGHTPLAN_CLI_SUITES APPEND ".*" OUTPUT_VARIABLE _cli)
  string(JOIN ":" _cli ${_cli})
  string(JOIN ":" _scale ${LIGHTPLAN_SCALE_TESTS})
  set(_common DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${target} ${_common} TEST_FILTER "${_cli}-${_scale}" PROPERTIES TIMEOUT 300 LABELS cli)
  gtest_discover_tests(${target} ${_common} TEST_FILTER "${LIGHTPLAN_STUDIO_FILTER}-${_scale}"
                       PROPERTIES TIMEOUT 300 LABELS studio)
  gtest_discover_tests(${target} ${_common} TEST_FILTER "${_scale}" PROPERTIES TIMEOUT 300 LABELS scale)
  gtest_discover_tests(${target} ${_common} TEST_FILTER "-${_cli}:${LIGHTPLAN_STUDIO_FILTER}:${_scale}"
                       PROPERTIES TIMEOUT 300 LABELS unit)
endfunction()
