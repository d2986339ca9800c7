# The module layering (issue 15): every #include of src/, include/ and apps/ against the module
# order of src/CMakeLists.txt, and the checker's own tests on fixture trees (each bad kind of
# include must make it fail).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
get_property(order GLOBAL PROPERTY CORRIDOR_MODULE_ORDER)
list(JOIN order " " order)
add_test(NAME Layering.includes
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.py
                 --root ${PROJECT_SOURCE_DIR} --order "${order}")
add_test(NAME Layering.checker
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_check_includes.py)
set_tests_properties(Layering.includes Layering.checker PROPERTIES TIMEOUT 60)
