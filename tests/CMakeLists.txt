# One test executable per library module: tests/unit/<module>/*_test.cpp mirrors
# src/grancal/<module>/; tests/verification/ holds closed-form physics checks.
find_package(GTest REQUIRED)
include(GoogleTest)

get_property(modules GLOBAL PROPERTY GRANCAL_MODULES)
foreach(m IN LISTS modules)
  file(GLOB_RECURSE tsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${m}/*_test.cpp)
  if(tsrcs)
    add_executable(grancal_${m}_tests ${tsrcs})
    target_link_libraries(grancal_${m}_tests PRIVATE grancal_${m} GTest::gtest_main)
    target_include_directories(grancal_${m}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    gtest_discover_tests(grancal_${m}_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

file(GLOB_RECURSE vsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*_test.cpp)
if(vsrcs)
  add_executable(grancal_verification_tests ${vsrcs})
  # the engine only: verification is about the physics
  target_link_libraries(grancal_verification_tests PRIVATE grancal_sim grancal_probe GTest::gtest_main)
  target_include_directories(grancal_verification_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(grancal_verification_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)
endif()

file(GLOB_RECURSE rsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*_test.cpp)
if(rsrcs)
  add_executable(grancal_regression_tests ${rsrcs})
  target_link_libraries(grancal_regression_tests PRIVATE grancal::grancal GTest::gtest_main)
  target_include_directories(grancal_regression_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(grancal_regression_tests PROPERTIES LABELS regression DISCOVERY_TIMEOUT 60)
endif()

# CLI tests: shell scripts in tests/cli/*.sh get the built binary as $1.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t IN LISTS cli_tests)
  get_filename_component(tname ${t} NAME_WE)
  add_test(NAME cli.${tname} COMMAND bash ${t} $<TARGET_FILE:grancal_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${tname} PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()

# Fuzz targets: replayed in ctest here; libFuzzer binaries with -DGRANCAL_FUZZ=ON (scripts/fuzz.sh).
add_subdirectory(fuzz)
# Browser test of the report pages: headless Chromium (Debian) driven by playwright-core
# (npm, scripts/assets.sh); screenshots of each page land in build-test/tests/browser/.
add_test(NAME browser.report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/report.sh $<TARGET_FILE:grancal_cli>
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser)
set_tests_properties(browser.report PROPERTIES LABELS browser TIMEOUT 300)
