# CLI tests are added here.
# Bad inputs through the built fgc, one test per row of docs/reliability.md.
fgc_add_test(test_reliability SOURCES test_reliability.cpp
  LIBS fgc::calib fgc::vision nlohmann_json::nlohmann_json)
