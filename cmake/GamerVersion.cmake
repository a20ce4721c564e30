# The release version, written once: project() in CMakeLists.txt and the wheel's metadata
# (tools/gamer_version.py runs cmake/print_version.cmake) both read it from here.
set(GAMER_RELEASE_VERSION 0.1.0)

# Derive a semantic version from `git describe`, falling back to GAMER_RELEASE_VERSION outside git.
#   tag v1.2.3 exactly          -> 1.2.3
#   5 commits after v1.2.3      -> 1.2.3+5.g1a2b3c4
#   no tag, inside git          -> <release version>+g1a2b3c4
#   an sdist (PKG-INFO, no git) -> the Version it records (what git gave when it was made)
#   neither                     -> <release version>
# Every form is a valid PEP 440 version (the part after + is a local version label).
# Works in a project and in script mode (cmake -P), so the source folder is this file's parent.
function(gamer_detect_version out_var)
  set(version "${GAMER_RELEASE_VERSION}")
  get_filename_component(source_dir "${CMAKE_CURRENT_FUNCTION_LIST_DIR}" DIRECTORY)
  find_package(Git QUIET)
  # .git is a folder in a clone and a file in a worktree: EXISTS covers both.
  if(GIT_FOUND AND EXISTS "${source_dir}/.git")
    execute_process(
      COMMAND "${GIT_EXECUTABLE}" describe --tags --match "v[0-9]*" --long --always
      WORKING_DIRECTORY "${source_dir}"
      OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
      RESULT_VARIABLE rc ERROR_QUIET)
    if(rc EQUAL 0)
      if(described MATCHES "^v([0-9]+\\.[0-9]+\\.[0-9]+)-([0-9]+)-g([0-9a-f]+)$")
        set(version "${CMAKE_MATCH_1}")
        if(NOT CMAKE_MATCH_2 EQUAL 0)
          set(version "${version}+${CMAKE_MATCH_2}.g${CMAKE_MATCH_3}")
        endif()
      elseif(described MATCHES "^[0-9a-f]+$")
        set(version "${GAMER_RELEASE_VERSION}+g${described}")
      endif()
    endif()
  elseif(EXISTS "${source_dir}/PKG-INFO")
    file(STRINGS "${source_dir}/PKG-INFO" recorded REGEX "^Version: [0-9]" LIMIT_COUNT 1)
    if(recorded)
      string(REGEX REPLACE "^Version: *" "" version "${recorded}")
    endif()
  endif()
  set(${out_var} "${version}" PARENT_SCOPE)
endfunction()
