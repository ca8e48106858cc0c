# The Python module `uavsec` (issue 18; docs/python.md): pybind11 over the
# core (uavsec::core), built into build/python/uavsec/ so that
# `PYTHONPATH=build/python python3 -c "import uavsec"` works from a build,
# and installed by `cmake --install` into UAVSEC_PYTHON_INSTALL_DIR.
# Its layer sits beside tools/ (the CLI): it includes the layers below, never tools/.
uavsec_layer_root(python python)
pybind11_add_module(uavsec_python MODULE
  bind_batch.cpp
  bind_common.cpp
  bind_plan.cpp
  bind_planner.cpp
  bind_runs.cpp
  bind_scenario.cpp
)
set_target_properties(uavsec_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/python/uavsec")
target_include_directories(uavsec_python PRIVATE "${UAVSEC_LAYER_ROOT}")
target_link_libraries(uavsec_python PRIVATE uavsec::core nlohmann_json::nlohmann_json uavsec_warnings)
target_compile_options(uavsec_python PRIVATE -fno-math-errno)

# The package's Python half, beside the module in the build tree.
set(UAVSEC_PYTHON_FILES uavsec/__init__.py)
foreach(f IN LISTS UAVSEC_PYTHON_FILES)
  configure_file("${f}" "${PROJECT_BINARY_DIR}/python/${f}" COPYONLY)
endforeach()

# Debian's python3 reads PREFIX/lib/python3.X/dist-packages for
# PREFIX=/usr/local (the default prefix): `cmake --install build` then makes
# `import uavsec` work for every user, no PYTHONPATH.
set(UAVSEC_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the uavsec Python package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS uavsec_python LIBRARY DESTINATION "${UAVSEC_PYTHON_INSTALL_DIR}/uavsec")
install(FILES ${UAVSEC_PYTHON_FILES} DESTINATION "${UAVSEC_PYTHON_INSTALL_DIR}/uavsec")
