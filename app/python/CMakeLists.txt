# The Python module `vssga` (docs/DESIGN.md: the only place that knows pybind11). A package:
# vssga/__init__.py (the tune result readers, the public names) over the extension vssga._vssga,
# both laid out in ${CMAKE_CURRENT_BINARY_DIR}/vssga so that PYTHONPATH=<build>/app/python
# imports the built tree, and installed together into the interpreter's site-packages.
# NO_EXTRAS: no LTO or stripping (the libraries it links are not LTO objects anyway).
pybind11_add_module(vssga_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(vssga_python PROPERTIES OUTPUT_NAME _vssga
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/vssga)
target_link_libraries(vssga_python PRIVATE vssga::app_tune vssga::app_plot vssga::app_io
  vssga::sim vssga::ga vssga::core vssga::options tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt Python3::NumPy)

set(_vssga_python_sources vssga/__init__.py)
foreach(_f IN LISTS _vssga_python_sources)
  configure_file(${_f} ${CMAKE_CURRENT_BINARY_DIR}/${_f} COPYONLY)
endforeach()

# site-packages of the interpreter (Debian: dist-packages); relative to the install prefix
# when it lies under it, so `cmake --install --prefix DIR` stays inside DIR.
if(NOT DEFINED VSSGA_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE _vssga_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${_vssga_platlib}" NORMALIZE _vssga_under_prefix)
  if(_vssga_under_prefix)
    cmake_path(RELATIVE_PATH _vssga_platlib BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}")
  endif()
  set(VSSGA_PYTHON_INSTALL_DIR "${_vssga_platlib}" CACHE STRING
    "Where cmake --install puts the Python package vssga (relative: to the install prefix)")
endif()
install(TARGETS vssga_python LIBRARY DESTINATION ${VSSGA_PYTHON_INSTALL_DIR}/vssga)
install(FILES ${_vssga_python_sources} DESTINATION ${VSSGA_PYTHON_INSTALL_DIR}/vssga)
