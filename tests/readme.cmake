# The README's embedding example is examples/embed.cpp, verbatim (the consumer
# test compiles and runs that file against the installed package).
add_test(NAME readme_embed_example_is_examples_embed
  COMMAND python3 -c "import sys; r=open(sys.argv[1]).read(); e=open(sys.argv[2]).read().rstrip(chr(10)); sys.exit(0 if e in r else 'README.md does not show examples/embed.cpp verbatim')"
          ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/examples/embed.cpp)
