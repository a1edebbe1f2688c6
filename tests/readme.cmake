# The embedding guide as written (tests/readme_embed.py): README.md and
# docs/embedding.md show the files of examples/ verbatim (quick), and the
# README's shell block installs this build, then builds and runs the shown
# files against the install with each compiler: GCC, and clang, whose default
# is C++14, so the exported target must carry C++17 itself.
add_test(NAME readme_shows_examples_verbatim
  COMMAND python3 ${CMAKE_CURRENT_LIST_DIR}/readme_embed.py check ${PROJECT_SOURCE_DIR})
set(SDFMARCH_EMBED_COMPILERS ${CMAKE_CXX_COMPILER_ID}=${CMAKE_CXX_COMPILER})
find_program(SDFMARCH_CLANGXX clang++)
if(SDFMARCH_CLANGXX AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  list(APPEND SDFMARCH_EMBED_COMPILERS Clang=${SDFMARCH_CLANGXX})
endif()
foreach(entry ${SDFMARCH_EMBED_COMPILERS})
  string(REGEX REPLACE "=.*" "" id "${entry}")
  string(REGEX REPLACE "^[^=]*=" "" compiler "${entry}")
  string(TOLOWER "${id}" id)
  add_test(NAME readme_embedding_${id}
    COMMAND python3 ${CMAKE_CURRENT_LIST_DIR}/readme_embed.py run ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/readme_embed_${id} ${CMAKE_COMMAND} ${compiler})
  # It installs this build and compiles a small project with -j2: the machine's two cores.
  set_tests_properties(readme_embedding_${id} PROPERTIES TIMEOUT 900 PROCESSORS 2 LABELS "install")
endforeach()
