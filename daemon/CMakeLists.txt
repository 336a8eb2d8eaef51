# swarmd, one robot's daemon: a shell around lib/robot's Robot.
add_subdirectory(swarmd)
