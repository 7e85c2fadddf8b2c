# Fuzz targets, one per reader (fuzz_target.hpp). In the test build each target is linked
# with replay_main.cpp and runs in ctest (label `fuzz`: its seeds and 2000 seeded mutations,
# seconds). With -DGRANCAL_FUZZ=ON and clang (scripts/fuzz.sh) each is a libFuzzer
# binary, fuzz_<name>, built with AddressSanitizer and UndefinedBehaviorSanitizer.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" short ${name})
  if(GRANCAL_FUZZ)
    add_executable(${name} ${src} libfuzzer_main.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(target ${name})
  else()
    add_executable(grancal_fuzz_${short} ${src} replay_main.cpp)
    # the database target opens SQLite for each input (~50 ms): fewer mutations
    set(mutations 2000)
    if(short STREQUAL "store_rows")
      set(mutations 100)
    endif()
    add_test(NAME fuzz.${short} COMMAND grancal_fuzz_${short} --mutations ${mutations})
    set_tests_properties(fuzz.${short} PROPERTIES LABELS fuzz TIMEOUT 120)
    set(target grancal_fuzz_${short})
  endif()
  target_link_libraries(${target} PRIVATE grancal::grancal)
  target_compile_definitions(${target} PRIVATE GRANCAL_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
