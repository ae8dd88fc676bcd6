# CLI tests are added here.
# Every example of every subcommand's --help runs (includes `fgc demo`: ~40 s).
fgc_add_test(test_help_examples SOURCES test_help_examples.cpp LIBS LABELS slow)
