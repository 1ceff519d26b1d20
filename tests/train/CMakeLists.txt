# grl-train (issue 6): configuration, metric logs, and end-to-end runs of the program.
find_package(nlohmann_json 3 CONFIG QUIET)

grl_add_doctest(train_metrics_log SOURCES test_metrics_log.cpp LABELS train)

if(TARGET nlohmann_json::nlohmann_json)
  # The configuration is free of libsumo: tested even where grl-train is not built.
  grl_add_doctest(train_config SOURCES test_config.cpp
    LIBS nlohmann_json::nlohmann_json LABELS train)
  target_include_directories(train_config PRIVATE ${PROJECT_SOURCE_DIR}/examples/grl-train)
endif()
