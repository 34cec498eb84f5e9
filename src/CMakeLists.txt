# One library per layer; each links only the layers below it.
set(CAPFLOW_INCLUDE ${PROJECT_SOURCE_DIR}/include)

add_library(capflow_core core/error.cpp core/device_memory.cpp core/stream.cpp core/stopwatch.cpp
            core/device_info.cpp)
target_include_directories(capflow_core PUBLIC ${CAPFLOW_INCLUDE})
target_link_libraries(capflow_core PUBLIC capflow_options)

add_library(capflow_lbm)
capflow_device_sources(capflow_lbm lbm/lattice.cpp lbm/fluid_kernels.cpp
                       lbm/stream_collide_bgk.cpp lbm/stream_collide_trt.cpp
                       lbm/stream_collide_mrt.cpp lbm/stream_collide_generic.cpp)
target_link_libraries(capflow_lbm PUBLIC capflow_core)

add_library(capflow_geometry geometry/channel.cpp geometry/wall_links.cpp)
target_link_libraries(capflow_geometry PUBLIC capflow_lbm)

add_library(capflow_membrane)
capflow_device_sources(capflow_membrane membrane/membrane.cpp)
target_sources(capflow_membrane PRIVATE membrane/mesh.cpp membrane/mesh_ordering.cpp)
target_link_libraries(capflow_membrane PUBLIC capflow_core)
if(TARGET capflow_metis)
  target_link_libraries(capflow_membrane PRIVATE capflow_metis)
endif()

add_library(capflow_ibm)
capflow_device_sources(capflow_ibm ibm/coupling.cpp ibm/force_spreading.cpp)
target_link_libraries(capflow_ibm PUBLIC capflow_core)

add_library(capflow_parallel parallel/communicator.cpp parallel/decomposition.cpp)
capflow_device_sources(capflow_parallel parallel/halo_exchange.cpp)
target_link_libraries(capflow_parallel PUBLIC capflow_lbm)
if(CAPFLOW_ENABLE_MPI)
  target_link_libraries(capflow_parallel PRIVATE MPI::MPI_C)
endif()

add_library(capflow_analysis analysis/bessel.cpp analysis/exact_flow.cpp
            analysis/capsule_shape.cpp analysis/trajectory.cpp)
target_link_libraries(capflow_analysis PUBLIC capflow_geometry capflow_membrane
                      PRIVATE Eigen3::Eigen)

add_library(capflow_io io/scene.cpp io/units.cpp)
target_link_libraries(capflow_io PUBLIC capflow_geometry capflow_membrane capflow_ibm
                      capflow_parallel PRIVATE capflow_tomlplusplus)
if(CAPFLOW_ENABLE_HDF5)
  target_sources(capflow_io PRIVATE io/checkpoint.cpp io/snapshot.cpp)
  target_link_libraries(capflow_io PRIVATE fmt::fmt)
  target_include_directories(capflow_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(capflow_io PRIVATE ${HDF5_C_LIBRARIES})
  if(CAPFLOW_ENABLE_MPI)
    target_link_libraries(capflow_io PRIVATE MPI::MPI_C)
  endif()
endif()

add_library(capflow_app app/fluid_simulation.cpp app/run_scene.cpp app/bench.cpp app/bench_baseline.cpp
            app/info.cpp)
capflow_device_sources(capflow_app app/capsule_stage.cpp)
target_link_libraries(capflow_app PUBLIC capflow_io capflow_analysis capflow_lbm capflow_membrane
                      capflow_ibm capflow_parallel PRIVATE fmt::fmt)
target_compile_definitions(capflow_app PRIVATE CAPFLOW_VERSION="${PROJECT_VERSION}"
                           CAPFLOW_GIT_COMMIT="${CAPFLOW_GIT_COMMIT}")
if(CAPFLOW_ENABLE_HDF5)
  target_sources(capflow_app PRIVATE app/checkpointing.cpp)
endif()

add_executable(capflow app/main.cpp)
target_link_libraries(capflow PRIVATE capflow_app CLI11::CLI11)
if(CAPFLOW_ENABLE_MPI)
  target_link_libraries(capflow PRIVATE MPI::MPI_C)
endif()
install(TARGETS capflow)
