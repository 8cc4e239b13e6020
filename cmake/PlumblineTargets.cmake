# Helpers so every module and test is declared the same way.

# Warnings as errors on our code only: third-party headers come in through imported targets, which
# CMake marks SYSTEM, so their warnings never reach us.
add_library(plumbline_warnings INTERFACE)
target_compile_options(plumbline_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string concatenation at -O3
# (GCC bug 105329, fixed in GCC 13): the check is off there.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(plumbline_warnings INTERFACE -Wno-restrict)
endif()

add_library(plumbline_sanitizers INTERFACE)
if(PLUMBLINE_SANITIZE)
  target_compile_options(plumbline_sanitizers INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                        -fno-sanitize-recover=undefined)
  target_link_options(plumbline_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# plumbline_module(NAME <target> SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# A library target for one module; its include root is the repository, so headers read
# #include "core/geometry/so3.hpp". The alias plumbline::<target> is what others link.
function(plumbline_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${M_NAME} STATIC ${M_SOURCES})
  add_library(plumbline::${M_NAME} ALIAS ${M_NAME})
  target_include_directories(${M_NAME} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>)
  target_link_libraries(${M_NAME} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS} plumbline_warnings
                                           plumbline_sanitizers)
  set_target_properties(${M_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# plumbline_test(NAME <test> SOURCES ... DEPS ... LABEL unit|integration|e2e [TIMEOUT s] [LOCK resource])
# One GoogleTest executable registered with CTest per test case, labelled. LOCK names a resource (a DDS
# domain, a port) the test cases must not share with other tests running in parallel.
function(plumbline_test)
  cmake_parse_arguments(T "" "NAME;LABEL;TIMEOUT;LOCK" "SOURCES;DEPS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main plumbline_warnings
                                          plumbline_sanitizers)
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(_lock "")
  if(T_LOCK)
    set(_lock RESOURCE_LOCK ${T_LOCK})
  endif()
  gtest_discover_tests(${T_NAME} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} ${_lock}
                       WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()
