# SPH hypervelocity-impact suite: foamgen, sphsolve, sphpost over one library (common/).
cmake_minimum_required(VERSION 3.20)
project(sphfoam VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SPH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SPH_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; make fuzz)" OFF)
option(SPH_NATIVE "Tune for the build machine (-march=native)" ON)
option(SPH_MPI "Build sphsolve's MPI domain decomposition when MPI is installed" ON)
# The pair loops' packed rows in single precision (64 instead of 128 bytes; the arithmetic stays
# double): a measured experiment of issue 28 item 3, off by default (docs/performance.md, "Lighter
# pair rows"): energy is then conserved to the rows' rounding, not to round-off.
option(SPH_PAIR_SINGLE "Pack the pair loops' inputs in single precision (experimental)" OFF)
if(SPH_PAIR_SINGLE)
  add_compile_definitions(SPH_PAIR_SINGLE=1)
endif()

add_compile_options(-Wall -Wextra)
# GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
if(SPH_NATIVE)
  add_compile_options(-march=native)
endif()
# Keep floating point strict so results do not depend on how the compiler contracts sums.
add_compile_options(-ffp-contract=off)
if(SPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPH_FUZZ) # coverage for libFuzzer in every library; the fuzz targets link the fuzzer
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# VTK: Debian's libvtk9-dev, or ParaView's own VTK (paraview-dev) where ParaView's Python is
# installed: python3-paraview conflicts with libvtk9-dev's python3-vtk9 (scripts/setup.sh picks
# one). A cached VTK_DIR that is gone (the other one was installed since) is looked up again.
if(VTK_DIR AND NOT EXISTS "${VTK_DIR}/vtk-config.cmake" AND NOT EXISTS "${VTK_DIR}/VTKConfig.cmake")
  unset(VTK_DIR CACHE)
endif()
file(GLOB SPH_PARAVIEW_VTK_DIRS /usr/lib/*/cmake/paraview-*/vtk)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage
             PATHS ${SPH_PARAVIEW_VTK_DIRS})
message(STATUS "VTK ${VTK_VERSION} from ${VTK_DIR}")
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
if(SPH_MPI)
  find_package(MPI COMPONENTS C)
endif()
# With MPI, HDF5's MPI build (Debian's libhdf5-openmpi-dev) when it is installed: the ranks then
# write each file's rows at once, collectively (common/io/h5file.cpp; docs/mpi.md "Files").
option(SPH_PARALLEL_HDF5 "With MPI, write particle files collectively through HDF5's MPI build" ON)
if(MPI_C_FOUND AND SPH_PARALLEL_HDF5)
  set(HDF5_PREFER_PARALLEL TRUE)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
if(MPI_C_FOUND)
  message(STATUS "MPI found: sphsolve runs on several ranks (mpirun -np N sphsolve ...)")
else()
  message(STATUS "MPI not used: sphsolve runs as one process")
endif()

configure_file(common/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/sph/version.hpp)

# One static library per concern of common/; each folder's *.cpp (and its subfolders', e.g. the
# material models in materials/eos/) make it up.
function(sph_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/common/${dir}/*.cpp
       ${CMAKE_SOURCE_DIR}/common/${dir}/*/*.cpp)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(${name} PUBLIC OpenMP::OpenMP_CXX ${ARGN})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(${name} INTERFACE OpenMP::OpenMP_CXX ${ARGN})
  endif()
endfunction()

sph_library(sph_core core)
sph_library(sph_parallel parallel sph_core)
if(MPI_C_FOUND)
  target_link_libraries(sph_parallel PUBLIC MPI::MPI_C)
  target_compile_definitions(sph_parallel PRIVATE SPH_HAVE_MPI)
endif()
sph_library(sph_materials materials sph_core)
sph_library(sph_scene scene sph_core sph_materials tomlplusplus::tomlplusplus)
sph_library(sph_io io sph_core sph_parallel hdf5::hdf5 ${VTK_LIBRARIES})
if(MPI_C_FOUND AND HDF5_IS_PARALLEL)
  target_compile_definitions(sph_io PRIVATE SPH_PARALLEL_HDF5)
  message(STATUS "HDF5 with MPI-IO: particle files are written collectively on several ranks")
else()
  message(STATUS "serial HDF5: on several ranks each rank writes its rows in turn")
endif()
sph_library(sph_geometry geometry sph_core sph_scene sph_io CGAL::CGAL)
sph_library(sph_physics physics sph_core sph_parallel sph_scene sph_materials)
if(SPH_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The pair loops vectorise over neighbours; GCC defaults to 256-bit vectors on AVX-512 cores.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/common/physics/pair_loops.cpp PROPERTIES
                              COMPILE_OPTIONS "-mprefer-vector-width=512;-fno-math-errno;-fno-trapping-math")
endif()
# The run driver behind sphsolve (snapshots, checkpoints, signals, probes): the solver and the files.
sph_library(sph_run run sph_physics sph_io)
sph_library(sph_analysis analysis sph_core sph_scene sph_io Eigen3::Eigen ${VTK_LIBRARIES})
sph_library(sph_cli cli sph_core sph_parallel sph_scene CLI11::CLI11)

function(sph_tool name)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${name}/main.cpp)
    add_executable(${name} ${CMAKE_SOURCE_DIR}/${name}/main.cpp)
    target_link_libraries(${name} PRIVATE sph_cli ${ARGN})
  endif()
