# Every tests/test_*.c is a cmocka executable linked to the static libjawsim
# (tests reach private symbols too) and registered with ctest.
# JAW_SOURCE_DIR and JAW_SHARED_DIR are passed in.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
file(GLOB JAW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
get_filename_component(JAW_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
foreach(src ${JAW_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${JAW_WARN})
  target_compile_definitions(${name} PRIVATE
    JAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    JAW_SHARED_DIR="${JAW_SHARED_DIR}"
    JAW_CLI_PATH="$<TARGET_FILE:jawsim_cli>"
    JAW_EXPORT_PHANTOM_PATH="$<TARGET_FILE:export_phantom>"
    JAW_CLI_HAS_MPI=$<BOOL:${JAW_HAVE_MPI}>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE ${JAW_STATIC_LIB} PkgConfig::CMOCKA)
  # The sanitizer build runs the same tests; a few repeat, 3-4x slower there, what the
  # Release build checks of the same code (see JAW_TEST_SANITIZED in the tests).
  if(JAW_SANITIZE)
    target_compile_definitions(${name} PRIVATE JAW_TEST_SANITIZED=1)
  endif()
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # test_sim_* and test_validation (the published outcomes, README "Validation against
  # published outcomes") run whole simulations (label "sim"); the rest are unit tests
  # (label "unit"), which the sanitizer build also runs.
  if(name MATCHES "^test_sim_" OR name STREQUAL "test_validation")
    set_tests_properties(${name} PROPERTIES TIMEOUT 900 LABELS sim)
  else()
    set_tests_properties(${name} PROPERTIES TIMEOUT 900 LABELS unit)
  endif()
endforeach()

# Includes in src/ and include/jawsim/ point only down the layers; the order
# lives in scripts/check_layers.py.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME check_layers
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(check_layers PROPERTIES TIMEOUT 60 LABELS unit)

# The pose query without the physics engine: a program linked against the objects of the
# layers below physics alone (no Bullet, no FCL), which would not link if it needed either.
add_executable(test_query_no_physics standalone/query_no_physics.c
  $<TARGET_OBJECTS:jaw_geometry_objects>)
target_compile_options(test_query_no_physics PRIVATE ${JAW_WARN})
target_compile_definitions(test_query_no_physics PRIVATE JAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_query_no_physics PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(test_query_no_physics PRIVATE PkgConfig::ASSIMP PkgConfig::YAML
  PkgConfig::CJSON PkgConfig::CMOCKA m)
add_test(NAME test_query_no_physics COMMAND test_query_no_physics)
set_tests_properties(test_query_no_physics PROPERTIES TIMEOUT 300 LABELS unit)

# Install test (label "install", tests/install/run.sh): installs this tree
# into temporary prefixes, both library kinds, and builds and runs a user
# program against each with pkg-config and with find_package(jawsim); checks
# the shared library's exported symbols. Sanitizer builds pass their flags on
# to the user programs.
if(JAW_INSTALL AND TARGET ${JAW_OTHER_LIB})
  set(JAW_USER_FLAGS "")
  if(JAW_SANITIZE)
    set(JAW_USER_FLAGS "-fsanitize=address,undefined")
  endif()
  add_test(NAME install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh
    ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${JAW_KIND} ${JAW_OTHER_KIND}
    ${CMAKE_INSTALL_LIBDIR} ${CMAKE_C_COMPILER} ${CMAKE_COMMAND} ${PKG_CONFIG_EXECUTABLE}
    "${JAW_USER_FLAGS}")
  set_tests_properties(install PROPERTIES TIMEOUT 600 LABELS install SKIP_RETURN_CODE 77)
endif()

# The fuzz targets' entry points over their seeds and regression inputs (tests/fuzz/),
# without libFuzzer: every input that once crashed, hung or leaked a loader is replayed in
# this build too (scripts/fuzz.sh fuzzes with clang).
set(JAW_FUZZ_SRC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(replay_model_dirs ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/tests/install
  ${JAW_FUZZ_SRC}/seeds/model)
set(replay_csv_dirs ${JAW_FUZZ_SRC}/seeds/csv)
set(replay_mesh_dirs ${PROJECT_SOURCE_DIR}/meshes ${JAW_FUZZ_SRC}/seeds/mesh)
foreach(target model csv mesh)
  set(name test_fuzz_replay_${target})
  add_executable(${name} ${JAW_FUZZ_SRC}/fuzz_${target}.c ${JAW_FUZZ_SRC}/replay.c)
  target_compile_options(${name} PRIVATE ${JAW_WARN})
  target_compile_definitions(${name} PRIVATE JAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE ${JAW_STATIC_LIB})
  set(dirs ${replay_${target}_dirs})
  if(EXISTS ${JAW_FUZZ_SRC}/regressions/${target})
    list(APPEND dirs ${JAW_FUZZ_SRC}/regressions/${target})
  endif()
  add_test(NAME ${name} COMMAND ${name} ${dirs})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS unit)
endforeach()
