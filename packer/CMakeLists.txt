# cslf-pack: capture directory -> .cslf (pack), and .cslf -> summary (info) or views (unpack).
add_executable(cslf-pack main.cpp progress_line.cpp)
target_link_libraries(cslf-pack PRIVATE cslf::cslf CLI11::CLI11 cslf_warnings)
