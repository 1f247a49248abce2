include(GoogleTest)
add_executable(engine_tests test_placeholder.cpp)
