# Every dependency through find_package (or find_path/find_library where the
# package ships no CMake config: METIS, and toml++ used header-only).

if(CAPFLOW_ENABLE_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  enable_language(CUDA)
  # CMake 3.25 does not know nvcc 13's C++20 flag; tell it (newer CMake knows it already).
  if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  set(CMAKE_CUDA_STANDARD 20)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  find_package(CUDAToolkit REQUIRED)
else()
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

if(CAPFLOW_ENABLE_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()

if(CAPFLOW_ENABLE_HDF5)
  set(HDF5_PREFER_PARALLEL TRUE)
  find_package(HDF5 REQUIRED COMPONENTS C)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# METIS (orders the membrane mesh for the force assembly) ships no CMake config.
find_path(METIS_INCLUDE_DIR metis.h HINTS ${CAPFLOW_EXTRA_INCLUDE_DIRS})
find_library(METIS_LIBRARY metis HINTS ${CAPFLOW_EXTRA_LIBRARY_DIRS})
if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
  add_library(capflow_metis INTERFACE)
  target_include_directories(capflow_metis SYSTEM INTERFACE ${METIS_INCLUDE_DIR})
  target_link_libraries(capflow_metis INTERFACE ${METIS_LIBRARY})
  target_compile_definitions(capflow_metis INTERFACE CAPFLOW_USE_METIS=1)
  message(STATUS "METIS: ${METIS_LIBRARY}")
else()
  message(STATUS "METIS not found: the membrane keeps the icosphere's node order")
endif()
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

# toml++ is used header-only (TOML_HEADER_ONLY=1): Debian ships headers and a shared
# library, other machines only the headers; both work this way.
find_path(TOMLPP_INCLUDE_DIR NAMES toml++/toml.h toml++/toml.hpp REQUIRED
          HINTS ${CAPFLOW_EXTRA_INCLUDE_DIRS})
add_library(capflow_tomlplusplus INTERFACE)
target_include_directories(capflow_tomlplusplus SYSTEM INTERFACE ${TOMLPP_INCLUDE_DIR})
target_compile_definitions(capflow_tomlplusplus INTERFACE TOML_HEADER_ONLY=1)

if(CAPFLOW_ENABLE_TESTS)
  find_package(GTest REQUIRED)
endif()

find_package(Git QUIET)
set(CAPFLOW_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                  OUTPUT_VARIABLE CAPFLOW_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE git_result)
  if(NOT git_result EQUAL 0)
    set(CAPFLOW_GIT_COMMIT "unknown")
  endif()
endif()
