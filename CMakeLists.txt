cmake_minimum_required(VERSION 3.18)
project(jawsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

include(GNUInstallDirs)

option(JAW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(JAW_WERROR "Treat warnings as errors" ON)
# libjawsim is static unless JAW_SHARED or the standard BUILD_SHARED_LIBS is on.
option(JAW_SHARED "Build libjawsim as a shared library" OFF)
# Tests, benchmarks and install rules are on in a build of jawsim itself and
# off when another project includes it with add_subdirectory (no cmocka needed).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(JAW_TOP_LEVEL ON)
else()
  set(JAW_TOP_LEVEL OFF)
endif()
option(JAW_BUILD_TESTS "Build the test suite (needs cmocka)" ${JAW_TOP_LEVEL})
option(JAW_BUILD_BENCH "Build the benchmarks" ${JAW_TOP_LEVEL})
option(JAW_INSTALL "Generate the install rules" ${JAW_TOP_LEVEL})

# Messages are truncated to their buffers on purpose: -Wformat-truncation is noise here.
set(JAW_WARN -Wall -Wextra)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  list(APPEND JAW_WARN -Wno-format-truncation)
endif()
if(JAW_WERROR)
  list(APPEND JAW_WARN -Werror)
endif()
# No -march=native anywhere: Debian's FCL/Eigen and bit-reproducible results
# depend on the default ISA. No FP contraction, so results do not depend on FMA.
add_compile_options(-ffp-contract=off)
# POSIX 2008 (clock_gettime, mkdtemp, ...) on top of strict C11.
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(JAW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets of the loaders (tests/fuzz): a build of its own, with clang,
# in which every object carries the fuzzer's coverage and ASan/UBSan. Without
# clang's fuzzer runtime the targets are skipped with a message.
option(JAW_FUZZ "Build the libFuzzer targets (needs clang and its fuzzer runtime)" OFF)
set(JAW_FUZZ_OK OFF)
if(JAW_FUZZ)
  include(CheckCSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
  check_c_source_compiles("#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }"
    JAW_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT JAW_HAVE_LIBFUZZER)
    message(STATUS "jawsim: fuzz targets skipped: ${CMAKE_C_COMPILER} has no libFuzzer "
      "runtime (configure with CC=clang CXX=clang++ and clang's libclang-rt-dev)")
  else()
    set(JAW_FUZZ_OK ON)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(FCL REQUIRED fcl)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
# meshoptimizer (Debian's libmeshoptimizer-dev) simplifies meshes for display (glTF, viewer).
find_package(meshoptimizer REQUIRED CONFIG)
# three.js (Debian's libjs-three), inlined into the viewer page (jawsim view).
find_file(JAW_THREE_JS three.min.js PATHS /usr/share/javascript/three/build NO_DEFAULT_PATH)
find_file(JAW_THREE_ORBIT OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls
  NO_DEFAULT_PATH)
if(NOT JAW_THREE_JS OR NOT JAW_THREE_ORBIT)
  message(FATAL_ERROR "jawsim: three.js not found (apt-get install libjs-three)")
endif()

# FCL's pkg-config carries -std=c++11 and Eigen's include dirs. The FCL
# adapter is C++17 (FCL wants C++11 or later), so only FCL's include dirs and
# libraries are kept, and they reach the adapter alone (and bench_contact).
add_library(jaw_fcl INTERFACE)
target_include_directories(jaw_fcl INTERFACE ${FCL_INCLUDE_DIRS})
target_link_libraries(jaw_fcl INTERFACE ${FCL_LINK_LIBRARIES})

# The library is every layer folder of src/ except the command (src/cli);
# scripts/check_layers.py holds the folders and their order, so a folder
# added there needs no change here (unless it sits below physics: the geometry
# objects below name those), and an empty one (src/control) is fine.
file(GLOB JAW_C_SOURCES CONFIGURE_DEPENDS src/*/*.c)
list(FILTER JAW_C_SOURCES EXCLUDE REGEX "/src/cli/[^/]*$")
# The layers below the physics engine (core, forces, mesh, model, collide: everything the
# pose query needs) are objects of their own, built without Bullet or FCL; the test suite
# links a program against them alone.
set(JAW_GEOMETRY_SOURCES ${JAW_C_SOURCES})
list(FILTER JAW_GEOMETRY_SOURCES INCLUDE REGEX "/src/(core|forces|mesh|model|collide)/[^/]*$")
list(REMOVE_ITEM JAW_C_SOURCES ${JAW_GEOMETRY_SOURCES})
file(GLOB JAW_PHYSICS_CXX CONFIGURE_DEPENDS src/physics/*.cpp)
file(GLOB JAW_MESH_CXX CONFIGURE_DEPENDS src/mesh/*.cpp)
file(GLOB JAW_COLLIDE_CXX CONFIGURE_DEPENDS src/collide/*.cpp)

# The library's translation units are compiled once, position independent and
# with hidden symbols (include/jawsim/export.h marks the public API); the
# static and the shared library are both linked from these objects.
# -fno-semantic-interposition lets public functions be inlined inside the
# library as in a non-PIC build.
# The batched fibre loop is written for the vectoriser, at every build type: its sqrt never
# needs errno, and its selects may evaluate both sides (no trap is ever enabled). Lanes do the
# scalar operations, so the results are the same bits vectorised or not.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/forces/fibre_batch.c PROPERTIES COMPILE_OPTIONS
    "-fno-math-errno;-fno-trapping-math;-ftree-vectorize;-fvect-cost-model=dynamic")
else()
  set_source_files_properties(src/forces/fibre_batch.c PROPERTIES COMPILE_OPTIONS
    "-fno-math-errno;-fno-trapping-math")
endif()
add_library(jaw_geometry_objects OBJECT ${JAW_GEOMETRY_SOURCES} ${JAW_MESH_CXX})
target_link_libraries(jaw_geometry_objects PRIVATE PkgConfig::ASSIMP PkgConfig::YAML PkgConfig::CJSON)
# The viewer page's template and the 3D library it inlines, embedded as byte arrays
# (src/output/assets.h) by a build tool of our own.
add_executable(jaw_embed cmake/embed.c)
set(JAW_ASSETS
  jaw_asset_view_html ${PROJECT_SOURCE_DIR}/src/output/view/view.html
  jaw_asset_view_js ${PROJECT_SOURCE_DIR}/src/output/view/view.js
  jaw_asset_view_css ${PROJECT_SOURCE_DIR}/src/output/view/view.css
  jaw_asset_three_js ${JAW_THREE_JS}
  jaw_asset_orbit_js ${JAW_THREE_ORBIT})
set(JAW_ASSET_FILES ${JAW_ASSETS})
list(FILTER JAW_ASSET_FILES INCLUDE REGEX "/")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/jaw_assets.c
  COMMAND jaw_embed ${CMAKE_CURRENT_BINARY_DIR}/jaw_assets.c ${JAW_ASSETS}
  DEPENDS jaw_embed ${JAW_ASSET_FILES} VERBATIM)
add_library(jaw_objects OBJECT ${JAW_C_SOURCES} ${JAW_PHYSICS_CXX}
  ${CMAKE_CURRENT_BINARY_DIR}/jaw_assets.c)
# Bullet's double-precision define must reach every Bullet translation unit;
# it comes from bullet-float64.pc and is checked by a static_assert in the adapter.
target_link_libraries(jaw_objects PRIVATE PkgConfig::BULLET PkgConfig::ASSIMP PkgConfig::YAML
  PkgConfig::CJSON PkgConfig::NLOPT meshoptimizer::meshoptimizer)
add_library(jaw_fcl_objects OBJECT ${JAW_COLLIDE_CXX})
target_link_libraries(jaw_fcl_objects PRIVATE jaw_fcl)
target_compile_options(jaw_fcl_objects PRIVATE -Wno-deprecated-copy -Wno-unused-parameter)
foreach(objects jaw_geometry_objects jaw_objects jaw_fcl_objects)
  target_include_directories(${objects} PRIVATE include src)
  target_compile_options(${objects} PRIVATE ${JAW_WARN} -fno-semantic-interposition)
  set_target_properties(${objects} PROPERTIES POSITION_INDEPENDENT_CODE ON
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endforeach()

# The C++ runtime libraries (the C++ compiler's implicit libraries that the C
# compiler does not add).
set(JAW_CXX_RUNTIME ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
list(REMOVE_ITEM JAW_CXX_RUNTIME ${CMAKE_C_IMPLICIT_LINK_LIBRARIES})
list(REMOVE_DUPLICATES JAW_CXX_RUNTIME)

# libjawsim of one kind (STATIC or SHARED) from those objects: the file is
# libjawsim either way and installs as jawsim::jawsim. Its dependencies are
# private: a consumer gets the public include dir, and with the static
# library the libraries to link (from pkg-config once installed, see
# cmake/jawsimConfig.cmake.in).
# POSIX threads: jawsim articulate measures its poses on one thread per processor.
find_package(Threads REQUIRED)
function(jaw_add_library target kind)
  add_library(${target} ${kind} $<TARGET_OBJECTS:jaw_geometry_objects>
    $<TARGET_OBJECTS:jaw_objects> $<TARGET_OBJECTS:jaw_fcl_objects>)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME jawsim EXPORT_NAME jawsim
    LINKER_LANGUAGE CXX)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set(deps PkgConfig::BULLET PkgConfig::ASSIMP PkgConfig::YAML PkgConfig::CJSON PkgConfig::CCD
    PkgConfig::NLOPT meshoptimizer::meshoptimizer jaw_fcl Threads::Threads)
  target_link_libraries(${target} PRIVATE "$<BUILD_INTERFACE:${deps}>" m)
  if(kind STREQUAL "SHARED")
    # 0.x: a minor version may change the ABI. Every symbol must resolve at
    # link time, so `pkg-config --libs jawsim` (no private libraries) suffices.
    set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION}
      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
      LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/jawsim.map)
    target_link_options(${target} PRIVATE -Wl,--no-undefined
      -Wl,--version-script=${PROJECT_SOURCE_DIR}/cmake/jawsim.map)
  else()
    # A C program may link the static library with the C driver (a C-only
    # project, or one that adds jawsim with add_subdirectory): name the C++
    # runtime after the dependencies.
    target_link_libraries(${target} INTERFACE
      "$<INSTALL_INTERFACE:$<LINK_ONLY:PkgConfig::jawsim_deps>>"
      "$<INSTALL_INTERFACE:$<LINK_ONLY:meshoptimizer>>" "$<LINK_ONLY:${JAW_CXX_RUNTIME}>")
  endif()
endfunction()

if(JAW_SHARED OR BUILD_SHARED_LIBS)
  set(JAW_KIND SHARED)
  set(JAW_OTHER_KIND STATIC)
else()
  set(JAW_KIND STATIC)
  set(JAW_OTHER_KIND SHARED)
endif()
jaw_add_library(jawsim ${JAW_KIND})
add_library(jawsim::jawsim ALIAS jawsim)
# The other kind, linked from the same objects: the tests and benchmarks use
# private symbols and link a static library; the install test installs and
# checks the shared one (cmake/install.cmake).
string(TOLOWER "jawsim_${JAW_OTHER_KIND}" JAW_OTHER_LIB)
if(JAW_BUILD_TESTS OR (JAW_KIND STREQUAL "SHARED" AND JAW_BUILD_BENCH))
  jaw_add_library(${JAW_OTHER_LIB} ${JAW_OTHER_KIND})
endif()
if(JAW_KIND STREQUAL "STATIC")
  set(JAW_STATIC_LIB jawsim)
else()
  set(JAW_STATIC_LIB ${JAW_OTHER_LIB})
endif()

add_executable(jawsim_cli src/cli/main.c)
file(GLOB JAW_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
# jawsim sweep under mpirun (src/cli/sweep_mpi.c): where MPI (Debian's libopenmpi-dev) is
# found; the library itself never needs MPI.
option(JAW_MPI "jawsim sweep's MPI mode, where MPI is found" ON)
if(JAW_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(MPI_C_FOUND)
  target_link_libraries(jawsim_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(jawsim_cli PRIVATE JAW_HAVE_MPI=1)
  set(JAW_HAVE_MPI ON)
  message(STATUS "jawsim: MPI found (${MPI_C_LIB_NAMES}): jawsim sweep runs under mpirun")
else()
  list(FILTER JAW_CLI_SOURCES EXCLUDE REGEX "/src/cli/sweep_mpi\\.c$")
  set(JAW_HAVE_MPI OFF)
  message(STATUS "jawsim: no MPI: jawsim sweep runs on local workers only")
endif()
target_sources(jawsim_cli PRIVATE ${JAW_CLI_SOURCES})
set_target_properties(jawsim_cli PROPERTIES OUTPUT_NAME jawsim)
target_include_directories(jawsim_cli PRIVATE include src/cli)
# `jawsim patient` maps the default anatomy (its model and programs in examples/) by default.
target_compile_definitions(jawsim_cli PRIVATE JAW_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/examples")
target_compile_options(jawsim_cli PRIVATE ${JAW_WARN})
target_link_libraries(jawsim_cli PRIVATE jawsim)

# The default anatomy exported as a patient's scan (examples/patient/, README "Your own
# anatomy").
add_executable(export_phantom examples/patient/export_phantom.c)
target_include_directories(export_phantom PRIVATE include)
target_compile_options(export_phantom PRIVATE ${JAW_WARN})
target_link_libraries(export_phantom PRIVATE jawsim m)

if(JAW_INSTALL)
  include(cmake/install.cmake)
endif()
if(JAW_BUILD_TESTS OR JAW_BUILD_BENCH)
  enable_testing()
endif()
if(JAW_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(JAW_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(JAW_FUZZ_OK)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
