# `cmake --install BUILD --prefix P`: the two programs in P/bin, their data in P/share/heli-hil
# with the source tree's layout (so a scenario's `scene: ../scenes/grass.yaml` still resolves),
# found by the programs from their own place (hil::DataDir). `cpack -G DEB` in the build tree
# packages the same as a .deb for /usr.
include(GNUInstallDirs)

install(TARGETS heli-hil heli-hil-onboard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(heli_data_destination ${CMAKE_INSTALL_DATADIR}/heli-hil)
# The parameter files every run starts from, and the reference data of `validate`.
foreach(file hil/defaults.yaml world/sea.yaml world/boats.yaml sim/bo105.yaml scenes/camera.yaml vision/vision.yaml control/control.yaml)
  get_filename_component(folder "${file}" DIRECTORY)
  install(FILES "${CMAKE_SOURCE_DIR}/${file}" DESTINATION ${heli_data_destination}/${folder})
endforeach()
install(DIRECTORY "${CMAKE_SOURCE_DIR}/analysis/reference" DESTINATION ${heli_data_destination}/analysis
        FILES_MATCHING PATTERN "*.json")
# Scenes with their images, scenarios (with their tiers' folders) and campaigns.
install(DIRECTORY "${CMAKE_SOURCE_DIR}/scenes" DESTINATION ${heli_data_destination}
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.png")
install(DIRECTORY "${CMAKE_SOURCE_DIR}/scenarios" "${CMAKE_SOURCE_DIR}/campaigns" DESTINATION ${heli_data_destination}
        FILES_MATCHING PATTERN "*.yaml")
install(FILES "${CMAKE_SOURCE_DIR}/README.md" DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/heli-hil)

set(CPACK_PACKAGE_NAME heli-hil)
set(CPACK_PACKAGE_VENDOR "heli-hil")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "closed-loop simulator for vision-based helicopter hover stabilization")
set(CPACK_PACKAGE_CONTACT "heli-hil developers <heli-hil@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The shared libraries' packages, as dpkg-shlibdeps finds them from the programs' links.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Mesa's software EGL and its llvmpipe driver are loaded through libglvnd at run time, not
# linked by name: named here.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri")
include(CPack)
