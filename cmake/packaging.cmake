# What `cmake --install` and `cpack` (a Debian package, `cpack -G DEB` in the
# build directory, or the `package` target) put where, beyond the three
# programs and the missions (CMakeLists.txt): the bash completion and man
# pages made from the programs themselves, the systemd units and their
# settings, the swarmproof user, and the deployment documents.
# packaging/ holds the files; docs/deploy.md says how they are used.
include(GNUInstallDirs)

# Made by running the programs, so only where they run: natively, or under
# the toolchain's emulator (qemu-user) when cross-compiling.
set(_run_tool "")
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    set(_run_tool ${CMAKE_CROSSCOMPILING_EMULATOR})
    set(_can_run ON)
  else()
    set(_can_run OFF)
  endif()
else()
  set(_can_run ON)
endif()
option(SWARMPROOF_MAN_PAGES "Make man pages from --help with help2man" ${_can_run})

set(_generated ${CMAKE_BINARY_DIR}/package)
string(JOIN " " _run_tool_words ${_run_tool})
add_custom_command(
  OUTPUT ${_generated}/swarmctl.bash-completion
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_generated}
  COMMAND sh -c "${_run_tool_words} \"$0\" completion bash > \"$1\"" $<TARGET_FILE:swarmctl>
          ${_generated}/swarmctl.bash-completion
  DEPENDS swarmctl
  COMMENT "swarmctl's bash completion"
  VERBATIM)
set(_package_files ${_generated}/swarmctl.bash-completion)

if(SWARMPROOF_MAN_PAGES)
  find_program(HELP2MAN help2man REQUIRED)
  # help2man runs `PROGRAM --help` (CLI11's help, whose sections it reads)
  # and, with --version-string, never --version, which swarmd and sim-bridge
  # do not have.
  foreach(program swarmd sim-bridge swarmctl)
    if(program STREQUAL "swarmd")
      set(name "one robot of a swarmproof swarm")
    elseif(program STREQUAL "sim-bridge")
      set(name "the world of a swarmproof swarm: simulation or motion tracker")
    else()
      set(name "the operator's tool for swarmproof missions and swarms")
    endif()
    # help2man wants one executable, and names the page after it: a wrapper
    # of the program's own name, which adds the emulator if there is one.
    set(wrapper ${_generated}/bin/${program})
    file(GENERATE OUTPUT ${wrapper}
         CONTENT "#!/bin/sh\nexec ${_run_tool_words} $<TARGET_FILE:${program}> \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    add_custom_command(
      OUTPUT ${_generated}/${program}.1.gz
      COMMAND ${CMAKE_COMMAND} -E env NO_COLOR=1 COLUMNS=80
              ${HELP2MAN} --no-info --no-discard-stderr --name=${name}
              --version-string=${PROJECT_VERSION} --section=1 --output=${_generated}/${program}.1 ${wrapper}
      COMMAND gzip -9nf ${_generated}/${program}.1
      DEPENDS ${program} ${wrapper}
      COMMENT "man page of ${program}"
      VERBATIM)
    list(APPEND _package_files ${_generated}/${program}.1.gz)
    install(FILES ${_generated}/${program}.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endforeach()
endif()
# Built with `all`. `cpack` installs what is built without building `all`
# first (CMAKE_SKIP_INSTALL_ALL_DEPENDENCY in CMakeLists.txt), so the
# package needs only the three programs and this target:
#   cmake --build build --target swarmd sim-bridge swarmctl package-files
#   (cd build && cpack)
add_custom_target(package-files ALL DEPENDS ${_package_files})

install(FILES ${_generated}/swarmctl.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME swarmctl)

# systemd: the units, the user, the settings. Absolute paths (where Debian's
# systemd looks, whatever the prefix), so only in the package: component
# "system", left out of a plain `cmake --install`, which must not write
# into the machine's /etc or /lib.
set(SWARMPROOF_UNIT_DIR /lib/systemd/system CACHE PATH "Where the systemd units go")
set(SWARMPROOF_SYSUSERS_DIR /usr/lib/sysusers.d CACHE PATH "Where the sysusers.d file goes")
set(SWARMPROOF_CONFIG_DIR /etc/swarmproof CACHE PATH "The settings and credentials directory")
set(SWARMPROOF_STATE_DIR /var/lib/swarmproof CACHE PATH "The daemons' state directory")
install(FILES packaging/systemd/swarmd@.service packaging/systemd/swarmproof-bridge.service
        DESTINATION ${SWARMPROOF_UNIT_DIR} COMPONENT system EXCLUDE_FROM_ALL)
install(FILES packaging/debian/sysusers.conf DESTINATION ${SWARMPROOF_SYSUSERS_DIR} RENAME swarmproof.conf
        COMPONENT system EXCLUDE_FROM_ALL)
install(FILES packaging/etc/swarmproof.env packaging/etc/bridge.env DESTINATION ${SWARMPROOF_CONFIG_DIR}
        COMPONENT system EXCLUDE_FROM_ALL)
install(FILES packaging/etc/robot.env.example DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
# Empty, not world-readable: postinst hands them to the swarmproof user
# (credentials hold private keys; state holds the robot's progress).
install(DIRECTORY DESTINATION ${SWARMPROOF_CONFIG_DIR}
        DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
        COMPONENT system EXCLUDE_FROM_ALL)
install(DIRECTORY DESTINATION ${SWARMPROOF_STATE_DIR}
        DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
        COMPONENT system EXCLUDE_FROM_ALL)
install(FILES docs/deploy.md docs/tracker-protocol.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The example tracker client (docs/tracker-protocol.md), for the tracker PC.
install(PROGRAMS tools/tracker-example.py DESTINATION ${CMAKE_INSTALL_DATADIR}/swarmproof)

# The package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME swarmproof)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "swarmproof maintainers <swarmproof@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "robot swarm missions as Merkle trees: swarmd, sim-bridge, swarmctl")
set(CPACK_PACKAGE_DESCRIPTION
    "Robots carry out a sequential mission encoded as a Merkle tree, holding only hashes and proving completed steps "
    "to each other over DDS. swarmd runs on each robot, sim-bridge owns the world (a simulation or a motion "
    "tracker), swarmctl is the operator's tool.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The cross build's packages: dpkg-shlibdeps needs the architecture's name.
if(CMAKE_CROSSCOMPILING AND SWARMPROOF_DEB_ARCH)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${SWARMPROOF_DEB_ARCH})
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_CURRENT_SOURCE_DIR}/packaging/debian/postinst ${CMAKE_CURRENT_SOURCE_DIR}/packaging/debian/postrm
    ${CMAKE_CURRENT_SOURCE_DIR}/packaging/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# One package of both components, the programs' and the system's.
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL Unspecified system)
set(CPACK_COMPONENTS_GROUPING ALL_COMPONENTS_IN_ONE)
include(CPack)
