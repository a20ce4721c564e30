# cmake -P cmake/print_version.cmake prints the version the build would compile in (one line on
# stdout), so Python packaging (tools/gamer_version.py) uses the same fact as the library.
include("${CMAKE_CURRENT_LIST_DIR}/GamerVersion.cmake")
gamer_detect_version(version)
execute_process(COMMAND "${CMAKE_COMMAND}" -E echo "${version}")
