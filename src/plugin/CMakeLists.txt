# Builds the sphsplat LAMMPS plugin against the headers of the installed lammps wheel.
# The wheel's LAMMPSConfig.cmake is broken (its targets name files that do not exist),
# so MPI is found directly and the wheel's include folder is passed in as LAMMPS_INCLUDE_DIR.
cmake_minimum_required(VERSION 3.16)
project(sphsplatplugin CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

if(NOT LAMMPS_INCLUDE_DIR OR NOT EXISTS "${LAMMPS_INCLUDE_DIR}/pair.h")
  message(FATAL_ERROR "LAMMPS_INCLUDE_DIR='${LAMMPS_INCLUDE_DIR}' has no pair.h: pass the wheel's lammps/include/lammps folder")
endif()
find_package(MPI REQUIRED COMPONENTS CXX)

add_library(sphsplatplugin MODULE
  sphsplatplugin.cpp
  pair_sph_wcsph.cpp
  fix_sph_capture.cpp
)
target_include_directories(sphsplatplugin PRIVATE "${LAMMPS_INCLUDE_DIR}")
target_compile_definitions(sphsplatplugin PRIVATE LAMMPS_SMALLBIG)
target_link_libraries(sphsplatplugin PRIVATE MPI::MPI_CXX)
set_target_properties(sphsplatplugin PROPERTIES PREFIX "" SUFFIX ".so")
