# test_viz: the recorder and the page's contents (a real 1 s walk).
# test_viz_browser: the same executable's hidden [.browser] case: the page in headless
# Chromium (self-report, non-blank screenshot). Exit code 77 = no Chromium = skipped.
find_package(ZLIB REQUIRED)
romrl_add_test(test_viz SOURCES viz_test.cpp LIBS romrl::sim ZLIB::ZLIB LABELS viz TIMEOUT 300)
add_test(NAME test_viz_browser COMMAND test_viz "[browser]")
set_tests_properties(test_viz_browser PROPERTIES TIMEOUT 300 LABELS "viz;browser" SKIP_RETURN_CODE 77)
