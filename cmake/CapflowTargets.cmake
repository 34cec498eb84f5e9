# capflow_options: compile settings every capflow target shares.
# capflow_device_sources(target files...): sources that launch kernels; compiled by
# nvcc with the CUDA backend, by the C++ compiler otherwise (no .cu twins).

add_library(capflow_options INTERFACE)

target_compile_options(capflow_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow>
  $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --expt-relaxed-constexpr
    -Xcompiler=-Wall,-Wextra -Xcompiler=-fopenmp>)
if(CAPFLOW_ENABLE_CUDA)
  target_compile_definitions(capflow_options INTERFACE CAPFLOW_USE_CUDA=1)
  target_link_libraries(capflow_options INTERFACE CUDA::cudart)
else()
  target_link_libraries(capflow_options INTERFACE OpenMP::OpenMP_CXX)
endif()
if(CAPFLOW_ENABLE_MPI)
  # The C API only: keep the deprecated C++ bindings out of every translation unit.
  target_compile_definitions(capflow_options INTERFACE CAPFLOW_USE_MPI=1 OMPI_SKIP_MPICXX=1
                             MPICH_SKIP_MPICXX=1)
endif()
if(CAPFLOW_ENABLE_HDF5)
  target_compile_definitions(capflow_options INTERFACE CAPFLOW_USE_HDF5=1)
endif()
if(CAPFLOW_SANITIZE)
  target_compile_options(capflow_options INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined -fno-omit-frame-pointer>)
  target_link_options(capflow_options INTERFACE -fsanitize=address,undefined)
endif()

function(capflow_device_sources target)
  if(CAPFLOW_ENABLE_CUDA)
    set_source_files_properties(${ARGN} TARGET_DIRECTORY ${target} PROPERTIES LANGUAGE CUDA)
  endif()
  target_sources(${target} PRIVATE ${ARGN})
endfunction()
