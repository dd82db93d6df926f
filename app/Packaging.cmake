# The Debian package (issue 23): `cpack -G DEB` in the build folder (./setup.sh package)
# makes mpml3d-studio_VERSION_ARCH.deb of what `cmake --install` puts under /usr: the
# programs, their modules and data, the man pages, the bash completion, the desktop entry,
# icon and MIME type. The libraries it needs are found by dpkg-shlibdeps (dpkg-dev); the
# programs it runs are listed by hand.
set(CPACK_PACKAGE_NAME mpml3d-studio)
set(CPACK_PACKAGE_VENDOR "MPML3D Studio")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "IDE and runtime for MPML3D presentations of 3D agents")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
    "MPML3D Studio writes, checks, plays and debugs MPML3D presentations: scripts in which\n"
    "3D agents speak, gesture and react to the user. It has an IDE (mpml3d-studio) with a\n"
    "viewport, a plot graph and a debugger, and a command line tool (mpml3d) that checks\n"
    "scripts, runs them headless, renders their frames and inspects gesture catalogs.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "MPML3D Studio <mpml3d-studio@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION devel)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://localhost/mpml3d-studio")
# Libraries, from the ELF files' needs (the modules in lib/mpml3d included).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
# What is loaded or run rather than linked: Qt's X11 platform plugin and its SVG image
# plugins, Mesa's drivers, espeak-ng's voices, Graphviz's dot for `graph --format svg` and
# Xvfb for `render` without a display.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "qt6-qpa-plugins, qt6-image-formats-plugins, libgl1-mesa-dri, espeak-ng-data, graphviz")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "xvfb, xauth, fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "bash-completion")
include(CPack)
