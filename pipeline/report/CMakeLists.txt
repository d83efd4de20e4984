# pipeline/report/: judging a technique's frame against the ground truth
# (classification, metrics, the HTML pages). It reads the truth's data types
# (pipeline/truth/ground_truth.h) but runs no rays, so it does not link
# shadowlab_truth: the commands in tools/ compute the truth and hand it over.
add_library(shadowlab_report STATIC
  classify.cpp
  metrics.cpp
  report_images.cpp
  sweep.cpp
  html_report.cpp
  reflection_error.cpp
)
target_include_directories(shadowlab_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(shadowlab_report
  PUBLIC shadowlab_pipeline nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::OpenImageIO fmt::fmt
)
