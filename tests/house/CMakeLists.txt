# The house rules, checked on every test run (docs/architecture.md): the C++ is as clang-format 14
# formats it, and no function in the libraries is longer than 120 lines.
add_test(NAME House.EveryCppFileIsClangFormatted
  COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(House.EveryCppFileIsClangFormatted PROPERTIES SKIP_RETURN_CODE 77)

find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME House.NoLibraryFunctionIsLongerThan120Lines
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_function_length.py --limit 120
            framework modules skinning
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The checker itself must see a long function: it names the fixture's 122-line function (a
  # crash of the script, which WILL_FAIL would have taken for a pass, fails this).
  add_test(NAME House.TheFunctionLengthCheckFindsALongFunction
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_function_length.py --limit 120
            ${CMAKE_CURRENT_SOURCE_DIR}/long_function)
  set_tests_properties(House.TheFunctionLengthCheckFindsALongFunction PROPERTIES
    PASS_REGULAR_EXPRESSION "long_function.cpp:7: int long_function is 122 lines long")
endif()
