cmake_minimum_required(VERSION 3.20)
project(sandflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# SANDFLOW_NATIVE (default): code for the building machine's own instruction set. OFF: a build
# that runs on any x86-64; the DEM's vector kernel still picks AVX-512 / AVX2 / SSE4 at run time.
option(SANDFLOW_NATIVE "Compile for this machine's instruction set (-march=native)" ON)
if(SANDFLOW_NATIVE)
  set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=native -DNDEBUG")
else()
  set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# Highway: the explicit-SIMD DEM kernel, with run-time choice of the instruction set.
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(GTest REQUIRED)
find_package(tomlplusplus REQUIRED)

# MPI (docs/cluster.md): on by default where an MPI is found; without it the communicator
# (src/core/comm.hpp) is its one-process backend and the program is the serial one.
find_package(MPI COMPONENTS C QUIET)
option(SANDFLOW_MPI "Build with MPI (domain decomposition over ranks)" ${MPI_C_FOUND})
if(SANDFLOW_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "SANDFLOW_MPI=ON but no MPI was found (Debian: libopenmpi-dev openmpi-bin)")
endif()
message(STATUS "sandflow: MPI ${SANDFLOW_MPI}")

set(SANDFLOW_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# One library per folder of src/ would fragment the link; the folders are the architecture,
# the library is one. New files are picked up on the next build (CONFIGURE_DEPENDS).
file(GLOB_RECURSE SANDFLOW_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(sandflow_lib STATIC ${SANDFLOW_SOURCES})
# The DEM without fused multiply-add: its vector kernel repeats the scalar law's operations lane
# by lane, and only unfused arithmetic gives the same bits on every instruction set.
file(GLOB SANDFLOW_DEM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dem/*.cpp)
set_source_files_properties(${SANDFLOW_DEM_SOURCES} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(sandflow_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(sandflow_lib SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_options(sandflow_lib PRIVATE ${SANDFLOW_WARNINGS})
target_compile_definitions(sandflow_lib PUBLIC TOML_HEADER_ONLY=0
  SANDFLOW_VERSION="${PROJECT_VERSION}")
target_link_libraries(sandflow_lib PUBLIC OpenMP::OpenMP_CXX PkgConfig::FFTW3 PkgConfig::HWY ${HDF5_C_LIBRARIES}
  fmt::fmt tomlplusplus::tomlplusplus)
if(SANDFLOW_MPI)
  target_link_libraries(sandflow_lib PUBLIC MPI::MPI_C)
  target_compile_definitions(sandflow_lib PUBLIC SANDFLOW_MPI=1)
endif()

file(GLOB SANDFLOW_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/app/*.cpp)
add_executable(sandflow ${SANDFLOW_APP_SOURCES})
target_compile_options(sandflow PRIVATE ${SANDFLOW_WARNINGS})
target_link_libraries(sandflow PRIVATE sandflow_lib)
set_target_properties(sandflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The commit `sandflow --version` names, refreshed at every build (cmake/git_commit.cmake); the
# source tree's scripts/ as the last place `analyze` looks for its plotting script.
set(SANDFLOW_GENERATED ${PROJECT_BINARY_DIR}/generated)
add_custom_target(sandflow_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SANDFLOW_GENERATED}/git_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${SANDFLOW_GENERATED}/git_commit.hpp)
add_dependencies(sandflow sandflow_git_commit)
target_include_directories(sandflow PRIVATE ${SANDFLOW_GENERATED})
target_compile_definitions(sandflow PRIVATE SANDFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# cmake --install BUILD --prefix P: P/bin/sandflow, the plotting scripts in
# P/share/sandflow/scripts (where the installed binary looks for them), the cases in
# P/share/sandflow/cases, the docs in P/share/doc/sandflow.
include(GNUInstallDirs)
install(TARGETS sandflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sandflow/scripts
  FILES_MATCHING PATTERN "*.py")
install(DIRECTORY cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/sandflow/cases)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

enable_testing()
include(GoogleTest)

# Fast tests (CI): every tests/**/*.cpp into one binary, each TEST a ctest case.
file(GLOB_RECURSE SANDFLOW_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*.cpp)
list(FILTER SANDFLOW_TEST_SOURCES EXCLUDE REGEX "/tests/mpi/")
add_executable(sandflow_tests ${SANDFLOW_TEST_SOURCES})
target_link_libraries(sandflow_tests PRIVATE sandflow_lib GTest::gtest_main)
target_compile_definitions(sandflow_tests PRIVATE
  SANDFLOW_EXE="$<TARGET_FILE:sandflow>" SANDFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sandflow_tests sandflow)
# ctest -j runs several multi-threaded tests on the same cores: OpenMP threads that spin at
# barriers then starve each other (two such tests on 2 cores took 100 s instead of 1.5 s), so
# waiting threads sleep instead.
gtest_discover_tests(sandflow_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS unit ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# MPI tests (docs/cluster.md): tests/mpi/ in one program with its own main, run under mpirun
# on 2 and 3 ranks (an odd split); CI runs as root, which Open MPI refuses unless told.
if(SANDFLOW_MPI)
  file(GLOB SANDFLOW_MPI_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/mpi/*.cpp)
  add_executable(sandflow_mpi_tests ${SANDFLOW_MPI_TEST_SOURCES})
  target_link_libraries(sandflow_mpi_tests PRIVATE sandflow_lib GTest::gtest)
  find_program(SANDFLOW_MPIEXEC NAMES mpiexec mpirun REQUIRED)
  set(SANDFLOW_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
  foreach(np 2 3)
    # The fluid's, the grains' and the coupling's tests (tests/mpi/*_mpi_test.cpp) as three cases.
    foreach(part fluid grains coupling)
      string(SUBSTRING ${part} 0 1 first)
      string(TOUPPER ${first} first)
      string(SUBSTRING ${part} 1 -1 rest)
      add_test(NAME mpi_${part}_np${np}
        COMMAND ${SANDFLOW_MPIEXEC} -np ${np} --oversubscribe $<TARGET_FILE:sandflow_mpi_tests>
          --gtest_filter=Decomposed${first}${rest}.*)
      set_tests_properties(mpi_${part}_np${np} PROPERTIES
        LABELS "unit;mpi" TIMEOUT 300 PROCESSORS ${np} ENVIRONMENT "${SANDFLOW_MPI_ENV}")
    endforeach()
    # A rank that throws stops all of them with its message; a hang runs into the timeout.
    add_test(NAME mpi_failing_rank_stops_all_np${np}
      COMMAND bash -c "out=$(timeout 60 ${SANDFLOW_MPIEXEC} -np ${np} --oversubscribe \
        $<TARGET_FILE:sandflow_mpi_tests> --fail-on-rank 1 2>&1); rc=$?; echo \"$out\"; \
        [ $rc -ne 0 ] && [ $rc -ne 124 ] && echo \"$out\" | grep -q 'rank 1 of ${np}).*deliberate input error'")
    set_tests_properties(mpi_failing_rank_stops_all_np${np} PROPERTIES
      LABELS "unit;mpi" TIMEOUT 300 PROCESSORS ${np} ENVIRONMENT "${SANDFLOW_MPI_ENV}")
  endforeach()
  # Hybrid: every MPI test on 2 ranks of 2 OpenMP threads each (the DEM's results do not depend
  # on threads, the fluid's and the coupling's comparisons keep their tolerances).
  add_test(NAME mpi_hybrid_np2x2
    COMMAND ${SANDFLOW_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:sandflow_mpi_tests>)
  string(REPLACE "OMP_NUM_THREADS=1" "OMP_NUM_THREADS=2" SANDFLOW_MPI_ENV_2 "${SANDFLOW_MPI_ENV}")
  set_tests_properties(mpi_hybrid_np2x2 PROPERTIES
    LABELS "unit;mpi" TIMEOUT 600 PROCESSORS 2 ENVIRONMENT "${SANDFLOW_MPI_ENV_2}")
  # run on 2 ranks, restart on 3, against one rank: the same run directory, the same diagnostics;
  # the fluid of a channel and the grains of an avalanche (migration, ghosts, springs by id pair).
  add_test(NAME mpi_channel_run_restart
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/run_restart.sh $<TARGET_FILE:sandflow>
      ${SANDFLOW_MPIEXEC} ${PROJECT_BINARY_DIR}/mpi_run_restart
      ${PROJECT_SOURCE_DIR}/cases/channel180.toml 24 12 --set grid.nx=16 --set grid.ny=24
      --set grid.nz=12 --set output.diagnostics_every=1 --set output.snapshot_interval=0.01
      --set output.checkpoint_interval=0.01)
  add_test(NAME mpi_granular_run_restart
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/run_restart.sh $<TARGET_FILE:sandflow>
      ${SANDFLOW_MPIEXEC} ${PROJECT_BINARY_DIR}/mpi_granular_run_restart
      ${PROJECT_SOURCE_DIR}/cases/avalanche_demo.toml 40000 20000
      --set output.diagnostics_every=500 --set output.snapshot_interval=0.01
      --set output.checkpoint_interval=0.01)
  # The coupled demo: 1,000 DEM steps of settling, then 20 fluid steps (frozen bed, release),
  # restarted after the fifth step of flow over the frozen bed.
  add_test(NAME mpi_coupled_run_restart
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/run_restart.sh $<TARGET_FILE:sandflow>
      ${SANDFLOW_MPIEXEC} ${PROJECT_BINARY_DIR}/mpi_coupled_run_restart
      ${PROJECT_SOURCE_DIR}/cases/demo.toml 1020 1005 --set bed.settle.t_max=0.001
      --set coupling.frozen_duration=0.005 --set run.t_end=0.005 --set output.diagnostics_every=1
      --set output.snapshot_interval=0.0025 --set output.checkpoint_interval=0.0025
      --set output.bed_interval=0.001)
  set_tests_properties(mpi_channel_run_restart mpi_granular_run_restart mpi_coupled_run_restart PROPERTIES
    LABELS "unit;mpi" TIMEOUT 300 PROCESSORS 3 ENVIRONMENT "${SANDFLOW_MPI_ENV}")
endif()

# Installed into a temporary prefix and run from another directory: check, a small run,
# analyze bedforms with its figures (tests/install/install_test.sh).
add_test(NAME install
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install PROPERTIES LABELS unit)

add_test(NAME shipped_cases_check
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cases/check_shipped_cases.sh $<TARGET_FILE:sandflow>
    ${PROJECT_SOURCE_DIR}/cases)
set_tests_properties(shipped_cases_check PROPERTIES LABELS unit ENVIRONMENT "OMP_NUM_THREADS=1")

# The folders of src/ as layers: no folder cycles, the engines include nothing from io.
add_test(NAME layering
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/layering/check_layering.py ${PROJECT_SOURCE_DIR}/src)
set_tests_properties(layering PROPERTIES LABELS unit)

# Against a peer engine run live: LAMMPS (Debian's lmp) on the collision cases of
# tests/data/lammps_collisions; skipped (return code 77) where lmp is absent.
add_test(NAME lammps_collisions_live
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/data/lammps_collisions/compare_live.sh
          $<TARGET_FILE:sandflow_tests>)
set_tests_properties(lammps_collisions_live PROPERTIES LABELS peers SKIP_RETURN_CODE 77)

# Long validation runs: label "validation", not run in CI (docs/validation.md).
file(GLOB_RECURSE SANDFLOW_VALIDATION_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/validation/*.cpp)
if(SANDFLOW_VALIDATION_SOURCES)
  add_executable(sandflow_validation ${SANDFLOW_VALIDATION_SOURCES})
  target_link_libraries(sandflow_validation PRIVATE sandflow_lib GTest::gtest_main)
  target_compile_definitions(sandflow_validation PRIVATE
    SANDFLOW_EXE="$<TARGET_FILE:sandflow>" SANDFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(sandflow_validation DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS validation TIMEOUT 7200)
endif()
