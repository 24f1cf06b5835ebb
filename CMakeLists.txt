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
if(ROPENET_SANITIZE)
  # CGAL 5.5's Eigen_sparse_matrix(dim, symmetric) leaves m_is_already_built unset and the heat
  # method's build() swaps it (Eigen_sparse_matrix.h:107): UBSan's bool check stops every run
  # at the field stage on that load of an indeterminate bool (harmless: it is set before use).
  # The check is off for this one CGAL translation unit only.
  set_source_files_properties(src/backends/cgal/heat_method.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=bool")
endif()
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

# --- the QP solver of the cable statics: our own, Eigen only (only src/backends/qp includes it) ---
file(GLOB ROPENET_QP_SOURCES CONFIGURE_DEPENDS src/backends/qp/*.cpp)
add_library(ropenet_qp STATIC ${ROPENET_QP_SOURCES})
target_include_directories(ropenet_qp PRIVATE src)
target_link_libraries(ropenet_qp PRIVATE Eigen3::Eigen)
target_compile_options(ropenet_qp PRIVATE ${ROPENET_WARNINGS})

# --- stages, report, pipeline --------------------------------------------------------------
file(GLOB ROPENET_LIB_SOURCES CONFIGURE_DEPENDS
  src/intake/*.cpp src/loops/*.cpp src/field/*.cpp src/trace/*.cpp src/network/*.cpp src/tighten/*.cpp src/hoist/*.cpp src/assembly/*.cpp src/report/*.cpp src/batch/*.cpp
  src/backends/*.cpp src/repair/*.cpp src/pipeline/*.cpp)
add_library(ropenet_lib STATIC ${ROPENET_LIB_SOURCES})
target_include_directories(ropenet_lib PRIVATE src)
target_link_libraries(ropenet_lib PUBLIC ropenet_core PRIVATE ropenet_cgal ropenet_embree ropenet_milp ropenet_qp nlohmann_json::nlohmann_json)
target_compile_options(ropenet_lib PRIVATE ${ROPENET_WARNINGS})
target_compile_definitions(ropenet_lib PRIVATE ROPENET_VERSION="${PROJECT_VERSION}")

# --- the report page: viewer/ bundled into one HTML template, compiled into the library --------
# npm ci (only when viewer/node_modules is missing or the lock file changed), then esbuild
# bundles three.js and viewer/src into one page (viewer/build.mjs), then the page becomes a byte
# array in a generated .cpp. Only the small ropenet_viewer library depends on these steps, and
# ropenet_lib takes it as an interface link: no CGAL object waits for npm.
find_program(ROPENET_NODE node)
find_program(ROPENET_NPM npm)
if(NOT ROPENET_NODE OR NOT ROPENET_NPM)
  message(FATAL_ERROR "node and npm are needed to build the report page (viewer/): "
                      "run `make deps` as root, or install them (Debian: apt-get install nodejs npm)")
endif()
execute_process(COMMAND "${ROPENET_NODE}" --version OUTPUT_VARIABLE _node_version
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _node_version MATCHES "^v([0-9]+)\\." OR CMAKE_MATCH_1 LESS 18)
  message(FATAL_ERROR "node ${_node_version} is too old for the report page's build: 18 or newer is needed")
endif()
set(ROPENET_VIEWER_DIR "${CMAKE_SOURCE_DIR}/viewer")
set(_viewer_installed "${ROPENET_VIEWER_DIR}/node_modules/.package-lock.json")
add_custom_command(OUTPUT "${_viewer_installed}"
  COMMAND "${CMAKE_COMMAND}" -E env PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
          "${ROPENET_NPM}" ci --no-audit --no-fund --loglevel=error
  COMMAND "${CMAKE_COMMAND}" -E touch "${_viewer_installed}"
  DEPENDS "${ROPENET_VIEWER_DIR}/package.json" "${ROPENET_VIEWER_DIR}/package-lock.json"
  WORKING_DIRECTORY "${ROPENET_VIEWER_DIR}"
  COMMENT "viewer: npm ci (three, esbuild, playwright-core)"
  VERBATIM)
file(GLOB _viewer_sources CONFIGURE_DEPENDS "${ROPENET_VIEWER_DIR}/src/*")
set(ROPENET_REPORT_TEMPLATE "${CMAKE_BINARY_DIR}/viewer/report-template.html")
add_custom_command(OUTPUT "${ROPENET_REPORT_TEMPLATE}"
  COMMAND "${ROPENET_NODE}" "${ROPENET_VIEWER_DIR}/build.mjs" "${ROPENET_REPORT_TEMPLATE}"
  DEPENDS "${_viewer_installed}" ${_viewer_sources} "${ROPENET_VIEWER_DIR}/index.html"
          "${ROPENET_VIEWER_DIR}/build.mjs"
  COMMENT "viewer: bundling the report page"
  VERBATIM)
set(_viewer_cpp "${CMAKE_BINARY_DIR}/viewer/report_template.cpp")
add_custom_command(OUTPUT "${_viewer_cpp}"
  COMMAND "${CMAKE_COMMAND}" -DINPUT=${ROPENET_REPORT_TEMPLATE} -DOUTPUT=${_viewer_cpp}
          -P "${ROPENET_VIEWER_DIR}/embed_template.cmake"
  DEPENDS "${ROPENET_REPORT_TEMPLATE}" "${ROPENET_VIEWER_DIR}/embed_template.cmake"
  COMMENT "viewer: embedding the report page"
  VERBATIM)
add_library(ropenet_viewer STATIC "${_viewer_cpp}")
target_link_libraries(ropenet_lib INTERFACE ropenet_viewer)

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
