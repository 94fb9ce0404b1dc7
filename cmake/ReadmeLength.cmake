# cmake -DREADME=README.md -DMAX_LINES=250 -P ReadmeLength.cmake
# The README is the front door (what heli-hil is, the two commands, a first session, the guide's
# map); the manual is docs/. It stays short enough to read at one sitting.
file(STRINGS "${README}" lines)
list(LENGTH lines count)
if(count GREATER MAX_LINES)
  message(FATAL_ERROR "${README}: ${count} lines, more than ${MAX_LINES}: move the detail to a page of docs/")
endif()
message(STATUS "${README}: ${count} lines")
