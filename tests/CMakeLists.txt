find_package(GTest REQUIRED)
include(GoogleTest)

# Test tiers, as ctest labels (every test has exactly one):
#   unit     the stages on meshes built in code, the built-in objects and the smallest shared
#            models; quick (`make check`: ctest -L unit)
#   corpus   end-to-end: every shared model and built-in object run once by the fixture
#            corpus_run (one `ropenet batch` into build/test-corpus/), and the tests of
#            tests/corpus/ that read what it wrote; plus the in-process tests too slow for
#            unit (below: runs with options of their own, stages on the large objects)
#   browser  the report page in headless Chromium
# `make test` runs them all.

# One test program per stage folder, mirroring src/, labelled unit. CORPUS: a gtest filter of
# the folder's tests that are too slow for the unit tier (whole runs of a large object with
# options of their own); they are labelled corpus. READS_CORPUS: every test reads the corpus
# fixture's folders (labelled corpus, requiring the fixture).
function(ropenet_test_folder name)
  cmake_parse_arguments(ARG "READS_CORPUS" "CORPUS" "" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(test_${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(test_${name} PRIVATE ropenet_lib GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${name} PRIVATE
    ROPENET_MESH_DIR="${ROPENET_MESH_DIR}"
    ROPENET_BINARY="$<TARGET_FILE:ropenet>"
    ROPENET_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp"
    ROPENET_CORPUS_DIR="${CMAKE_BINARY_DIR}/test-corpus")
  add_dependencies(test_${name} ropenet)
  if(ARG_READS_CORPUS)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 300 LABELS corpus FIXTURES_REQUIRED corpus)
  elseif(ARG_CORPUS)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${ARG_CORPUS}"
                         PROPERTIES TIMEOUT 600 LABELS unit)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${ARG_CORPUS}"
                         PROPERTIES TIMEOUT 600 LABELS corpus)
  else()
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS unit)
  endif()
endfunction()

# The tests too slow for the unit tier: whole runs, or stages on the large built-in objects
# (the mug, the table and the watering can are 90k–110k faces in), measured at 10 s or more on
# the shared, loaded 2-core machine (docs/benchmarks.md, "Test tiers"); the bad-input suite stays
# in unit whatever its wrapping costs. Names as gtest filters.
set(_slow_intake "Intake.HeightUnitsAndMassOptions:Intake.RemeshHitsTheTargetFaceCount:Intake.UnitFrameHasLargestSideOneAndRoundTrips:Intake.LargeEnvelopeClosesTheMugHandle:Intake.VolumeAndCentroidMatchAnalyticShapes")
set(_slow_loops "SdfSegmentation.EmbreeAndCgalRaysGiveTheSameValues:KeyLoops.PrimitivesGetCrossingFallbackLoops:KeyLoops.TableHasALoopAtEachLeg:KeyLoops.MugHasALoopAroundTheHandle:KeyLoops.SameInputSameLoopsWhateverTheThreads:Shapes/EveryShape.*/5:Shapes/EveryShape.*/6")
set(_slow_field "CrossField.IndicesSumToTheEulerCharacteristic:CrossField.FarSmootherThanARandomField")
set(_slow_trace "AssistantCurves.SameCurvesWhateverTheThreadCount:AssistantCurves.EveryKeptCurveEndsOnAKeyLoop")
set(_slow_network "Select.EveryConstraintHoldsOnTheSolution:Select.SameInputSameGraph:Select.NoTwoRopesOfAFaceFallOntoOneAnother:Select.EveryCrossingOfTwoRopesIsAKnot")
set(_slow_tighten "Tighten.EdgesBetweenFixedKnotsAreNoLongerThanTheExactGeodesic:Tighten.NeverPenetratesAndNeverLengthens:Tighten.ALoopRoundANeckMovesToItsNarrowestSection")
set(_slow_hoist "HoistPlan.AHeavyObjectOnAThinRopeIsReportedWithExitFive:HoistPlan.ARoundObjectsWrittenNetHasAPlanThatHoldsWithItsKnotsBalanced:HoistPlan.EveryCandidatePairMeetsTheRiggingRules:FormFinding.WhereTheFirstSlidesFailTheNextAreSlidWithinTheBudget:FormFinding.FindingTheLoadedShapeHoldsPairsTheUnmovedNetCannot:FormFinding.TheBestPairsAreJudgedOnTheirLoadedShape:FormFinding.ABoxHoldsOnceItsNetSlides")
set(_slow_pipeline "Pipeline.AReinforcementRoundThatIsNotKeptLeavesNoFactsBehind:Pipeline.ANetThatDoesNotSettleIsChosenAgainWithoutTheCurvesThroughItsKnots:Pipeline.AnOverloadedNetIsReinforcedUntilItsPlanIsSafe:Pipeline.AFullRunEndsWithTheRopesCircuitAndGuide")
foreach(folder core intake loops field trace network tighten hoist repair assembly report cli batch pipeline)
  if(DEFINED _slow_${folder})
    ropenet_test_folder(${folder} CORPUS "${_slow_${folder}}")
  else()
    ropenet_test_folder(${folder})
  endif()
endforeach()

# The corpus: the fixture runs every model once (all cores: ctest -j runs nothing beside it);
# the tests that read its folders require it, so `ctest -j` orders them after it and
# `ctest -R <a corpus test>` runs it first.
add_executable(corpus_run ${CMAKE_CURRENT_SOURCE_DIR}/corpus/fixture/run_corpus.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/corpus.cpp)
target_include_directories(corpus_run PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(corpus_run PRIVATE ropenet_lib)
target_compile_definitions(corpus_run PRIVATE
  ROPENET_MESH_DIR="${ROPENET_MESH_DIR}"
  ROPENET_BINARY="$<TARGET_FILE:ropenet>"
  ROPENET_CORPUS_DIR="${CMAKE_BINARY_DIR}/test-corpus")
add_dependencies(corpus_run ropenet)
cmake_host_system_information(RESULT _cores QUERY NUMBER_OF_LOGICAL_CORES)
add_test(NAME corpus_run COMMAND corpus_run)
set_tests_properties(corpus_run PROPERTIES FIXTURES_SETUP corpus LABELS corpus TIMEOUT 2400
                                           PROCESSORS ${_cores})
ropenet_test_folder(corpus READS_CORPUS)

# The report page in a real browser: Debian's Chromium, headless, driven by playwright-core from
# viewer/node_modules (installed by the build). It runs the demo itself and leaves screenshots
# in build/test-artifacts/.
add_test(NAME report_page_browser
  COMMAND "${ROPENET_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/report/report_page_test.mjs"
          --ropenet "$<TARGET_FILE:ropenet>" --artifacts "${CMAKE_BINARY_DIR}/test-artifacts")
set_tests_properties(report_page_browser PROPERTIES TIMEOUT 120 LABELS browser)
