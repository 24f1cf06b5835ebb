find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per stage folder, mirroring src/.
function(ropenet_test_folder name)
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
    ROPENET_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp")
  add_dependencies(test_${name} ropenet)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(folder core intake loops field trace network tighten hoist repair assembly report cli batch pipeline)
  ropenet_test_folder(${folder})
endforeach()

# The report page in a real browser: Debian's Chromium, headless, driven by playwright-core from
# viewer/node_modules (installed by the build). It runs the demo itself and leaves screenshots
# in build/test-artifacts/.
add_test(NAME report_page_browser
  COMMAND "${ROPENET_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/report/report_page_test.mjs"
          --ropenet "$<TARGET_FILE:ropenet>" --artifacts "${CMAKE_BINARY_DIR}/test-artifacts")
set_tests_properties(report_page_browser PROPERTIES TIMEOUT 120 LABELS browser)
