cmake_minimum_required(VERSION 3.20)
project(ropenet VERSION 0.1.0 LANGUAGES CXX)

# ropenet — object-wrapping rope nets (Liu et al., ACM TOG 2021). GPL-3.0-or-later.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROPENET_TESTS "Build the test suite" ON)
option(ROPENET_BENCH "Build the benchmarks in bench/" ON)
option(ROPENET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(ROPENET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL 5.5 REQUIRED)
include(CGAL_Eigen3_support)  # CGAL::Eigen3_support, for the heat method's solver
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The shared test meshes live beside the project (../shared/meshes). A clone elsewhere (CI's
# scratch clone, a temporary folder) finds them through ROPENET_MESH_DIR or the workplace path.
set(_mesh_candidates "$ENV{ROPENET_MESH_DIR}" "${CMAKE_SOURCE_DIR}/../shared/meshes" "/work/shared/meshes")
set(_mesh_dir "")
foreach(_candidate IN LISTS _mesh_candidates)
  if(_candidate AND EXISTS "${_candidate}/SOURCES.md" AND NOT _mesh_dir)
    set(_mesh_dir "${_candidate}")
  endif()
endforeach()
if(NOT _mesh_dir)
  message(WARNING "shared test meshes not found (../shared/meshes); tests that read them will fail")
  set(_mesh_dir "${CMAKE_SOURCE_DIR}/../shared/meshes")
endif()
set(ROPENET_MESH_DIR "${_mesh_dir}" CACHE PATH "Shared test meshes")

# Warnings for our own code only.
set(ROPENET_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# --- core: plain data and geometry, std + Eigen only ---------------------------------------
file(GLOB ROPENET_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(ropenet_core STATIC ${ROPENET_CORE_SOURCES})
target_include_directories(ropenet_core PUBLIC include)
target_link_libraries(ropenet_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(ropenet_core PRIVATE ${ROPENET_WARNINGS})

# --- backends: the only code that includes CGAL ---------------------------------------------
file(GLOB ROPENET_CGAL_SOURCES CONFIGURE_DEPENDS src/backends/cgal/*.cpp)
add_library(ropenet_cgal STATIC ${ROPENET_CGAL_SOURCES})
target_include_directories(ropenet_cgal PRIVATE src)
target_link_libraries(ropenet_cgal PUBLIC ropenet_core PRIVATE CGAL::CGAL CGAL::Eigen3_support)
# CGAL's headers are noisy; keep our warnings off there.

# --- Embree ray casting (only src/backends/embree includes it) -------------------------------
find_package(embree 3 REQUIRED)
file(GLOB ROPENET_EMBREE_SOURCES CONFIGURE_DEPENDS src/backends/embree/*.cpp)
add_library(ropenet_embree STATIC ${ROPENET_EMBREE_SOURCES})
target_include_directories(ropenet_embree PRIVATE src)
target_link_libraries(ropenet_embree PUBLIC ropenet_core PRIVATE embree)
target_compile_options(ropenet_embree PRIVATE ${ROPENET_WARNINGS})

# --- GLPK, the MILP solver (only src/backends/milp includes it) --------------------------------
find_library(GLPK_LIBRARY glpk REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
file(GLOB ROPENET_MILP_SOURCES CONFIGURE_DEPENDS src/backends/milp/*.cpp)
add_library(ropenet_milp STATIC ${ROPENET_MILP_SOURCES})
target_include_directories(ropenet_milp PRIVATE src ${GLPK_INCLUDE_DIR})
target_link_libraries(ropenet_milp PRIVATE ${GLPK_LIBRARY})
target_compile_options(ropenet_milp PRIVATE ${ROPENET_WARNINGS})

# --- stages, report, pipeline --------------------------------------------------------------
file(GLOB ROPENET_LIB_SOURCES CONFIGURE_DEPENDS
  src/intake/*.cpp src/loops/*.cpp src/field/*.cpp src/trace/*.cpp src/network/*.cpp src/tighten/*.cpp src/hoist/*.cpp src/assembly/*.cpp src/report/*.cpp src/batch/*.cpp
  src/backends/*.cpp src/backends/qp/*.cpp src/pipeline.cpp)
add_library(ropenet_lib STATIC ${ROPENET_LIB_SOURCES})
target_include_directories(ropenet_lib PRIVATE src)
target_link_libraries(ropenet_lib PUBLIC ropenet_core PRIVATE ropenet_cgal ropenet_embree ropenet_milp nlohmann_json::nlohmann_json)
target_compile_options(ropenet_lib PRIVATE ${ROPENET_WARNINGS})
target_compile_definitions(ropenet_lib PRIVATE ROPENET_VERSION="${PROJECT_VERSION}")

# --- the command-line program: build/ropenet ------------------------------------------------
add_executable(ropenet apps/ropenet/main.cpp)
target_link_libraries(ropenet PRIVATE ropenet_lib CLI11::CLI11)
target_compile_options(ropenet PRIVATE ${ROPENET_WARNINGS})
target_compile_definitions(ropenet PRIVATE ROPENET_VERSION="${PROJECT_VERSION}")
set_target_properties(ropenet PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

if(ROPENET_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROPENET_BENCH)
  add_subdirectory(bench)
endif()
