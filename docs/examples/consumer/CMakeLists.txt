# A project using an installed revmesh as an oracle:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/revmesh/is/installed && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(revmesh_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(revmesh 0.1 REQUIRED)

add_executable(revmesh_consumer main.cpp)
target_link_libraries(revmesh_consumer PRIVATE revmesh::revmesh_remesh)

# RapidCheck generators of valid meshes (<revmesh/rapidcheck.hpp>), if RapidCheck is there.
find_package(rapidcheck QUIET)
if(rapidcheck_FOUND)
  add_executable(revmesh_consumer_property property.cpp)
  target_link_libraries(revmesh_consumer_property PRIVATE revmesh::revmesh_remesh
    revmesh::revmesh_generators rapidcheck)
endif()
