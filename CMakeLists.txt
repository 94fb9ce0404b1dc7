cmake_minimum_required(VERSION 3.25)
project(heli_hil LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# __FILE__ (in check messages) relative to the tree: the programs hold no path of the machine
# they were built on (the more specific prefix last: it wins).
add_compile_options("-fmacro-prefix-map=${CMAKE_SOURCE_DIR}/=" "-fmacro-prefix-map=${CMAKE_BINARY_DIR}/include_roots/=")

# Dependencies: Debian packages listed in debian-packages.txt.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLES REQUIRED IMPORTED_TARGET glesv2)
# SUNDIALS' own CMake package (Debian's libsundials-dev ships it).
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode kinsol nvecserial)

include(cmake/HeliModule.cmake)

# The dependency rule of DESIGN.md, made true by the build: each module sees (includes and
# links) only what the table allows. vision and control are the on-board half. The modules are
# declared in the order of the dependency graph (HELI_MODULE_ORDER): a module sees only those
# before it, and a test (boundary.module_order) fails on a source that includes one after it.
set(HELI_MODULE_ORDER core world sim scenes vision control link onboard hil report analysis campaign app)
heli_module(core    SEES core               LINKS Eigen3::Eigen)
# The world the helicopter flies in (the sea's waves, boats and their motion): the truth side's,
# drawn by scenes and felt by sim's sensors, never seen by the on-board half.
heli_module(world   SEES core world         LINKS heli_core)
heli_module(sim     SEES core world sim     LINKS heli_core heli_world PkgConfig::ODE SUNDIALS::cvode SUNDIALS::kinsol
                                                  SUNDIALS::nvecserial)
heli_module(scenes  SEES core world scenes  LINKS heli_core heli_world PkgConfig::EGL PkgConfig::GLES
                                                  opencv_core opencv_imgproc opencv_imgcodecs)
heli_module(vision  SEES core vision ONBOARD LINKS heli_core opencv_core opencv_imgproc)
heli_module(control SEES core control ONBOARD LINKS heli_core)
# The link between the simulation computer and the on-board computer (protocol, sockets,
# faults): on-board code too, so that no truth can cross it.
heli_module(link    SEES core link ONBOARD LINKS heli_core ZLIB::ZLIB)
# heli-hil-onboard's computer: the vision sensor and the controller behind the link.
heli_module(onboard SEES core vision control link onboard ONBOARD
                    LINKS heli_vision heli_control heli_link)
# The loop and its run folder (scenario loading, telemetry, metrics, video).
heli_module(hil     SEES core world sim scenes vision control link onboard hil
                    LINKS heli_sim heli_scenes heli_onboard nlohmann_json::nlohmann_json
                          opencv_videoio opencv_imgcodecs)
# Plots and reports of what the loop wrote: a run folder's report, the Stanford diagram.
heli_module(report  SEES core world sim scenes vision control link onboard hil report  # hil's headers name them
                    LINKS heli_hil)
# The tools that analyse the plant and the control laws: trim, linearize, margins, step.
heli_module(analysis SEES core world sim scenes vision control link onboard hil report analysis
                    LINKS heli_report)
# Many runs, each a `heli-hil run` process: sweeps, Monte Carlo and dispersed campaigns.
heli_module(campaign SEES core world sim scenes vision control link onboard hil report campaign
                    LINKS heli_report)
# The command line and the front ends of its commands: it includes every module, and none includes it.
heli_module(app     SEES core world sim scenes vision control link onboard hil report analysis campaign app
                    LINKS heli_analysis heli_campaign)
target_link_libraries(heli_core PRIVATE yaml-cpp)

add_executable(heli-hil app/main.cpp)
target_link_libraries(heli-hil PRIVATE heli_app CLI11::CLI11)
heli_sees(heli-hil ${HELI_MODULE_ORDER})
heli_warnings(heli-hil)
# The on-board computer as a program of its own: it links no simulation (sim, scenes).
add_executable(heli-hil-onboard onboard/main.cpp)
target_link_libraries(heli-hil-onboard PRIVATE heli_onboard CLI11::CLI11)
heli_sees(heli-hil-onboard core vision control link onboard)
heli_warnings(heli-hil-onboard)
target_compile_definitions(heli-hil-onboard PRIVATE HELI_ONBOARD)

# The build tree is laid out as an install prefix is: the programs find their data files in
# share/heli-hil beside or above their own folder (hil::DataDir), here a link to the sources.
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/share")
if(NOT EXISTS "${CMAKE_BINARY_DIR}/share/heli-hil")
  file(CREATE_LINK "${CMAKE_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/share/heli-hil" SYMBOLIC)
endif()

include(cmake/Install.cmake)

option(HELI_BENCH "build the benchmarks (heli-bench)" ON)
if(HELI_BENCH)
  add_subdirectory(bench)
endif()

enable_testing()
add_subdirectory(tests)
