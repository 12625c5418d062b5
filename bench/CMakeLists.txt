# Measurement tools for ./cslf bench (bench/run_bench.py drives them).
add_executable(cslf-compare compare_main.cpp)
target_link_libraries(cslf-compare PRIVATE cslf::cslf CLI11::CLI11 cslf_warnings)
