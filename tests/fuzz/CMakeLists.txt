# libFuzzer targets of the loaders, built in a clang build configured with
# -DJAW_FUZZ=ON (scripts/fuzz.sh). Each links the objects of the layers below
# physics (the loaders need nothing above) and is registered with ctest
# (label "fuzz") as a bounded run from the seeds: the project's examples and
# meshes, tests/fuzz/seeds/ and the regression inputs tests/fuzz/regressions/.
# JAW_FUZZ_SECONDS (default 30) is each target's run time.
set(JAW_FUZZ_SECONDS 30 CACHE STRING "Seconds of each bounded fuzz run under ctest")
set(JAW_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(seeds_model ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/tests/install
  ${JAW_FUZZ_DIR}/seeds/model ${JAW_FUZZ_DIR}/regressions/model)
set(seeds_csv ${JAW_FUZZ_DIR}/seeds/csv ${JAW_FUZZ_DIR}/regressions/csv)
set(seeds_mesh ${PROJECT_SOURCE_DIR}/meshes ${JAW_FUZZ_DIR}/seeds/mesh
  ${JAW_FUZZ_DIR}/regressions/mesh)
foreach(target model csv mesh)
  set(name fuzz_${target})
  add_executable(${name} ${name}.c $<TARGET_OBJECTS:jaw_geometry_objects>)
  target_compile_options(${name} PRIVATE ${JAW_WARN})
  target_compile_definitions(${name} PRIVATE JAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE PkgConfig::ASSIMP PkgConfig::YAML PkgConfig::CJSON m)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # The corpus a run grows is the build's; the seed folders are only read.
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  file(MAKE_DIRECTORY ${corpus})
  set(existing "")
  foreach(dir ${seeds_${target}})
    if(EXISTS ${dir})
      list(APPEND existing ${dir})
    endif()
  endforeach()
  add_test(NAME ${name} COMMAND ${name} -max_total_time=${JAW_FUZZ_SECONDS} -timeout=10
    -rss_limit_mb=2048 -max_len=300000 -print_final_stats=1 ${corpus} ${existing})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
endforeach()
