# One test case per finding of the fuzzers, sanitizers and static analysis (issue 6): each
# fails on the code before its fix. Named after the finding; docs/robustness.md points here.
# The inputs that found them are also kept in tests/fuzz/corpus/<target>/regression-*.
rcubic_add_test(test_regression SOURCES regression_so3.cpp regression_frame.cpp
                regression_approx.cpp regression_geometric.cpp regression_cmath.cpp
                regression_spline.cpp)
target_include_directories(test_regression PRIVATE ${PROJECT_SOURCE_DIR}/tests)
