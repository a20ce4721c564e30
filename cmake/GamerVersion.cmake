# Derive a semantic version from `git describe`, falling back to project(VERSION) outside git.
#   tag v1.2.3 exactly          -> 1.2.3
#   5 commits after v1.2.3      -> 1.2.3+5.g1a2b3c4
#   no tag, inside git          -> <project version>+g1a2b3c4
#   not a git checkout          -> <project version>
function(gamer_detect_version out_var)
  set(version "${PROJECT_VERSION}")
  find_package(Git QUIET)
  if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
    execute_process(
      COMMAND "${GIT_EXECUTABLE}" describe --tags --match "v[0-9]*" --long --always
      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
      OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE
      RESULT_VARIABLE rc ERROR_QUIET)
    if(rc EQUAL 0)
      if(described MATCHES "^v([0-9]+\\.[0-9]+\\.[0-9]+)-([0-9]+)-g([0-9a-f]+)$")
        set(version "${CMAKE_MATCH_1}")
        if(NOT CMAKE_MATCH_2 EQUAL 0)
          set(version "${version}+${CMAKE_MATCH_2}.g${CMAKE_MATCH_3}")
        endif()
      elseif(described MATCHES "^[0-9a-f]+$")
        set(version "${PROJECT_VERSION}+g${described}")
      endif()
    endif()
  endif()
  set(${out_var} "${version}" PARENT_SCOPE)
endfunction()