endfunction()
sph_tool(foamgen sph_geometry sph_io)
sph_tool(sphsolve sph_run sph_analysis sph_io)
sph_tool(sphpost sph_analysis sph_io)

enable_testing()
include(GoogleTest)
# `make test` runs two tests at a time on two cores, each with its own OpenMP threads: threads
# that spin at barriers (the default wait policy) then take the cores from each other's working
# threads, and a small run's many short parallel loops slow down many times over (seen in a
# clean clone, where CTest has no cost data to order the tests by). Waiting threads sleep instead.
# Long validation runs (GoogleTest suites named *Long, e.g. SolidTaylorLong) get the CTest label
# "long" and are left out of `make test`; run them with `ctest -L long`. Outside CTest they skip
# themselves unless SPH_LONG_TESTS is set.
set(CMAKE_CTEST_ARGUMENTS --label-exclude long)
# Test fixtures (synthetic runs and particle sets with known answers): linked by tests only.
add_library(sph_test_support STATIC ${CMAKE_SOURCE_DIR}/tests/support/synthetic.cpp
                                    ${CMAKE_SOURCE_DIR}/tests/support/synthetic_run.cpp)
target_link_libraries(sph_test_support PUBLIC sph_analysis sph_io)
# tests/unit/<area>/*.cpp -> one test executable per area, linked to that area's library.
foreach(area core parallel materials scene io geometry physics run analysis cli)
  file(GLOB tsrc CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/${area}/*.cpp)
  if(tsrc)
    add_executable(test_${area} ${tsrc})
    target_link_libraries(test_${area} PRIVATE sph_${area} GTest::gtest_main)
    if(area STREQUAL analysis)
      target_link_libraries(test_analysis PRIVATE sph_test_support)
    endif()
    if(area STREQUAL physics) # the tests write particle files and check against Eigen
      target_link_libraries(test_physics PRIVATE sph_io Eigen3::Eigen)
    endif()
    target_compile_definitions(test_${area} PRIVATE SPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.22) # TEST_FILTER
      gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Long.*"
                           PROPERTIES LABELS ${area} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
      gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Long.*"
                           PROPERTIES LABELS long ENVIRONMENT SPH_LONG_TESTS=1 TIMEOUT 14400)
    else()
      gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area}
                           ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
    endif()
  endif()
endforeach()

# End-to-end tests of the command-line tools: tests/cli/*.sh, each a CTest test.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(tn ${t} NAME_WE)
  add_test(NAME cli.${tn} COMMAND bash ${t} ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${tn} PROPERTIES LABELS cli TIMEOUT 900
                                            ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endforeach()
# Needs ParaView's pvpython; exits 77 (a skip) where it is not installed.
if(TEST cli.paraview_case)
  set_tests_properties(cli.paraview_case PROPERTIES SKIP_RETURN_CODE 77)
endif()

# sphsolve on several MPI ranks against one rank (tests/mpi/ranks.sh), and its memory per rank.
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi.ranks COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi/ranks.sh ${CMAKE_BINARY_DIR}/bin
                                  ${CMAKE_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
  # Run alone: ranks that wait poll the CPU, and oversubscribed ranks slow every other test.
  set_tests_properties(mpi.ranks PROPERTIES LABELS mpi TIMEOUT 900 RUN_SERIAL TRUE)
  if(HDF5_IS_PARALLEL AND SPH_PARALLEL_HDF5)
    set_tests_properties(mpi.ranks PROPERTIES ENVIRONMENT "SPH_EXPECT_WRITES=the ranks at once, MPI-IO")
  else()
    set_tests_properties(mpi.ranks PROPERTIES ENVIRONMENT "SPH_EXPECT_WRITES=the ranks in turn")
  endif()
  # The same with symmetry planes and periodic axes (tests/mpi/planes.sh).
  add_test(NAME mpi.planes COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi/planes.sh
                                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi.planes PROPERTIES LABELS mpi TIMEOUT 600 RUN_SERIAL TRUE)
  # Each rank's peak memory grows with its share, not the whole problem (tests/mpi/memory.sh).
  add_test(NAME mpi.memory COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi/memory.sh
                                   ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi.memory PROPERTIES LABELS mpi TIMEOUT 600 RUN_SERIAL TRUE)
  # foamgen --stream on 2 and 3 ranks against one process (tests/mpi/foamgen.sh).
  add_test(NAME mpi.foamgen COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi/foamgen.sh
                                    ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi.foamgen PROPERTIES LABELS mpi TIMEOUT 600 RUN_SERIAL TRUE)
endif()

# libFuzzer targets (make fuzz builds and runs them; tests/fuzz/run.sh).
if(SPH_FUZZ)
  foreach(f scene particles)
    add_executable(fuzz_${f} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_${f}.cpp)
    target_link_libraries(fuzz_${f} PRIVATE sph_scene sph_io)
    target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(benchmark_FOUND)
  file(GLOB bsrc CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  foreach(b ${bsrc})
    get_filename_component(bn ${b} NAME_WE)
    add_executable(${bn} ${b})
    target_link_libraries(${bn} PRIVATE sph_physics sph_geometry benchmark::benchmark)
    target_compile_options(${bn} PRIVATE -Wno-unused-variable)
  endforeach()
endif()
