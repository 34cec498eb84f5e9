# Tests mirror the layers; labels: unit, validation, gpu (ctest -L ...).
include(GoogleTest)

function(capflow_test name label)
  cmake_parse_arguments(ARG "DEVICE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name})
  if(ARG_DEVICE)
    capflow_device_sources(${name} ${ARG_SOURCES})
  else()
    target_sources(${name} PRIVATE ${ARG_SOURCES})
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

capflow_test(test_core unit DEVICE SOURCES core/test_launch.cpp
             core/test_stage_clock.cpp
             LIBS capflow_core)
capflow_test(test_lbm unit DEVICE SOURCES lbm/test_d3q19.cpp lbm/test_collision.cpp lbm/test_stream.cpp
             lbm/test_sector_fill.cpp lbm/test_population_format.cpp
             lbm/test_population_access.cpp
             LIBS capflow_lbm)
capflow_test(test_geometry unit SOURCES geometry/test_wall_links.cpp LIBS capflow_geometry)
capflow_test(test_membrane unit DEVICE
             SOURCES membrane/test_element.cpp membrane/test_forces.cpp membrane/test_mesh.cpp
             LIBS capflow_membrane)
capflow_test(test_ibm unit DEVICE SOURCES ibm/test_delta.cpp ibm/test_coupling.cpp
             LIBS capflow_ibm)
capflow_test(test_analysis unit SOURCES analysis/test_exact_flow.cpp LIBS capflow_analysis)
capflow_test(test_io unit SOURCES io/test_scene.cpp io/test_units.cpp LIBS capflow_io)
capflow_test(test_app unit SOURCES app/test_bench_baseline.cpp app/test_overlapped_step.cpp
             app/test_blown_up_reach.cpp app/test_flow_sample.cpp
             LIBS capflow_app)
capflow_test(test_validation validation
             SOURCES validation/test_poiseuille.cpp validation/test_womersley.cpp
                     validation/test_couette.cpp validation/test_capsule.cpp
             LIBS capflow_app)

# The command line: exit codes and messages of bad input, and a short demo-sized run.
add_test(NAME cli.bad_tau COMMAND capflow check ${PROJECT_SOURCE_DIR}/tests/io/scenes/bad_tau.toml)
set_tests_properties(cli.bad_tau PROPERTIES LABELS unit WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "flow.tau.*allowed range")
add_test(NAME cli.unknown_key COMMAND capflow check
         ${PROJECT_SOURCE_DIR}/tests/io/scenes/unknown_key.toml)
set_tests_properties(cli.unknown_key PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "channel.radius.*unknown key")
add_test(NAME cli.capsule_at_the_wall COMMAND capflow check
         ${PROJECT_SOURCE_DIR}/tests/io/scenes/capsule_at_wall.toml)
set_tests_properties(cli.capsule_at_the_wall PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "capsule.initial_radial_position.*allowed r_c0/R")
add_test(NAME cli.check_capsule_demo COMMAND capflow check
         ${PROJECT_SOURCE_DIR}/inputs/capsule_demo.toml)
set_tests_properties(cli.check_capsule_demo PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "membrane: skalak FEM.*coupling: peskin4")
if(CAPFLOW_ENABLE_HDF5)
  add_test(NAME cli.signals_and_kill
           COMMAND ${PROJECT_SOURCE_DIR}/tests/io/test_signals.sh $<TARGET_FILE:capflow>
                   ${CMAKE_CURRENT_BINARY_DIR}/signals)
  set_tests_properties(cli.signals_and_kill PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "PASS"
    FAIL_REGULAR_EXPRESSION "FAIL" ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
  add_test(NAME cli.restart_outputs
           COMMAND ${PROJECT_SOURCE_DIR}/tests/io/test_restart_outputs.sh $<TARGET_FILE:capflow>
                   ${CMAKE_CURRENT_BINARY_DIR}/restart_outputs)
  set_tests_properties(cli.restart_outputs PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "PASS"
    FAIL_REGULAR_EXPRESSION "FAIL" ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
endif()
if(CAPFLOW_ENABLE_HDF5)
  find_program(CAPFLOW_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME cli.blow_up
           COMMAND ${PROJECT_SOURCE_DIR}/tests/io/test_blowup.sh $<TARGET_FILE:capflow>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/blowup)
  set_tests_properties(cli.blow_up PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "PASS"
    FAIL_REGULAR_EXPRESSION "FAIL" ENVIRONMENT "OMP_NUM_THREADS=1")
  add_test(NAME cli.snapshots_xdmf
           COMMAND ${PROJECT_SOURCE_DIR}/tests/io/test_snapshots.sh $<TARGET_FILE:capflow>
                   ${CAPFLOW_PYTHON} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/snapshots)
  set_tests_properties(cli.snapshots_xdmf PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "XDMF OK.*timeseries.h5 OK.*mid-planes OK" ENVIRONMENT "OMP_NUM_THREADS=1")
endif()
add_test(NAME cli.check_demo COMMAND capflow check ${PROJECT_SOURCE_DIR}/inputs/demo.toml)
set_tests_properties(cli.check_demo PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "active stages")

# MPI tests: the same binaries on 1, 2 and 3 ranks (label mpi), one OpenMP thread per
# rank (the ranks share the machine's cores).
if(CAPFLOW_ENABLE_MPI)
  function(capflow_mpi_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;RANKS" ${ARGN})
    add_executable(${name})
    capflow_device_sources(${name} ${ARG_SOURCES})
    target_sources(${name} PRIVATE parallel/mpi_main.cpp)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest MPI::MPI_C)
    foreach(ranks ${ARG_RANKS})
      add_test(NAME ${name}.ranks${ranks}
               COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
                       $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
      set_tests_properties(${name}.ranks${ranks} PROPERTIES LABELS mpi PROCESSORS ${ranks}
        ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
    endforeach()
  endfunction()

  capflow_mpi_test(test_parallel SOURCES parallel/test_halo.cpp parallel/test_distributed.cpp
                   LIBS capflow_app RANKS 1 2 3)
  # The host-staged transport, which the CPU backend does not choose by itself.
  add_test(NAME test_parallel.ranks2_host_staged
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:test_parallel> ${MPIEXEC_POSTFLAGS})
  set_tests_properties(test_parallel.ranks2_host_staged PROPERTIES LABELS mpi PROCESSORS 2
    ENVIRONMENT "CAPFLOW_HALO_TRANSPORT=staged;OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  if(CAPFLOW_ENABLE_HDF5)
    capflow_mpi_test(test_checkpoint SOURCES parallel/test_checkpoint.cpp LIBS capflow_app
                     RANKS 1 2 3)
  endif()

  # More ranks than slices: refused with the count the channel allows.
  add_test(NAME cli.too_many_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:capflow> check
                   ${PROJECT_SOURCE_DIR}/inputs/validation/poiseuille_tube.toml)
  set_tests_properties(cli.too_many_ranks PROPERTIES LABELS mpi PROCESSORS 3
    PASS_REGULAR_EXPRESSION "run on at most 1 ranks"
    ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()
