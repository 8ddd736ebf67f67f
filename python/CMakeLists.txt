# The Python module `hfembree` (pybind11 from Debian): the heightfield, the loaders and batched ray queries
# from numpy. The build leaves an importable package in ${PROJECT_BINARY_DIR}/python/hfembree
# (PYTHONPATH=build/python); `cmake --install` puts it in the system Python's dist-packages under the
# prefix (/usr/local/lib/python3.X/dist-packages by default, which Debian's python3 searches).
#
# Debian's interpreter, not whatever python3 comes first on PATH (a pyenv shim has no numpy or pybind11):
# pass -DPython3_EXECUTABLE=... to choose another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(hfe_py_package_dir ${PROJECT_BINARY_DIR}/python/hfembree)

pybind11_add_module(_hfembree MODULE NO_EXTRAS module.cpp analysis.cpp)
# hfe_util: the ray batches (tbb::parallel_for) and Embree's memory monitor; hfembree_analysis: horizons,
# sky-view factors and sun shadows.
target_link_libraries(_hfembree PRIVATE hfembree hfembree_analysis hfe_util embree TBB::tbb)
if(TARGET hfembree_io)
  # load(), load_raw() and write_image() need the loaders (OpenImageIO only through their plugin, loaded
  # on the first image that is neither PNG nor EXR: `import hfembree` does not load it).
  target_link_libraries(_hfembree PRIVATE hfembree_io)
  target_compile_definitions(_hfembree PRIVATE HFE_PYTHON_WITH_IO=1)
endif()
target_compile_definitions(_hfembree PRIVATE HFE_VERSION="${PROJECT_VERSION}")
target_compile_options(_hfembree PRIVATE -Wall -Wextra)
set_target_properties(_hfembree PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${hfe_py_package_dir})

# The pure-Python part of the package, copied beside the extension on every build.
set(hfe_py_sources hfembree/__init__.py hfembree/dask.py)
foreach(f IN LISTS hfe_py_sources)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND hfe_py_outputs ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(hfembree_python ALL DEPENDS _hfembree ${hfe_py_outputs})

# The C++ side of the throughput comparison (tests/python/measure_throughput.py): the same rays, traced by a
# plain C++ loop over the library's API.
if(TARGET hfembree_io)
  add_executable(hfe_throughput_cpp throughput_cpp.cpp)
  target_link_libraries(hfe_throughput_cpp PRIVATE hfembree hfembree_io hfe_util embree TBB::tbb)
  target_compile_options(hfe_throughput_cpp PRIVATE -Wall -Wextra)
  set_target_properties(hfe_throughput_cpp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
endif()

# Installed into the interpreter's dist-packages (Debian) or site-packages, relative to the prefix.
if(Python3_SITEARCH MATCHES "dist-packages")
  set(hfe_py_site dist-packages)
else()
  set(hfe_py_site site-packages)
endif()
set(HFE_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${hfe_py_site}"
    CACHE STRING "Where `cmake --install` puts the hfembree Python package (relative to the prefix)")
# Install component "python": cmake --install build --component python installs the package alone.
if(HFE_INSTALL)
  install(TARGETS _hfembree LIBRARY DESTINATION ${HFE_PYTHON_INSTALL_DIR}/hfembree COMPONENT python)
  install(FILES ${hfe_py_sources} DESTINATION ${HFE_PYTHON_INSTALL_DIR}/hfembree COMPONENT python)
endif()

# pytest through the same interpreter, one ctest entry per file; the example runs in python.example_shadows.
if(HFE_BUILD_TESTS)
  set(hfe_py_test_dir ${PROJECT_SOURCE_DIR}/tests/python)
  set(hfe_py_test_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "HFE_SHARED_DIR_DEFAULT=${HFE_SHARED_DIR}"
                      "HFE_PYTHON_BUILD_DIR=${PROJECT_BINARY_DIR}/python" "PYTHONDONTWRITEBYTECODE=1")
  foreach(name agreement inputs io startup example_shadows hit_point fuzz analysis dask example_sky_view)
    add_test(NAME python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${hfe_py_test_dir}/test_${name}.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${hfe_py_test_env}" TIMEOUT 300)
  endforeach()
endif()
