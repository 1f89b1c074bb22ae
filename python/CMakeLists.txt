# The Python package hexplorer: nanobind bindings of the parts this build has (the core,
# description and plant always; sim, bullet, render, calib, campaign when built), the
# package's __init__.py, and the type stubs made by nanobind's stubgen.  In the build tree
# the package is assembled in ${CMAKE_CURRENT_BINARY_DIR}/hexplorer (PYTHONPATH=build/python
# imports it); a wheel gets the component "python" only (pyproject.toml).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_DIR RESULT_VARIABLE nb_rc)
  if(NOT nb_rc EQUAL 0)
    message(FATAL_ERROR "HEXPLORER_WITH_PYTHON=ON needs nanobind for ${Python_EXECUTABLE} "
                        "(pip install -r python/requirements-dev.txt, or build through pip install .)")
  endif()
endif()
find_package(nanobind CONFIG REQUIRED)

set(sources src/module.cpp src/arrays.cpp src/model.cpp src/kinematics.cpp src/gait.cpp)
set(libs hexplorer::hexplorer hexplorer::description)
set(defs)
foreach(part IN ITEMS SIM BULLET RENDER CALIB CAMPAIGN)
  string(TOLOWER ${part} p)
  if(HEXPLORER_WITH_${part})
    list(APPEND libs hexplorer::${p})
    list(APPEND defs HEXPLORER_PY_${part}=1)
  endif()
endforeach()
if(HEXPLORER_WITH_SIM)
  list(APPEND sources src/sim.cpp)
endif()
if(HEXPLORER_WITH_CALIB)
  list(APPEND sources src/calib.cpp)
endif()
if(HEXPLORER_WITH_CAMPAIGN)
  list(APPEND sources src/campaign.cpp)
endif()

# NOMINSIZE: the Release flags (-O3), not nanobind's default -Os: the kinematics loops run here.
nanobind_add_module(_hexplorer NB_STATIC NOMINSIZE ${sources})
# nanobind's headers are third-party: SYSTEM, so our warnings-as-errors stay ours.
set_target_properties(nanobind-static PROPERTIES SYSTEM ON)
hexplorer_warnings(_hexplorer)
# GCC 12 at -O3 reports a "potential null pointer dereference" inside nanobind's ndarray.h
# once its shape accessors are inlined into our code (the SYSTEM marking does not cover a
# warning issued after inlining); ours stay errors.
target_compile_options(_hexplorer PRIVATE -Wno-null-dereference)
target_link_libraries(_hexplorer PRIVATE ${libs})
target_compile_definitions(_hexplorer PRIVATE ${defs})
set(pkg ${CMAKE_CURRENT_BINARY_DIR}/hexplorer)
set_target_properties(_hexplorer PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg})
configure_file(hexplorer/__init__.py ${pkg}/__init__.py COPYONLY)
configure_file(hexplorer/py.typed ${pkg}/py.typed COPYONLY)
# The shipped robot description travels with the package (hexplorer.default_model_path).
configure_file(${PROJECT_SOURCE_DIR}/models/hexplorer.urdf ${pkg}/models/hexplorer.urdf COPYONLY)
nanobind_add_stub(_hexplorer_stub MODULE hexplorer._hexplorer OUTPUT ${pkg}/_hexplorer.pyi
                  PYTHON_PATH ${CMAKE_CURRENT_BINARY_DIR} DEPENDS _hexplorer)

# A wheel's module links the parts statically: no RPATH to the library's own lib/.
if(NOT BUILD_SHARED_LIBS)
  set_target_properties(_hexplorer PROPERTIES INSTALL_RPATH "")
endif()
# The wheel's contents (relative to site-packages), installed only when the component is
# asked for (scikit-build-core: install.components), never by a plain `cmake --install`.
install(TARGETS _hexplorer LIBRARY DESTINATION hexplorer COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${pkg}/_hexplorer.pyi DESTINATION hexplorer COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${PROJECT_SOURCE_DIR}/models/hexplorer.urdf DESTINATION hexplorer/models COMPONENT python
        EXCLUDE_FROM_ALL)

if(HEXPLORER_BUILD_TESTS)
  add_subdirectory(tests)
endif()
