cmake_minimum_required(VERSION 3.18)
project(SimplifiedFluidEngine VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# YADE's own interpreter, whatever python3 comes first on PATH: the module must load into YADE.
set(YADE_PYTHON /usr/bin/python3 CACHE FILEPATH "The Python that YADE runs")
set(Python3_EXECUTABLE ${YADE_PYTHON})
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(Boost 1.74 REQUIRED COMPONENTS python${Python3_VERSION_MAJOR}${Python3_VERSION_MINOR} numpy${Python3_VERSION_MAJOR}${Python3_VERSION_MINOR})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(CGAL 5.0 REQUIRED)
# PETSc (Debian's libpetsc-real-dev, with hypre) solves the pressure model's system with multigrid.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
find_package(MPI REQUIRED COMPONENTS CXX) # PETSc's headers include mpi.h

option(SFE_BUILD_TESTS "Build the GoogleTest unit tests" ON)
# The build runs on the machine that runs YADE (setup.sh, CI), so it may use that CPU's vector
# units: Eigen then vectorises the drag laws' exp and log. Every target gets the same flag, so the
# Eigen types have one layout throughout. Turn it off to build for another machine.
option(SFE_NATIVE_ARCH "Compile for this machine's CPU (-march=native)" ON)
if(SFE_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SFE_HAS_MARCH_NATIVE)
  if(SFE_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

# Core: no YADE and no Python headers.
add_library(sfcore STATIC
  # step/: the step pipeline, its plan, the settings, the field update, the forces, and the model over them
  pkg/core/step/StepPipeline.cpp
  pkg/core/step/StepPlan.cpp
  pkg/core/step/ModelSettings.cpp
  pkg/core/step/FieldUpdate.cpp
  pkg/core/step/StepForces.cpp
  pkg/core/step/WholeGridField.cpp
  pkg/core/step/FluidModel.cpp
  # grid/: sizing, binning, interpolation, smoothing and the effective volume of the cells
  pkg/core/grid/GridGeometry.cpp
  pkg/core/grid/CellStatistics.cpp
  pkg/core/grid/SphereCellOverlap.cpp
  pkg/core/grid/OverlapShares.cpp
  pkg/core/grid/FieldSmoothing.cpp
  pkg/core/grid/FineVoidFraction.cpp
  pkg/core/grid/EffectiveVolume.cpp
  # flow/: the flow models and their solvers
  pkg/core/flow/FlowModel.cpp
  pkg/core/flow/LevelFlow.cpp
  pkg/core/flow/LevelFlowSolver.cpp
  pkg/core/flow/PressureFlow.cpp
  pkg/core/flow/PressureFlowSolver.cpp
  pkg/core/flow/PetscSystemSolver.cpp
  pkg/core/flow/CellHierarchy.cpp
  pkg/core/flow/PressureFieldUpdate.cpp
  pkg/core/flow/PressureGradient.cpp
  # drag/: the drag laws and the assembly of the forces
  pkg/core/drag/DragLaw.cpp
  pkg/core/drag/DragAssembly.cpp
  # mesh/: the mesh source and its terms in the field; parallel/: the halo of a distributed grid
  pkg/core/mesh/MeshSource.cpp
  pkg/core/mesh/MeshTerms.cpp
  pkg/core/parallel/HaloLayout.cpp)
target_include_directories(sfcore PUBLIC pkg/core)
target_link_libraries(sfcore PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE CGAL::CGAL PkgConfig::PETSC MPI::MPI_CXX)
target_compile_options(sfcore PRIVATE -Wall -Wextra)
# YADE's libraries export their own instances of Eigen's templates (libpkg_pfv: SparseMatrix,
# built with other flags). In YADE's process those would stand in for the module's, so the
# core's symbols stay hidden and the module binds every call to its own definitions.
set_target_properties(sfcore PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Eigen's incomplete Cholesky, vectorised with AVX-512, trips GCC 12's may-be-uninitialised analysis
# inside Eigen's own packet code, where it is inlined into this file.
set_source_files_properties(pkg/core/flow/PressureFlowSolver.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)

# Bindings: the Boost.Python module, placed inside the package folder of the build tree. The path to
# YADE (its ABI and the native bridge) is one object library, which the benchmarks' module shares.
set(SFE_PACKAGE_DIR ${CMAKE_BINARY_DIR}/py/simplifiedfluid)
set(SFE_BOOST_PYTHON Boost::python${Python3_VERSION_MAJOR}${Python3_VERSION_MINOR} Boost::numpy${Python3_VERSION_MAJOR}${Python3_VERSION_MINOR})
add_library(sfyade OBJECT pkg/python/abi/YadeAbi.cpp pkg/python/host/YadeBridge.cpp pkg/python/host/GravityWatch.cpp pkg/python/host/NativeMesh.cpp)
set_target_properties(sfyade PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(sfyade PRIVATE sfcore Python3::Module Python3::NumPy ${SFE_BOOST_PYTHON})
target_compile_options(sfyade PRIVATE -Wall -Wextra)
# pkg/python: abi/ (YadeAbi, the one place that knows YADE's symbols), host/ (the bridges and the
# native step), bindings/ (the Boost.Python modules).
target_include_directories(sfyade PRIVATE pkg/python)
Python3_add_library(_simplifiedfluid MODULE
  pkg/python/bindings/module.cpp
  pkg/python/bindings/ReportBindings.cpp
  pkg/python/bindings/SettingsBindings.cpp
  pkg/python/bindings/ModelBindings.cpp
  pkg/python/bindings/BridgeBindings.cpp
  pkg/python/host/PythonBridge.cpp
  pkg/python/host/NativeStep.cpp
  $<TARGET_OBJECTS:sfyade>)
# What only the benchmarks and tests call (BenchBindings.cpp), built beside the production module and
# not installed: it works on the objects the production module made, found in Boost.Python's registry.
Python3_add_library(_simplifiedfluid_bench MODULE pkg/python/bindings/BenchBindings.cpp $<TARGET_OBJECTS:sfyade>)
foreach(module _simplifiedfluid _simplifiedfluid_bench)
  target_link_libraries(${module} PRIVATE sfcore ${SFE_BOOST_PYTHON} Python3::NumPy ${CMAKE_DL_LIBS})
  target_compile_options(${module} PRIVATE -Wall -Wextra)
  target_include_directories(${module} PRIVATE pkg/python)
  set_target_properties(${module} PROPERTIES VISIBILITY_INLINES_HIDDEN ON LIBRARY_OUTPUT_DIRECTORY ${SFE_PACKAGE_DIR})
  target_link_options(${module} PRIVATE -Wl,-Bsymbolic)
endforeach()

# The Python package is copied next to the module at every build, so build/py is importable.
file(GLOB SFE_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/py/simplifiedfluid/*.py)
file(GLOB SFE_PY_OUTPUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/py/simplifiedfluid/output/*.py)
add_custom_target(simplifiedfluid_package ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SFE_PACKAGE_DIR}/output
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SFE_PY_SOURCES} ${SFE_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SFE_PY_OUTPUT_SOURCES} ${SFE_PACKAGE_DIR}/output
  DEPENDS ${SFE_PY_SOURCES} ${SFE_PY_OUTPUT_SOURCES}
  COMMENT "Copying the simplifiedfluid Python package")
add_dependencies(_simplifiedfluid simplifiedfluid_package)
add_dependencies(_simplifiedfluid_bench simplifiedfluid_package)

# Installed into YADE's interpreter's dist-packages, so `import simplifiedfluid` works in yade.
execute_process(COMMAND ${YADE_PYTHON} -c "import sysconfig; print(sysconfig.get_path('purelib', 'deb_system'))"
  OUTPUT_VARIABLE SFE_PY_INSTALL_DEFAULT OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SFE_PY_INSTALL_DIR ${SFE_PY_INSTALL_DEFAULT} CACHE PATH "Where the simplifiedfluid package is installed")
install(TARGETS _simplifiedfluid LIBRARY DESTINATION ${SFE_PY_INSTALL_DIR}/simplifiedfluid)
# benchmarking.py drives the benchmarks' module, which is not installed.
list(FILTER SFE_PY_SOURCES EXCLUDE REGEX "/benchmarking\\.py$")
install(FILES ${SFE_PY_SOURCES} DESTINATION ${SFE_PY_INSTALL_DIR}/simplifiedfluid)
install(FILES ${SFE_PY_OUTPUT_SOURCES} DESTINATION ${SFE_PY_INSTALL_DIR}/simplifiedfluid/output)

# The regression checks go into YADE's checks folder, where `yade --check` runs every script.
file(GLOB SFE_YADE_CHECKS_FOUND /usr/lib/*/yade-double/py/yade/tests/checks)
list(GET SFE_YADE_CHECKS_FOUND 0 SFE_YADE_CHECKS_DEFAULT)
set(SFE_YADE_CHECKS_DIR ${SFE_YADE_CHECKS_DEFAULT} CACHE PATH "YADE's checks folder, which yade --check runs")
if(NOT SFE_YADE_CHECKS_DIR)
  message(FATAL_ERROR "YADE's checks folder was not found; install yade, or give -DSFE_YADE_CHECKS_DIR=...")
endif()
file(GLOB SFE_CHECKS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/checks/check*.py)
install(FILES ${SFE_CHECKS} DESTINATION ${SFE_YADE_CHECKS_DIR})

# The documentation (the pages, the images they show) and the examples, where help() names them
# (py/simplifiedfluid/documentation.py): <prefix>/share/doc/yade-simplifiedfluid, /usr in the package.
set(SFE_DOC_INSTALL_DIR share/doc/yade-simplifiedfluid)
file(GLOB SFE_DOC_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/doc/*.md ${CMAKE_SOURCE_DIR}/doc/*.png)
install(FILES ${SFE_DOC_FILES} DESTINATION ${SFE_DOC_INSTALL_DIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scripts/examples/ DESTINATION ${SFE_DOC_INSTALL_DIR}/examples
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

# The Debian package (cpack -G DEB in build/): yade-simplifiedfluid_<version>_<arch>.deb, depending
# on YADE, numpy and VTK's Python bindings, and on the shared libraries the module links to, as
# dpkg-shlibdeps finds them for this build.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME yade-simplifiedfluid)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "SimplifiedFluidEngine developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Fast simplified fluid model for YADE: drag from a per-level flow field")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "yade, python3-numpy, python3-vtk9")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_SOURCE_DIR}/pkg/debian/postinst ${CMAKE_SOURCE_DIR}/pkg/debian/prerm)
set(CPACK_STRIP_FILES ON)
set(CPACK_SET_DESTDIR OFF)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)

# Micro-benchmarks of the kernels (Google Benchmark), run by hand.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(sfcore_benchmarks pkg/bench/kernels_benchmark.cpp)
  target_link_libraries(sfcore_benchmarks PRIVATE sfcore benchmark::benchmark)
endif()

if(SFE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB SFE_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/cpp/*.cpp)
  add_executable(sfcore_tests ${SFE_CPP_TESTS})
  target_link_libraries(sfcore_tests PRIVATE sfcore GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(sfcore_tests)
endif()
